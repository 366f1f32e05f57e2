#pragma once
// Adaptive Wiener filter, reference eq. 5.3 (MATLAB wiener2):
//   out = m + max(0, v - n) / max(v, n) * (I - m)
// with m, v the mean and variance over a size x size [x size] window and n the noise variance:
// the mean of v over the slice (or volume in 3D) unless given. Borders replicate.
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct WienerParams {
  static constexpr const char* kStage = "wiener";
  static constexpr const char* kName = "Wiener";  // as the filter panel names it
  static constexpr int kVersion = 1;
  int size = 7;         // window edge in voxels (odd), reference Table 9.5
  double noise = -1;    // noise variance n (HU^2); negative = the mean of the local variances
  Plane plane = Plane::Sagittal;
  template <class V>
  void visit(V& v) {
    v("size", size, Range{1, 31}, "Window size in voxels (odd)");
    v("noise", noise, Range{-1, 1e12}, "Noise variance n in HU^2; -1 estimates it (eq. 5.3)");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

Result<FloatVolume> wienerFilter(FloatVolume in, const WienerParams& p, TaskContext& ctx);

}  // namespace osteo::image
