#include "segmentation/Bubble.h"

#include <cmath>
#include <limits>

#include "base/Parallel.h"

namespace osteo::segmentation {

image::FloatVolume bubbleLevelSet(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift) {
  image::FloatVolume phi(g);
  parallelFor(0, g.dims[2], [&](int64_t k) {
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        double best = std::numeric_limits<double>::max();
        for (const Bubble& b : bubbles) {
          const double dx = (i - (b.center[0] - shift[0])) * g.spacing[0];
          const double dy = (j - (b.center[1] - shift[1])) * g.spacing[1];
          const double dz = (k - (b.center[2] - shift[2])) * g.spacing[2];
          best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz) - b.radiusMm);
        }
        phi.at(i, j, k) = float(best);
      }
  });
  return phi;
}

}  // namespace osteo::segmentation
