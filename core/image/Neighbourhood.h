#pragma once
// Helpers for neighbourhood filters on blocks: per-axis radii that collapse on axes of extent 1,
// and replicate-border index clamping.
#include <algorithm>
#include <array>
#include <cstdint>

#include "base/Geometry.h"

namespace osteo::image {

// Radius `size / 2` on every axis with more than one voxel, 0 on the others.
inline std::array<int64_t, 3> activeRadii(const Geometry& g, int size) {
  std::array<int64_t, 3> r{};
  for (int a = 0; a < 3; ++a) r[a] = g.dims[a] > 1 ? size / 2 : 0;
  return r;
}

inline int64_t clampIndex(int64_t i, int64_t n) { return std::clamp<int64_t>(i, 0, n - 1); }

}  // namespace osteo::image
