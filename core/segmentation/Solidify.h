#pragma once
// The whole bone from its cortex (as 3D Slicer's Wrap Solidify does): the label is wrapped by a
// closing with a ball (gaps and pores of the cortex narrower than twice its radius are bridged), then
// every cavity the wrap encloses in 3D (marrow, cancellous bone) is filled. Where the scan cuts the
// bone, the edge of the scan closes the cavity; with slice_fill, cross-sections closed in an axial
// slice are filled too (a bone whose end was not segmented). With surround_fill, so is every voxel
// with the bone on both sides of it along nearly every line through it (12 of the 13 lines through a
// voxel and its 26 neighbours): a cavity whose shell has a gap wider than the wrap bridges (an
// epiphysis whose thin cortex the snake left open), while a dent or fossa, open to one side along
// many lines, stays as it is. It never grows past the wrap, never takes
// a voxel of another label, and leaves a voxel of background against any other label, so two bones
// are never bridged.
#include <cstdint>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct SolidifyParams {
  static constexpr const char* kStage = "solidify";
  static constexpr int kVersion = 2;
  double closingMm = 3.0;    // radius of the wrap's closing
  bool sliceFill = true;     // also fill cross-sections closed in axial slices
  bool surroundFill = true;  // also fill voxels the bone surrounds along 12 of the 13 lines through them
  template <class V>
  void visit(V& v) {
    v("closing_mm", closingMm, Range{0, 50}, "Radius of the closing that wraps the cortex, mm (0 = no closing)");
    v("slice_fill", sliceFill, kAny, "Also fill cross-sections closed in an axial slice");
    v("surround_fill", surroundFill, kAny, "Also fill voxels with the bone on both sides along 12 of the 13 lines through them");
  }
  // Version 1 had no surround fill: its recipes replay as they ran.
  void upgradeFrom(int version) {
    if (version < 2) surroundFill = false;
  }
};

// Solidifies the voxels equal to `label`; returns the voxels added.
Result<int64_t> solidify(image::LabelVolume& labels, uint8_t label, const SolidifyParams& p, const TaskContext& ctx);

}  // namespace osteo::segmentation
