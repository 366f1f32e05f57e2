#pragma once
// Median (rank-order) filter over a size x size [x size] voxel window (MATLAB medfilt2); borders replicate.
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct MedianParams {
  static constexpr const char* kStage = "median";
  static constexpr const char* kName = "Median";  // as the filter panel names it
  static constexpr int kVersion = 1;
  int size = 7;  // window edge in voxels (odd), reference Table 9.5
  Plane plane = Plane::Sagittal;
  template <class V>
  void visit(V& v) {
    v("size", size, Range{1, 31}, "Window size in voxels (odd)");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

Result<FloatVolume> medianFilter(FloatVolume in, const MedianParams& p, TaskContext& ctx);

}  // namespace osteo::image
