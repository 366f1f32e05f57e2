#pragma once
// The whole bone from its cortex (as 3D Slicer's Wrap Solidify does): the label is wrapped by a
// closing with a ball (gaps and pores of the cortex narrower than twice its radius are bridged), then
// every cavity the wrap encloses in 3D (marrow, cancellous bone) is filled. Where the scan cuts the
// bone, the edge of the scan closes the cavity; with slice_fill, cross-sections closed in an axial
// slice are filled too (a bone whose end was not segmented). With surround_fill, so is every voxel
// with the bone on both sides of it along nearly every line through it (12 of the 13 lines through a
// voxel and its 26 neighbours): a cavity whose shell has a gap wider than the wrap bridges (an
// epiphysis whose thin cortex the snake left open), while a dent or fossa, open to one side along
// many lines, stays as it is. With a rim (rim_mm > 0 and the scan given), the scan's own thin cortex
// closes the shell where the snake left it open: background voxels at or above rim_hu reached from
// the bone through such voxels within rim_mm join the shell, and a cavity this closes is filled with
// the rim voxels around it, if the bone itself bounds most of it (a cavity closed mostly by bright
// voxels of something else, a neighbour's cortex, is not this bone's). Else it never grows past the
// wrap; it never takes a voxel of another label, and leaves a voxel of background against any other
// label, so two bones are never bridged.
#include <cstdint>
#include <functional>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct SolidifyParams {
  static constexpr const char* kStage = "solidify";
  static constexpr int kVersion = 3;
  double closingMm = 3.0;    // radius of the wrap's closing
  bool sliceFill = true;     // also fill cross-sections closed in axial slices
  bool surroundFill = true;  // also fill voxels the bone surrounds along 12 of the 13 lines through them
  double rimMm = 10.0;       // reach of the rim from the bone, mm (0 = no rim)
  double rimHu = 170.0;      // the rim's voxels: the scan at or above this, HU
  std::vector<int> labels;   // the labels solidified; empty: every label
  template <class V>
  void visit(V& v) {
    v("closing_mm", closingMm, Range{0, 50},
      "Radius of the closing that wraps the cortex, mm, at least twice the scan's coarsest spacing (0 = no closing)");
    v("slice_fill", sliceFill, kAny, "Also fill cross-sections closed in an axial slice");
    v("surround_fill", surroundFill, kAny, "Also fill voxels with the bone on both sides along 12 of the 13 lines through them");
    v("rim_mm", rimMm, Range{0, 50}, "Reach of the rim (the scan's bright voxels joined to the bone that close its shell), mm (0 = none)");
    v("rim_hu", rimHu, Range{-1024, 4000}, "The rim's voxels: the scan at or above this, HU (the bone threshold)");
    v("labels", labels, kAny, "The label values solidified (empty: every label)");
  }
  // Version 1 had no surround fill, version 2 no rim: their recipes replay as they ran.
  void upgradeFrom(int version) {
    if (version < 2) surroundFill = false;
    if (version < 3) rimMm = 0;
  }
};

// Whether the scan under label voxel (i, j, k) is at or above rim_hu: the rim's voxels.
using RimTest = std::function<bool(const Index3&)>;

// The rim test on a scan whose voxel (i, j, k) + offset lies under label voxel (i, j, k).
RimTest brightIn(const image::ScanVolume& scan, const Index3& offset, double hu);

// The wrap's radius on a grid of `spacing`: closing_mm, but at least twice the coarsest spacing. A
// cortex thinner than the slices, oblique to them, reads in each slice as gaps about a slice
// thickness long (2.5 mm slices of a 1 mm cortex: the metaphysis' shell below the threshold over
// several mm), which a wrap scaled for 1 mm voxels leaves open and the marrow behind them hollow.
// At 1-1.5 mm it is closing_mm itself. 0 (no closing) stays 0.
double wrapRadiusMm(const SolidifyParams& p, const Vec3& spacing);

// Solidifies the voxels equal to `label`; returns the voxels added. Without a rim test (a label map
// alone), without the rim.
Result<int64_t> solidify(image::LabelVolume& labels, uint8_t label, const SolidifyParams& p, const TaskContext& ctx,
                         const RimTest& bright = {});
// Each label p.labels names (every one if none), in turn; the voxels added.
Result<int64_t> solidifyLabels(image::LabelVolume& labels, const SolidifyParams& p, const TaskContext& ctx,
                               const RimTest& bright = {});

}  // namespace osteo::segmentation
