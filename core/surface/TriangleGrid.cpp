#include "surface/TriangleGrid.h"

#include <algorithm>
#include <cmath>

#include "base/VecMath.h"

namespace osteo::surface {

uint64_t TriangleGrid::key(int64_t i, int64_t j, int64_t k) {
  return (uint64_t(i & 0x1fffff) << 42) | (uint64_t(j & 0x1fffff) << 21) | uint64_t(k & 0x1fffff);
}

std::array<int64_t, 3> TriangleGrid::cellOf(const Vec3& p) const {
  return {int64_t(std::floor(p[0] / cell_)), int64_t(std::floor(p[1] / cell_)), int64_t(std::floor(p[2] / cell_))};
}

const std::vector<int32_t>* TriangleGrid::triangles(int64_t i, int64_t j, int64_t k) const {
  auto it = cells_.find(key(i, j, k));
  return it == cells_.end() ? nullptr : &it->second;
}

TriangleGrid::TriangleGrid(const Surface& s) {
  double edges = 0;
  for (const auto& t : s.triangles) edges += norm(sub(s.points[t[1]], s.points[t[0]]));
  cell_ = std::max(2.0 * edges / double(std::max<size_t>(s.triangles.size(), 1)), 1e-9);
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t) {
    Vec3 lo = s.points[s.triangles[t][0]], hi = lo;
    for (int v = 1; v < 3; ++v)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], s.points[s.triangles[t][v]][a]);
        hi[a] = std::max(hi[a], s.points[s.triangles[t][v]][a]);
      }
    const auto a = cellOf(lo), b = cellOf(hi);
    for (int64_t i = a[0]; i <= b[0]; ++i)
      for (int64_t j = a[1]; j <= b[1]; ++j)
        for (int64_t k = a[2]; k <= b[2]; ++k) cells_[key(i, j, k)].push_back(t);
  }
}

}  // namespace osteo::surface
