#pragma once
// Hole filling per axial slice (MATLAB imfill(BW, 'holes'), reference Fig. 9.10): background pixels
// not 4-connected to the slice border become foreground. Fills the marrow inside the cortical shell.
#include <vector>

#include "base/Params.h"
#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct HoleFillParams {
  static constexpr const char* kStage = "fill_holes";
  static constexpr int kVersion = 1;
  std::vector<int> labels;  // the labels filled; empty: every label
  template <class V>
  void visit(V& v) {
    v("labels", labels, kAny, "The label values filled (empty: every label)");
  }
};

// Fills holes of the voxels equal to `label`, writing `label` into them; returns the voxels filled.
int64_t fillHolesAxial(image::LabelVolume& labels, uint8_t label);
// Each label p.labels names (every one if none); the voxels filled.
Result<int64_t> fillHoles(image::LabelVolume& labels, const HoleFillParams& p);

}  // namespace osteo::segmentation
