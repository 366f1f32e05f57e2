#include "surface/SurfaceRecipe.h"

#include <chrono>

#include "pipeline/ParamsJson.h"
#include "surface/IsoSurface.h"

namespace osteo::surface {

Result<SurfaceResult> runSurfaceRecipe(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx) {
  if (auto s = pipeline::validate(p); !s) return s.error();
  SurfaceResult r;
  auto t0 = std::chrono::steady_clock::now();
  auto record = [&](const char* name, const Surface& s) {
    const auto now = std::chrono::steady_clock::now();
    r.stages.push_back({name, statsOf(s), std::chrono::duration<double>(now - t0).count()});
    t0 = now;
  };
  auto iso = isoSurface(labels, {p.label}, ctx);
  if (!iso) return iso.error();
  r.iso = std::move(iso).value();
  record("isosurface", r.iso);
  SmoothParams sm;
  sm.method = p.smoothMethod;
  sm.iterations = p.smoothIterations;
  sm.relaxation = p.relaxation;
  sm.convergence = p.convergence;
  sm.passBand = p.passBand;
  auto smoothed = smooth(r.iso, sm, ctx);
  if (!smoothed) return smoothed.error();
  r.smoothed = std::move(smoothed).value();
  record("smooth", r.smoothed);
  if (p.recipe == SurfaceRecipeKind::Smooth) {
    r.final = r.smoothed;
    r.repair.after = r.repair.before = validateSurface(r.final);
    return r;
  }
  Result<Surface> reduced = p.recipe == SurfaceRecipeKind::Sds ? decimate(r.smoothed, {p.reduction, p.featureAngle}, ctx)
                                                               : quadricCluster(r.smoothed, {p.divisions}, ctx);
  if (!reduced) return reduced.error();
  record(p.recipe == SurfaceRecipeKind::Sds ? "decimate" : "quadric_clustering", *reduced);
  // Quadric clustering may leave non-manifold edges, which windowed-sinc smoothing cannot handle
  // gracefully; repairing first, then smoothing, then checking again keeps SQCS watertight.
  RepairParams rp;
  rp.maxDisplacement = p.maxRepairDisplacement;
  Surface base = std::move(reduced).value();
  if (p.recipe == SurfaceRecipeKind::Sqcs) {
    RepairReport pre;
    auto fixed = repairSurface(base, rp, pre);
    if (!fixed) return Error{fixed.error().kind, "SQCS: " + fixed.error().message};
    base = std::move(fixed).value();
  }
  sm.iterations = p.smooth2Iterations;
  auto second = smooth(base, sm, ctx);
  if (!second) return second.error();
  record("smooth2", *second);
  auto repaired = repairSurface(*second, rp, r.repair);
  if (!repaired) return repaired.error();
  r.final = std::move(repaired).value();
  r.repaired = true;
  record("repair", r.final);
  return r;
}

nlohmann::json toJson(const SurfaceResult& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : r.stages)
    stages.push_back({{"stage", s.name},
                      {"elements", s.stats.elements},
                      {"nodes", s.stats.nodes},
                      {"memory_mb", s.stats.memoryMb},
                      {"seconds", s.seconds}});
  return {{"stages", stages}, {"validation", toJson(r.repair)}, {"volume_mm3", signedVolume(r.final)}};
}

}  // namespace osteo::surface
