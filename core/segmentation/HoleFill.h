#pragma once
// Hole filling per axial slice (MATLAB imfill(BW, 'holes'), reference Fig. 9.10): background pixels
// not 4-connected to the slice border become foreground. Fills the marrow inside the cortical shell.
#include "image/Volume.h"

namespace osteo::segmentation {

struct HoleFillParams {
  static constexpr const char* kStage = "fill_holes";
  static constexpr int kVersion = 1;
  template <class V>
  void visit(V&) {}
};

// Fills holes of the voxels equal to `label`, writing `label` into them; returns the voxels filled.
int64_t fillHolesAxial(image::LabelVolume& labels, uint8_t label);

}  // namespace osteo::segmentation
