#include "segmentation/BubbleSuggestions.h"

#include <algorithm>
#include <cmath>

#include "image/DistanceTransform.h"
#include "segmentation/ConnectedComponents.h"

namespace osteo::segmentation {

std::vector<Bubble> suggestBubbles(const image::FloatVolume& probability, const Index3& shift, const SuggestBubblesParams& p) {
  const Geometry& g = probability.geom;
  image::LabelVolume bright(g);
  std::vector<uint8_t> outside(bright.data.size());
  for (size_t i = 0; i < bright.data.size(); ++i) {
    bright.data[i] = probability.data[i] > 0;
    outside[i] = !bright.data[i];
  }
  const Components c = labelComponents(bright, 1);
  const std::vector<float> depth = image::squaredDistanceMm(outside, g.dims, g.spacing);
  const double voxelMm3 = g.spacing[0] * g.spacing[1] * g.spacing[2];
  // The deepest voxel of each component large enough.
  std::vector<int64_t> deepest(c.sizes.size(), -1);
  for (size_t i = 0; i < c.ids.size(); ++i) {
    const int32_t id = c.ids[i];
    if (id <= 0 || double(c.sizes[size_t(id - 1)]) * voxelMm3 < p.minVolumeMm3) continue;
    int64_t& best = deepest[size_t(id - 1)];
    if (best < 0 || depth[i] > depth[size_t(best)]) best = int64_t(i);
  }
  std::vector<Bubble> out;
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  for (size_t id = 0; id < deepest.size() && int(out.size()) < p.maxBubbles; ++id) {  // sizes: largest first
    const int64_t o = deepest[id];
    if (o < 0) continue;
    const Index3 ix{o % g.dims[0], (o / g.dims[0]) % g.dims[1], o / (g.dims[0] * g.dims[1])};
    const double r = std::clamp(std::sqrt(double(depth[size_t(o)])), voxel, p.maxRadiusMm);
    out.push_back({{ix[0] + shift[0], ix[1] + shift[1], ix[2] + shift[2]}, r});
  }
  return out;
}

}  // namespace osteo::segmentation
