#pragma once
// Helpers for neighbourhood filters on blocks: per-axis radii that collapse on axes of extent 1,
// replicate-border index clamping, and a voxel's face neighbours.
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

// Calls f(offset) for each face neighbour (6-connectivity) of voxel offset o inside a grid of dims,
// x fastest: -x, +x, -y, +y, -z, +z.
template <class F>
void forFaceNeighbours(const Index3& dims, int64_t o, F&& f) {
  const int64_t stride[3] = {1, dims[0], dims[0] * dims[1]};
  const int64_t ix[3] = {o % dims[0], (o / dims[0]) % dims[1], o / (dims[0] * dims[1])};
  for (int a = 0; a < 3; ++a) {
    if (ix[a] > 0) f(o - stride[a]);
    if (ix[a] + 1 < dims[a]) f(o + stride[a]);
  }
}

}  // namespace osteo::image
