#pragma once
// Trilinear interpolation of a volume at a continuous voxel index, clamped to the grid: beyond the
// last voxel centre the edge's value.
#include <algorithm>
#include <cstdint>

#include "base/Geometry.h"
#include "image/Volume.h"

namespace osteo::image {

template <class T>
double trilinearAt(const Volume<T>& v, const Vec3& index) {
  const Index3& d = v.geom.dims;
  int64_t i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(index[a], 0.0, double(d[a] - 1));
    i0[a] = std::min<int64_t>(int64_t(x), d[a] - 1);
    f[a] = x - double(i0[a]);
  }
  double s = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    int64_t ix[3];
    for (int a = 0; a < 3; ++a) {
      const bool up = (corner >> a) & 1;
      ix[a] = std::min(i0[a] + (up ? 1 : 0), d[a] - 1);
      w *= up ? f[a] : 1 - f[a];
    }
    if (w > 0) s += w * double(v.at(ix[0], ix[1], ix[2]));  // a corner of weight 0 may lie off the grid's last voxel
  }
  return s;
}

}  // namespace osteo::image
