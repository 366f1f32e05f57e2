#pragma once
// Removes the scanner table and other non-body objects by morphology (reference Fig. 1.2):
// threshold the body (HU above bodyThreshold), open it with a square of side 2r+1 in each axial
// slice (thin objects such as the table's planks vanish), keep the 3D components of at least
// keepFraction of the largest (so both legs stay), dilate back inside the threshold mask, and set
// every voxel outside to `fill`.
#include "base/Result.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::segmentation {

struct TableRemovalParams {
  static constexpr const char* kStage = "remove_table";
  static constexpr int kVersion = 1;
  double bodyThreshold = -400;  // HU: air and foam cushions fall below
  double openingMm = 5;         // r in mm: objects thinner than 2r vanish
  double keepFraction = 0.1;    // components at least this fraction of the largest are body
  double fill = -1024;          // HU written outside the body
  template <class V>
  void visit(V& v) {
    v("body_threshold", bodyThreshold, Range{-2000, 2000}, "HU above which a voxel may be body");
    v("opening_mm", openingMm, Range{0, 100}, "Opening radius in mm; thinner objects are removed");
    v("keep_fraction", keepFraction, Range{0, 1}, "Keep components of at least this fraction of the largest");
    v("fill", fill, Range{-32768, 32767}, "Value written outside the body (HU)");
  }
};

// 1 inside the body.
template <class T>
image::LabelVolume bodyMask(const image::Volume<T>& in, const TableRemovalParams& p);

// Sets voxels outside the body to p.fill; returns how many of them were above the body threshold
// (the table and other objects removed).
template <class T>
int64_t removeTable(image::Volume<T>& vol, const TableRemovalParams& p);

}  // namespace osteo::segmentation
