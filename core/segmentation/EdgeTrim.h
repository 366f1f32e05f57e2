#pragma once
// Trims the partial-volume halo off the bones' surfaces. A voxel half in the bone reads between the
// soft tissue's and the cortex's HU, so a fixed threshold low enough to keep a thin or dim cortex
// also takes a layer of voxels that are mostly soft tissue, and on a small bone at 1.5 mm that layer
// is a third of its volume. How far a voxel lies between the darkest and the brightest voxel around
// it (0 = soft tissue, 1 = the cortex's peak) does not depend on the scan's contrast or blur: voxels
// of the label's surface below `fraction` of the way are taken off, layer by layer, up to depth_mm
// deep. Only voxels facing the background change: a boundary between two labels stays where it is,
// and a thin plate, its own brightest voxel, stays whole.
// Measured against the tissues instead (scale "tissues"), the way runs from the soft tissue around
// the voxel (the median of the unlabelled voxels within reach) to its bone (the median of the label's
// inner voxels, those with no face on another value, within reach): by the linear mix of the two, the
// share of the voxel that is bone, so 0.5 keeps the voxels mostly in the bone. A surface with no inner
// voxel of its label within reach (a plate thinner than the scan's blur) is not measured and stays.
#include <cstdint>
#include <string>
#include <vector>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct EdgeTrimParams {
  static constexpr const char* kStage = "trim_edges";
  static constexpr int kVersion = 2;
  double fraction = 0.15;  // of the way along the scale
  double reachMm = 3.0;    // the neighbourhood: this far from the voxel along each axis
  double depthMm = 3.0;    // how deep under the label's surface the trim may go
  std::string scale = "extremes";  // or "tissues"
  std::vector<int> labels;         // the labels trimmed; empty: every label
  template <class V>
  void visit(V& v) {
    v("fraction", fraction, Range{0, 1},
      "Surface voxels below this fraction of the way along the scale (from the darkest to the brightest voxel around "
      "them, or from the soft tissue to the bone) are trimmed");
    v("reach_mm", reachMm, Range{0, 50}, "The neighbourhood: this far from the voxel along each axis, mm");
    v("depth_mm", depthMm, Range{0, 50}, "How deep under the label's surface the trim may go, mm (0 = no trim)");
    v("scale", scale, kAny,
      "extremes: from the darkest to the brightest voxel within reach; tissues: from the soft tissue's median to "
      "the bone's (the label's inner voxels) within reach, the voxel's share of bone");
    v("labels", labels, kAny, "The label values trimmed (empty: every label)");
  }
};

// Trims the labels of `labels` that p names (all if none) against `scan` (the same grid); returns the voxels trimmed.
Result<int64_t> trimEdges(image::LabelVolume& labels, const image::ScanVolume& scan, const EdgeTrimParams& p,
                          const TaskContext& ctx);

}  // namespace osteo::segmentation
