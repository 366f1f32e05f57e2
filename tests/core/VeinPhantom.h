#pragma once
// A vertebral body with a contrast-filled vein against it, for the cortex reach's tests: a box
// 24 x 24 x 24 mm (16 voxels of 1.5 mm) with a 3 mm shell at 800 HU round a cancellous core at
// 250 HU, in soft tissue at 40 HU; against its +x face a vein 15 mm wide at 220 HU runs along z from
// the body's middle to the end of the scan, 100 slices: longer than one slab of a 3D filter, so the
// slabs' seams are crossed.
#include <cmath>
#include <cstdint>

#include "ScanOf.h"
#include "image/Volume.h"

namespace osteo::test {

inline constexpr int64_t kVeinNx = 40, kVeinNy = 30, kVeinNz = 100;
inline constexpr int64_t kBodyLo = 4, kBodyHi = 19;  // i, j and k of the body
inline constexpr int64_t kVeinI = 25, kVeinJ = 12;   // the vein's axis
inline constexpr double kVeinRadius = 5;             // voxels: 7.5 mm

inline bool inBody(int64_t i, int64_t j, int64_t k) {
  return i >= kBodyLo && i <= kBodyHi && j >= kBodyLo && j <= kBodyHi && k >= kBodyLo && k <= kBodyHi;
}
inline bool inShell(int64_t i, int64_t j, int64_t k) {
  return inBody(i, j, k) && !(i > kBodyLo + 1 && i < kBodyHi - 1 && j > kBodyLo + 1 && j < kBodyHi - 1 &&
                              k > kBodyLo + 1 && k < kBodyHi - 1);
}
inline bool inVein(int64_t i, int64_t j, int64_t k) {
  return !inBody(i, j, k) && k >= (kBodyLo + kBodyHi) / 2 && std::hypot(double(i - kVeinI), double(j - kVeinJ)) <= kVeinRadius;
}

inline image::FloatVolume boneAndVein() {
  Geometry g;
  g.dims = {kVeinNx, kVeinNy, kVeinNz};
  g.spacing = {1.5, 1.5, 1.5};
  image::FloatVolume v(g, 40.f);
  for (int64_t k = 0; k < kVeinNz; ++k)
    for (int64_t j = 0; j < kVeinNy; ++j)
      for (int64_t i = 0; i < kVeinNx; ++i)
        v.at(i, j, k) = inShell(i, j, k) ? 800.f : inBody(i, j, k) ? 250.f : inVein(i, j, k) ? 220.f : 40.f;
  return v;
}

inline io::Scan veinScan() { return scanOf(boneAndVein()); }

}  // namespace osteo::test
