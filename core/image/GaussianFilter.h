#pragma once
// Gaussian low-pass, reference eq. 5.1: weights exp(-(x^2 + y^2 [+ z^2]) / (2 sigma^2)) over a
// size x size [x size] voxel mask, normalised to sum 1 (MATLAB fspecial('gaussian')); borders replicate.
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct GaussianParams {
  static constexpr const char* kStage = "gaussian";
  static constexpr const char* kName = "Gaussian";  // as the filter panel names it
  static constexpr int kVersion = 1;
  int size = 5;        // mask edge in voxels (odd), reference Table 9.5
  double sigma = 2.0;  // standard deviation in voxels
  Plane plane = Plane::Sagittal;
  template <class V>
  void visit(V& v) {
    v("size", size, Range{1, 63}, "Mask size in voxels (odd)");
    v("sigma", sigma, Range{1e-3, 100}, "Standard deviation sigma in voxels (eq. 5.1)");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

Result<FloatVolume> gaussianFilter(FloatVolume in, const GaussianParams& p, TaskContext& ctx);

// One separable pass of `kernel` (odd length, centred) along `axis` with replicate borders.
FloatVolume convolveAxis(const FloatVolume& in, int axis, const std::vector<double>& kernel, bool threaded);
// The same pass from one buffer of dims values (i fastest) into another, e.g. reused scratch.
void convolveAxisInto(const float* in, float* out, const Index3& dims, int axis, const std::vector<double>& kernel,
                      bool threaded);

}  // namespace osteo::image
