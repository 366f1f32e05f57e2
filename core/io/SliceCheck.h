#pragma once
// Slice-consistency check of a loaded scan and the repair of a defective slice.
//  - gaps and non-uniform spacing: from the sorted slice positions (DICOM series);
//  - defective slices: a slice far from both neighbours while they agree with each other, e.g. vhf.316
//    whose content is shifted and cut off. Score = min(|S-S_prev|, |S-S_next|) / |S_prev - S_next|
//    (mean absolute HU differences); a normal slice scores about 0.5-1, a defective one far above.
#include <vector>

#include "io/Scan.h"
#include "base/Params.h"

namespace osteo::io {

struct SliceCheckParams {
  double gapFactor = 1.5;            // a step over 1.5 x the median spacing is a gap
  double spacingTolerance = 0.01;    // relative deviation that counts as non-uniform
  double defectScore = 3.0;          // score above which a slice is defective
  double defectMinHu = 20.0;         // ... and its min difference to its neighbours exceeds this (HU)
};

// The recipe stage that replaces slices by interpolation: the ones listed, and (if `defective`)
// every slice the check reports defective.
struct ReplaceSlicesParams {
  static constexpr const char* kStage = "replace_slices";
  static constexpr int kVersion = 1;
  bool defective = true;
  std::vector<int64_t> slices;
  template <class V>
  void visit(V& v) {
    v("defective", defective, kAny, "Replace every slice reported defective");
    v("slices", slices, kAny, "Further slice indices to replace");
  }
};

// Appends the findings to scan.info.issues.
void checkSlices(Scan& scan, const SliceCheckParams& p = {});

// Replaces slice k (an index along the third voxel axis) by linear interpolation of the nearest
// slices on each side that are not themselves being replaced.
Status replaceSlices(image::ScanVolume& vol, const std::vector<int64_t>& slices);

// Indices of the slices reported defective.
std::vector<int64_t> defectiveSlices(const ScanInfo& info);

// A series with a gap cannot be placed on a regular grid: refused wherever one is built from it.
Status refuseGaps(const ScanInfo& info);

}  // namespace osteo::io
