#include "base/Geometry.h"

#include <cmath>

namespace osteo {

bool Geometry::sameGrid(const Geometry& o, double tol) const {
  if (dims != o.dims) return false;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(spacing[a] - o.spacing[a]) > tol || std::abs(origin[a] - o.origin[a]) > tol) return false;
    for (int b = 0; b < 3; ++b)
      if (std::abs(direction[a][b] - o.direction[a][b]) > tol) return false;
  }
  return true;
}

}  // namespace osteo
