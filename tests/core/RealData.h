#pragma once
// Where the realdata tests find ../shared/data, and the skip they make when a folder is absent (a
// fresh clone without the shared data).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace osteo::test {

inline const std::string kData = OSTEO_DATA;
inline const std::string kSeg = kData + "/totalseg-neck-shoulder";

}  // namespace osteo::test

#define REQUIRE_DATA(folder)                    \
  if (!std::filesystem::is_directory(folder)) \
  GTEST_SKIP() << folder << " is absent: realdata tests need ../shared/data"
