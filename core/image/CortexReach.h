#pragma once
// Takes away what is as bright as bone but far from any cortex: blood and contrast. On a contrast
// CT a vein or artery reads 190-260 HU, above the bone threshold, and where it touches a bone the
// bone's front runs on along it (on the neck scans C1's front ran down the internal jugular vein to
// the scan's last slice, three times the vertebra's volume). Bone is never far from its cortex: the
// cancellous core of a vertebral body lies within a centimetre of its shell, while a vessel 15 mm
// wide has no voxel of cortical brightness anywhere near its axis. A voxel at or above bone_hu with
// no voxel at cortex_hu within reach_mm is set to water (0 HU), so the intensity region is
// background there and the vessel's chain is cut where it leaves the bone. A bone's cavity that
// this opens (the core of a large epiphysis) is enclosed by the cortex, and solidify fills it again.
#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"

namespace osteo::image {

inline constexpr float kOffCortexHu = 0;  // water: what is left where a vessel was taken away

struct CortexReachParams {
  static constexpr const char* kStage = "cortex_reach";
  static constexpr const char* kName = "Cortex reach";  // as the filter panel names it
  static constexpr int kVersion = 1;
  // On both neck scans any reach from 9 to 12 mm cut the vein and changed no bone the reference
  // names by more than 0.003 Dice; 6 mm took the cores of s0002's vertebrae and scapulae too.
  double reachMm = 12;
  double cortexHu = 400;  // cortical bone at 1-1.5 mm voxels reads 500-1500 HU; blood, even with contrast, under 350
  double boneHu = 180;    // the voxels judged: as bright as the bone threshold
  Plane plane = Plane::Volume3D;
  template <class V>
  void visit(V& v) {
    v("reach_mm", reachMm, Range{0.5, 100}, "A bone-bright voxel with no cortex this near is blood or contrast, mm");
    v("cortex_hu", cortexHu, Range{-4096, 65535}, "Cortex: voxels at least this bright (HU)");
    v("bone_hu", boneHu, Range{-4096, 65535}, "The voxels judged: at least this bright (HU)");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

// The volume given (in place), with bone-bright voxels out of the cortex's reach set to kOffCortexHu.
Result<FloatVolume> dropFarFromCortex(FloatVolume in, const CortexReachParams& p, TaskContext& ctx);

}  // namespace osteo::image
