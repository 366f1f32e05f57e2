#pragma once
// Grid geometry of a volume: voxel counts, spacing (mm), origin (mm, centre of voxel 0,0,0) and the
// direction cosines (columns = world direction of the i, j, k axes), as in DICOM/ITK (LPS world).
#include <array>
#include <cstdint>

namespace osteo {

using Index3 = std::array<int64_t, 3>;
using Vec3 = std::array<double, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;  // row-major: m[row][col]

inline Mat3 identity3() { return {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}; }

// Two grids are the same within this (mm, and per direction cosine): a header's float spacing
// (1.5000001 mm) is the spacing it means.
inline constexpr double kGridToleranceMm = 1e-4;

struct Geometry {
  Index3 dims{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  Mat3 direction = identity3();

  bool operator==(const Geometry&) const = default;
  int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
  int64_t offset(int64_t i, int64_t j, int64_t k) const { return i + dims[0] * (j + dims[1] * k); }
  bool contains(const Index3& ix) const {
    for (int a = 0; a < 3; ++a)
      if (ix[a] < 0 || ix[a] >= dims[a]) return false;
    return true;
  }
  // World position (mm) of a continuous index.
  Vec3 toWorld(const Vec3& index) const {
    Vec3 p = origin;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p[r] += direction[r][c] * index[c] * spacing[c];
    return p;
  }
  // Continuous index of a world position (direction is orthonormal, so its inverse is its transpose).
  Vec3 toIndex(const Vec3& world) const {
    Vec3 ix{0, 0, 0};
    for (int c = 0; c < 3; ++c) {
      double s = 0;
      for (int r = 0; r < 3; ++r) s += direction[r][c] * (world[r] - origin[r]);
      ix[c] = s / spacing[c];
    }
    return ix;
  }
  bool sameGrid(const Geometry& o, double tol = kGridToleranceMm) const;
};

}  // namespace osteo
