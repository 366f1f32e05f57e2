#pragma once
// Separates touching bones where they really meet. Where two labels touch, the boundary the snake
// left is where the fronts happened to meet; this moves it to the narrowest part of the bone between
// them (a watershed on the distance to the background): every voxel within band_mm of another label
// is taken back, then the labels grow again from what is left of each, the deepest voxels first, so
// the fronts meet last at the neck (the joint space, a facet joint, a growth plate's waist).
// Only voxels that were bone change, and only between labels: the union of the bones is kept.
#include <cstdint>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct JointSplitParams {
  static constexpr const char* kStage = "split_joints";
  static constexpr int kVersion = 1;
  double bandMm = 4.0;  // voxels this close to another label are re-assigned
  template <class V>
  void visit(V& v) {
    v("band_mm", bandMm, Range{0, 50}, "Voxels closer than this to another label are re-assigned at the narrowest neck, mm");
  }
};

// Returns the voxels that changed label.
Result<int64_t> splitJoints(image::LabelVolume& labels, const JointSplitParams& p, const TaskContext& ctx);

}  // namespace osteo::segmentation
