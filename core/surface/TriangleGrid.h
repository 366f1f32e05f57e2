#pragma once
// A uniform grid over a surface's triangles (each listed in every cell its bounding box touches),
// for neighbourhood queries: self-intersection tests and point-to-surface distances.
#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "surface/Surface.h"

namespace osteo::surface {

class TriangleGrid {
 public:
  // Cell edge: twice the mean edge length, so a triangle spans few cells.
  explicit TriangleGrid(const Surface& s);
  double cell() const { return cell_; }
  std::array<int64_t, 3> cellOf(const Vec3& p) const;
  const std::vector<int32_t>* triangles(int64_t i, int64_t j, int64_t k) const;
  const std::unordered_map<uint64_t, std::vector<int32_t>>& cells() const { return cells_; }

 private:
  static uint64_t key(int64_t i, int64_t j, int64_t k);
  double cell_ = 1;
  std::unordered_map<uint64_t, std::vector<int32_t>> cells_;
};

}  // namespace osteo::surface
