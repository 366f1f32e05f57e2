#include "segmentation/Bubble.h"

#include <cmath>
#include <limits>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

// Signed distance (mm) from continuous index (i, j, k) to the union of the bubbles.
double bubbleDistance(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift, double i, double j, double k) {
  double best = std::numeric_limits<double>::max();
  for (const Bubble& b : bubbles) {
    const double dx = (i - double(b.center[0] - shift[0])) * g.spacing[0];
    const double dy = (j - double(b.center[1] - shift[1])) * g.spacing[1];
    const double dz = (k - double(b.center[2] - shift[2])) * g.spacing[2];
    best = std::min(best, std::sqrt(dx * dx + dy * dy + dz * dz) - b.radiusMm);
  }
  return best;
}

}  // namespace

image::FloatVolume bubbleLevelSet(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift) {
  image::FloatVolume phi(g);
  parallelFor(0, g.dims[2], [&](int64_t k) {
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) phi.at(i, j, k) = float(bubbleDistance(g, bubbles, shift, double(i), double(j), double(k)));
  });
  return phi;
}

BlockLevelSet bubbleBlocks(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift, float far) {
  BlockLevelSet ls(g.dims, far);
  const int64_t n = ls.blockCount(), s = BlockLevelSet::kSide;
  // Per block: 0 outside, 1 inside, 2 the contour may pass through it or next to it (the distance
  // changes by at most the distance moved, so a centre farther from the contour than the block's
  // half diagonal plus one voxel's settles the block and its neighbouring voxels).
  std::vector<int8_t> kind(static_cast<size_t>(n));
  const double step = std::sqrt(g.spacing[0] * g.spacing[0] + g.spacing[1] * g.spacing[1] + g.spacing[2] * g.spacing[2]);
  parallelFor(0, n, [&](int64_t b) {
    const Index3 lo = ls.coords(b * BlockLevelSet::kCells);
    double c[3], half2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double hi = double(std::min(lo[a] + s, g.dims[a]) - 1);
      c[a] = 0.5 * (double(lo[a]) + hi);
      half2 += std::pow(0.5 * (hi - double(lo[a])) * g.spacing[a], 2);
    }
    const double d = bubbleDistance(g, bubbles, shift, c[0], c[1], c[2]), reach = std::sqrt(half2) + step;
    kind[size_t(b)] = d > reach ? 0 : d < -reach ? 1 : 2;
  });
  for (int64_t b = 0; b < n; ++b)
    if (kind[size_t(b)] == 1) ls.setConstant(b, true);
    else if (kind[size_t(b)] == 2) ls.phiAt(b * BlockLevelSet::kCells);  // given storage
  parallelFor(0, n, [&](int64_t b) {
    if (kind[size_t(b)] != 2) return;
    for (int64_t c = 0; c < BlockLevelSet::kCells; ++c) {
      const int64_t o = b * BlockLevelSet::kCells + c;
      const Index3 ix = ls.coords(o);
      if (ix[0] < g.dims[0] && ix[1] < g.dims[1] && ix[2] < g.dims[2])
        ls.storedPhi(o) = float(bubbleDistance(g, bubbles, shift, double(ix[0]), double(ix[1]), double(ix[2])));
    }
  });
  return ls;
}

}  // namespace osteo::segmentation
