#pragma once
// A test phantom's intensities (float HU) as a scan (int16 HU), for a run to consume.
#include <cstdint>

#include "image/Volume.h"
#include "io/Scan.h"

namespace osteo::test {

inline io::Scan scanOf(const image::FloatVolume& v) {
  io::Scan scan;
  scan.volume.geom = v.geom;
  scan.volume.data.reserve(v.data.size());
  for (float hu : v.data) scan.volume.data.push_back(int16_t(hu));
  return scan;
}

}  // namespace osteo::test
