#pragma once
// JSON as text for files, reports and messages. Strings from a scan or a path may hold bytes that
// are not UTF-8 (a DICOM field in ISO_IR 100, a Latin-1 file name): they are replaced by U+FFFD
// instead of aborting the dump.
#include <string>

#include <nlohmann/json.hpp>

namespace osteo {

inline std::string jsonText(const nlohmann::json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace osteo
