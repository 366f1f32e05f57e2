#include "image/CortexReach.h"

#include <cmath>

#include "base/ParamsJson.h"
#include "image/DistanceTransform.h"
#include "image/SliceWise.h"

namespace osteo::image {

Result<FloatVolume> dropFarFromCortex(FloatVolume in, const CortexReachParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (!(p.boneHu < p.cortexHu)) return badInput("cortex_reach: the cortex must be brighter than the bone threshold");
  const double reach2 = p.reachMm * p.reachMm;
  auto filter = [&p, reach2](FloatVolume b, bool, const TaskContext& c) {
    std::vector<uint8_t> cortex(b.data.size());
    for (size_t i = 0; i < b.data.size(); ++i) cortex[i] = b.data[i] >= p.cortexHu;
    if (c.cancelled()) return b;
    const std::vector<float> d2 = squaredDistanceMm(cortex, b.geom.dims, b.geom.spacing);
    for (size_t i = 0; i < b.data.size(); ++i)
      if (b.data[i] >= p.boneHu && d2[i] > reach2) b.data[i] = kOffCortexHu;
    return b;
  };
  // In 3D slab by slab: whether a cortex voxel lies within reach needs only the slices that near.
  const int64_t slices = int64_t(std::ceil(p.reachMm / in.geom.spacing[2]));
  return applyInPlane(std::move(in), p.plane, filter, ctx, slices);
}

}  // namespace osteo::image
