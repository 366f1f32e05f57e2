#pragma once
// The reference's surface recipes (Table 7.1) from a label map, with their parameters as defaults
// (Tables 9.6, 9.7): SMOOTH for visualisation; SDS = smooth -> decimate -> smooth and
// SQCS = smooth -> quadric clustering -> smooth for volume meshing, both followed by validation and
// repair so TetGen gets a watertight surface. Every stage records elements, nodes and memory
// (Table 9.8) and its time.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/EnumJson.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "pipeline/Params.h"
#include "surface/Repair.h"
#include "surface/Simplification.h"
#include "surface/Smoothing.h"

namespace osteo::surface {

enum class SurfaceRecipeKind { Smooth, Sds, Sqcs };
inline constexpr std::array<std::pair<SurfaceRecipeKind, const char*>, 3> kRecipeNames{
    {{SurfaceRecipeKind::Smooth, "smooth"}, {SurfaceRecipeKind::Sds, "sds"}, {SurfaceRecipeKind::Sqcs, "sqcs"}}};
inline void to_json(nlohmann::json& j, SurfaceRecipeKind k) { enumToJson(j, k, kRecipeNames); }
inline void from_json(const nlohmann::json& j, SurfaceRecipeKind& k) { enumFromJson(j, k, kRecipeNames); }

struct SurfaceParams {
  static constexpr const char* kStage = "surface";
  static constexpr int kVersion = 1;
  int label = 6;  // label value meshed
  SurfaceRecipeKind recipe = SurfaceRecipeKind::Sds;
  SmoothMethod smoothMethod = SmoothMethod::WindowedSinc;
  int smoothIterations = 500;     // first smoothing (Tables 9.6, 9.7)
  int smooth2Iterations = 500;    // second smoothing (SDS, SQCS)
  double relaxation = 0.01;       // Laplacian lambda (eq. 7.1)
  double convergence = 0.0;       // Laplacian convergence (Tables 9.6, 9.7: 0)
  double passBand = 0.01;         // windowed sinc
  double reduction = 0.75;        // SDS decimation target (Table 9.6)
  double featureAngle = 15;       // SDS, degrees
  std::array<int, 3> divisions{250, 250, 250};  // SQCS (Table 9.7)
  double maxRepairDisplacement = 0.01;          // fraction of the diagonal
  template <class V>
  void visit(V& v) {
    v("label", label, pipeline::Range{1, 255}, "Label value to mesh");
    v("recipe", recipe, pipeline::kAny, "smooth, sds (smooth-decimate-smooth) or sqcs (smooth-cluster-smooth)");
    v("smooth_method", smoothMethod, pipeline::kAny, "windowed_sinc or laplacian");
    v("smooth_iterations", smoothIterations, pipeline::Range{0, 10000}, "Iterations of the first smoothing");
    v("smooth2_iterations", smooth2Iterations, pipeline::Range{0, 10000}, "Iterations of the second smoothing");
    v("relaxation", relaxation, pipeline::Range{0, 1}, "Laplacian step lambda (eq. 7.1)");
    v("convergence", convergence, pipeline::Range{0, 1}, "Laplacian convergence");
    v("pass_band", passBand, pipeline::Range{1e-4, 2}, "Windowed-sinc pass band");
    v("reduction", reduction, pipeline::Range{0, 0.99}, "Decimation target reduction (SDS)");
    v("feature_angle", featureAngle, pipeline::Range{0, 180}, "Decimation feature angle in degrees (SDS)");
    v("divisions", divisions, pipeline::kAny, "Quadric clustering divisions x, y, z (SQCS)");
    v("max_repair_displacement", maxRepairDisplacement, pipeline::Range{0, 1}, "Repair bound, fraction of the diagonal");
  }
};

struct SurfaceStage {
  std::string name;  // isosurface, smooth, decimate, quadric_clustering, smooth2, repair
  SurfaceStats stats;
  double seconds = 0;
};

struct SurfaceResult {
  Surface iso;       // the iso-surface, for side-by-side views
  Surface smoothed;  // after the first smoothing
  Surface final;     // the recipe's result (repaired unless SMOOTH)
  std::vector<SurfaceStage> stages;
  RepairReport repair;
  bool repaired = false;
};

Result<SurfaceResult> runSurfaceRecipe(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx);
nlohmann::json toJson(const SurfaceResult& r);

}  // namespace osteo::surface
