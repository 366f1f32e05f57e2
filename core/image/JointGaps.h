#pragma once
// Opens the joint spaces between touching bones. At 1-1.5 mm a disc's rim or a facet joint is one or
// two voxels of partial volume (200-300 HU) between two cortical plates, above any bone threshold
// that keeps thin bones whole, so every bone's front crosses into its neighbour there and the labels
// meet wherever the fronts happened to. A joint space is a thin dark sheet with a bright plate
// either side: the Hessian at the gap's scale has one large positive eigenvalue (across the sheet)
// and two small ones (along it), and a reach away on both sides along that direction the scan is
// brighter than bone and than the gap by the depth. Such voxels are set to water (0 HU, what a
// joint space holds), so the intensity region is background there. One bright side (a bone's outer surface) or a sheet darker
// than its plates by less than the depth (the texture of cancellous bone) is left alone. An inner
// right-angled edge of a cortical shell is such a valley too: what opens there, inside one bone,
// solidify fills again.
#include <cstdint>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"

namespace osteo::image {

inline constexpr float kJointSpaceHu = 0;

struct JointGapParams {
  static constexpr const char* kStage = "joint_gaps";
  static constexpr const char* kName = "Joint gaps";  // as the filter panel names it
  static constexpr int kVersion = 1;
  double sigmaMm = 1.0;  // the gap's scale: a joint space of 1-3 mm
  // How far either side of the gap the two plates are looked for: right beside it. Cortical plates
  // are 1-2 mm thick; much farther the sample lands in the cancellous bone behind them, hardly
  // brighter than a partial-volume gap (on the neck scans 2.5 mm found fewer facet joints).
  double reachMm = 1.5;
  double boneHu = 180;   // both plates at least this bright
  double depthHu = 20;   // sheet strength, sigma^2 (lambda3 - |lambda1| - |lambda2|), and the plates' contrast, HU
  Plane plane = Plane::Volume3D;
  template <class V>
  void visit(V& v) {
    v("sigma_mm", sigmaMm, Range{0.1, 10}, "Scale of the joint space (Gaussian sigma of the Hessian), mm");
    v("reach_mm", reachMm, Range{0.1, 20}, "Distance either side of the gap at which both bones' plates must be, mm");
    v("bone_hu", boneHu, Range{-4096, 65535}, "Both plates at least this bright (HU)");
    v("depth_hu", depthHu, Range{0, 10000}, "How strongly the gap must be a dark sheet (scale-normalised Hessian) and darker than its plates, HU");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

// The volume given, with its joint spaces set to kJointSpaceHu (in place; plane by plane, each
// thread with a few planes of scratch).
Result<FloatVolume> openJointGaps(FloatVolume in, const JointGapParams& p, TaskContext& ctx);

}  // namespace osteo::image
