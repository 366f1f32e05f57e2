#pragma once
// Surface smoothing without changing the topology (reference ch. 7):
//  - laplacian: eq. 7.1, x <- x + lambda * sum_j (x_j - x), vtkSmoothPolyDataFilter, as ParaView's Smooth;
//  - windowed_sinc: a low-pass that does not shrink the surface: the default.
// With a displacement bound (the default), no node may move further than max_displacement voxels
// from where it started: each iteration is followed by a projection into that ball, so walls one or
// two voxels thick survive any number of iterations; windowed_sinc then runs as Taubin's lambda|mu
// filter with the same pass band; the volume rims lost is restored by an offset along the normals;
// and any triangles that still cross move back towards the input locally (Untangle.h). With the bound 0 the unconstrained VTK filters run (vtkSmoothPolyDataFilter,
// vtkWindowedSincPolyDataFilter), as ParaView does.
#include "base/EnumJson.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "base/Params.h"
#include "surface/Surface.h"

namespace osteo::surface {

enum class SmoothMethod { WindowedSinc, Laplacian };
inline constexpr std::array<std::pair<SmoothMethod, const char*>, 2> kSmoothNames{
    {{SmoothMethod::WindowedSinc, "windowed_sinc"}, {SmoothMethod::Laplacian, "laplacian"}}};
inline void to_json(nlohmann::json& j, SmoothMethod m) { enumToJson(j, m, kSmoothNames); }
inline void from_json(const nlohmann::json& j, SmoothMethod& m) { enumFromJson(j, m, kSmoothNames); }

struct SmoothParams {
  static constexpr const char* kStage = "smooth";
  static constexpr int kVersion = 1;
  SmoothMethod method = SmoothMethod::WindowedSinc;
  int iterations = 500;      // reference Tables 9.6, 9.7
  double relaxation = 0.01;  // lambda of eq. 7.1 (Laplacian; ParaView's default)
  double convergence = 0.0;  // Laplacian: stop when no node moves more than this fraction of the diagonal
  double passBand = 0.01;    // windowed sinc: pass band in (0, 2); smaller = smoother
  double maxDisplacement = 0.5;  // voxels (of the smallest spacing); 0 = unbounded (the reference's filters)
  template <class V>
  void visit(V& v) {
    v("method", method, kAny, "windowed_sinc (keeps volume) or laplacian (eq. 7.1)");
    v("iterations", iterations, Range{0, 10000}, "Number of smoothing iterations");
    v("relaxation", relaxation, Range{0, 1}, "Laplacian step lambda of eq. 7.1");
    v("convergence", convergence, Range{0, 1}, "Laplacian convergence, fraction of the diagonal");
    v("pass_band", passBand, Range{1e-4, 2}, "Windowed-sinc pass band");
    v("max_displacement", maxDisplacement, Range{0, 100},
      "Largest distance a node may move, in voxels (0 = unbounded)");
  }
};

// voxelMm: the label map's smallest spacing, the unit of maxDisplacement. The bounded smoother ends
// with an offset along the normals (within the bound) that restores targetVolumeMm3 (0 = the input's).
Result<Surface> smooth(const Surface& in, const SmoothParams& p, const TaskContext& ctx, double voxelMm = 1.0,
                       double targetVolumeMm3 = 0);

// Smoothing and projection round convex rims (a wall's edge, a scan's cut face) and so lose volume:
// an offset of every node along its normal restores targetMm3 (Newton steps, dV/d(offset) = area),
// never further than boundMm in all.
void restoreVolume(Surface& s, double targetMm3, double boundMm);

}  // namespace osteo::surface
