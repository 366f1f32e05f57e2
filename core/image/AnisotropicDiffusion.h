#pragma once
// Perona–Malik anisotropic diffusion, reference eq. 5.4 with the exponential conductance of eq. 5.5:
//   I(t+1) = I(t) + lambda * sum_n c(d_n) d_n,   d_n = I(neighbour n) - I,   c(d) = exp(-(d / kappa)^2)
// over the 4 in-plane neighbours (slice-wise) or 6 (3D); borders replicate (no flux out of the image).
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct AnisoParams {
  static constexpr const char* kStage = "aniso";
  static constexpr const char* kName = "Anisotropic diffusion";  // as the filter panel names it
  static constexpr int kVersion = 1;
  int iterations = 10;       // N, reference Table 9.5
  double conductance = 40;   // kappa (HU): differences well above kappa are edges and are kept
  double step = 0.25;        // lambda; stable for lambda <= 1/(number of neighbours): 1/4 in 2D, 1/6 in 3D
  Plane plane = Plane::Sagittal;  // the reference filters each sagittal slice
  template <class V>
  void visit(V& v) {
    v("iterations", iterations, Range{0, 1000}, "Number of diffusion iterations N");
    v("conductance", conductance, Range{1e-3, 1e6}, "Conductance kappa of eq. 5.5 (HU)");
    v("step", step, Range{1e-4, 0.25}, "Diffusion step lambda of eq. 5.4");
    v("plane", plane, kAny, "Plane of the slice-wise filter, or 3d");
  }
};

Result<FloatVolume> anisotropicDiffusion(FloatVolume in, const AnisoParams& p, TaskContext& ctx);

}  // namespace osteo::image
