#pragma once
// Surface smoothing without changing the topology (reference ch. 7):
//  - laplacian: eq. 7.1, x <- x + lambda * sum_j (x_j - x), vtkSmoothPolyDataFilter, as ParaView's Smooth;
//  - windowed_sinc: Taubin's windowed-sinc low-pass (vtkWindowedSincPolyDataFilter), which does not
//    shrink the surface: the default.
#include "base/EnumJson.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "pipeline/Params.h"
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
  template <class V>
  void visit(V& v) {
    v("method", method, pipeline::kAny, "windowed_sinc (keeps volume) or laplacian (eq. 7.1)");
    v("iterations", iterations, pipeline::Range{0, 10000}, "Number of smoothing iterations");
    v("relaxation", relaxation, pipeline::Range{0, 1}, "Laplacian step lambda of eq. 7.1");
    v("convergence", convergence, pipeline::Range{0, 1}, "Laplacian convergence, fraction of the diagonal");
    v("pass_band", passBand, pipeline::Range{1e-4, 2}, "Windowed-sinc pass band");
  }
};

Result<Surface> smooth(const Surface& in, const SmoothParams& p, const TaskContext& ctx);

}  // namespace osteo::surface
