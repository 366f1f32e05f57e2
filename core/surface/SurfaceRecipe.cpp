#include "surface/SurfaceRecipe.h"

#include <algorithm>
#include <chrono>

#include "base/ParamsJson.h"
#include "surface/IsoSurface.h"
#include "surface/MeshTopology.h"
#include "surface/SurfaceDistance.h"
#include "surface/Validation.h"

namespace osteo::surface {

namespace {

double percentile95(std::vector<double> v) {
  if (v.empty()) return 0;
  const size_t k = size_t(0.95 * double(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double labelVolumeMm3(const image::LabelVolume& labels, int label) {
  int64_t n = 0;
  for (uint8_t v : labels.data) n += v == label;
  const auto& sp = labels.geom.spacing;
  return double(n) * sp[0] * sp[1] * sp[2];
}

ShapeFigures shapeFigures(double labelVolume, const Surface& iso, const Surface& final, double voxelMm) {
  ShapeFigures f;
  f.labelVolumeMm3 = labelVolume;
  f.volumeMm3 = signedVolume(final);
  f.volumeErrorPercent = f.labelVolumeMm3 > 0 ? 100 * (f.volumeMm3 - f.labelVolumeMm3) / f.labelVolumeMm3 : 0;
  const double limit = 20 * voxelMm;
  std::vector<double> d;
  const SurfaceDistance toIso(iso), toFinal(final);
  for (const auto& p : final.points) d.push_back(toIso(p, limit));
  for (const auto& p : iso.points) d.push_back(toFinal(p, limit));
  f.maxDistanceVoxels = d.empty() ? 0 : *std::max_element(d.begin(), d.end()) / voxelMm;
  f.p95DistanceVoxels = percentile95(std::move(d)) / voxelMm;
  return f;
}

// How far apart touching bodies are kept, in voxels: SQCS moves nodes further (clustering).
int contactReach(const SurfaceParams& p) { return p.recipe == SurfaceRecipeKind::Sqcs ? 2 : 1; }

// The recipe into r, stage by stage. A stage that fails leaves r.final the surface it was given and
// r.failedStage its name, so the caller can show where it failed.
Status runStages(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx, double tetSizeMm,
                 SurfaceResult& r) {
  const auto& sp = labels.geom.spacing;
  const double voxelMm = std::min({sp[0], sp[1], sp[2]});
  auto t0 = std::chrono::steady_clock::now();
  auto record = [&](const char* name, const Surface& s) {
    const auto now = std::chrono::steady_clock::now();
    r.stages.push_back({name, statsOf(s), std::chrono::duration<double>(now - t0).count(), signedVolume(s)});
    t0 = now;
  };
  auto failed = [&r](const char* stage, const Surface& input, Error e) {
    r.failedStage = stage;
    r.final = input;
    return e;
  };
  auto mask = labelForSurface(labels, p.label, contactReach(p), p.topology, ctx, &r.topology);
  if (!mask) return failed("isosurface", {}, mask.error());
  auto iso = isoSurface(*mask, {p.label}, ctx);
  if (!iso) return failed("isosurface", {}, iso.error());
  // One body per label, of its largest piece and the pieces as large as min_piece_mm3: specks and
  // fragments are left out from the start (the repair would drop them at the end), as they are what
  // remeshing and TetGen cannot shape, and so are the surfaces of cavities inside the bone.
  KeptPieces pieces;
  r.iso = keepPieces(*iso, p.minPieceMm3, &pieces);
  r.droppedTriangles = pieces.removedTriangles;
  r.pieces = pieces.pieces;
  record("isosurface", r.iso);
  // The volume the kept surface stands for: the label's voxels, in the proportion the iso-surfaces
  // enclose, so its cavities count as filled (smoothing restores this volume: short of them, it
  // would shrink the bone by up to its bound everywhere). kept: the share of the label's pieces.
  const double isoNet = signedVolume(*iso), isoKept = pieces.keptVolume;
  const double kept = pieces.piecesVolume > 0 ? std::clamp(pieces.keptVolume / pieces.piecesVolume, 0.0, 1.0) : 1.0;
  const double labelVolume = labelVolumeMm3(labels, p.label) * (isoNet > 0 ? isoKept / isoNet : kept);
  SmoothParams sm = p.smooth;
  auto smoothed = smooth(r.iso, sm, ctx, voxelMm, labelVolume);
  if (!smoothed) return failed("smooth", r.iso, smoothed.error());
  r.smoothed = std::move(smoothed).value();
  record("smooth", r.smoothed);
  const RepairParams& rp = p.repair;
  Surface base = r.smoothed;
  if (p.recipe != SurfaceRecipeKind::Smooth) {
    const char* reduction = p.recipe == SurfaceRecipeKind::Sds ? "decimate" : "quadric_clustering";
    Result<Surface> reduced = p.recipe == SurfaceRecipeKind::Sds
                                  ? decimate(r.smoothed, p.decimate, ctx, voxelMm)
                                  : quadricCluster(r.smoothed, p.cluster, ctx, voxelMm);
    if (!reduced) return failed(reduction, base, reduced.error());
    record(reduction, *reduced);
    base = std::move(reduced).value();
    // Quadric clustering may leave non-manifold edges, which smoothing cannot handle gracefully;
    // repairing first, then smoothing, then checking again keeps SQCS watertight.
    if (p.recipe == SurfaceRecipeKind::Sqcs) {
      RepairReport pre;
      auto fixed = repairSurface(base, rp, pre, p.minPieceMm3);
      if (!fixed) return failed("repair", base, Error{fixed.error().kind, "SQCS: " + fixed.error().message});
      base = std::move(fixed).value();
    }
    sm.iterations = p.smooth2Iterations;
    auto second = smooth(base, sm, ctx, voxelMm, labelVolume);
    if (!second) return failed("smooth2", base, second.error());
    record("smooth2", *second);
    base = std::move(second).value();
  }
  if (p.remesh.enabled) {
    auto re = remesh(base, p.remesh, voxelMm, tetSizeMm, ctx, &r.remesh);
    if (!re) return failed("remesh", base, re.error());
    record("remesh", *re);
    base = std::move(re).value();
  }
  r.repair.before = validateSurface(base, r.pieces);
  if (r.repair.before.watertight()) {
    r.repair.after = r.repair.before;
    r.final = std::move(base);
  } else {
    auto repaired = repairSurface(base, rp, r.repair, p.minPieceMm3);
    if (!repaired) return failed("repair", base, repaired.error());
    r.final = std::move(repaired).value();
    r.repaired = true;
    record("repair", r.final);
  }
  r.shape = shapeFigures(labelVolume, r.iso, r.final, voxelMm);
  r.shape.keptPercent = 100 * kept;
  return ok();
}

// A handle two voxels wide that smoothing pinched thinner than the remeshing's finest edge folds
// the remeshed surface, which then falls back to the irregular decimated one (TetGen's needles):
// once, the body is made again with tunnels a voxel wider plugged, kept when its remeshing holds.
// (Plugging only beside the folds was tried: on a neck scan's C1 the tunnel that mattered lay 13
// voxels from the fold.)
Status runRecipe(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx, double tetSizeMm,
                 SurfaceResult& r) {
  if (auto s = runStages(labels, p, ctx, tetSizeMm, r); !s) return s;
  if (!r.remesh.fellBack || p.topology.plugVoxels == 0 || p.topology.plugVoxels >= TopologyParams::kWidestPlug)
    return ok();
  SurfaceParams wider = p;
  ++wider.topology.plugVoxels;
  SurfaceResult again;
  if (auto s = runStages(labels, wider, ctx, tetSizeMm, again); !s)
    return s.error().kind == ErrorKind::Cancelled ? s : ok();  // else the first attempt stands
  if (again.remesh.fellBack) return ok();
  again.topology.widened = true;
  r = std::move(again);
  return ok();
}

}  // namespace

Result<SurfaceResult> runSurfaceRecipe(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx,
                                       double tetSizeMm, SurfaceResult* failed) {
  if (auto s = osteo::validate(p); !s) return s.error();
  SurfaceResult r;
  if (auto s = runRecipe(labels, p, ctx, tetSizeMm, r); !s) {
    if (failed && s.error().kind != ErrorKind::Cancelled) {
      r.failure = s.error().message;
      r.offending = offendingTriangles(r.final);
      *failed = std::move(r);
    }
    return s.error();
  }
  return r;
}

nlohmann::json toJson(const SurfaceResult& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : r.stages)
    stages.push_back({{"stage", s.name},
                      {"elements", s.stats.elements},
                      {"nodes", s.stats.nodes},
                      {"memory_mb", s.stats.memoryMb},
                      {"volume_mm3", s.volumeMm3},
                      {"seconds", s.seconds}});
  return {{"stages", stages},
          {"validation", toJson(r.repair)},
          {"volume_mm3", signedVolume(r.final)},
          {"label_volume_mm3", r.shape.labelVolumeMm3},
          {"volume_error_percent", r.shape.volumeErrorPercent},
          {"p95_distance_voxels", r.shape.p95DistanceVoxels},
          {"max_distance_voxels", r.shape.maxDistanceVoxels},
          {"dropped_fragment_triangles", r.droppedTriangles},
          {"kept_percent", r.shape.keptPercent},
          {"pieces", r.pieces},
          {"topology",
           {{"bridged_voxels", r.topology.bridgedVoxels},
            {"cut_voxels", r.topology.cutVoxels},
            {"plugged_voxels", r.topology.pluggedVoxels},
            {"plugged_tunnels", r.topology.pluggedTunnels},
            {"widened", r.topology.widened}}},
          {"remesh",
           {{"fell_back", r.remesh.fellBack},
            {"crossing_pairs", r.remesh.crossingPairs},
            {"separated_nodes", r.remesh.separatedNodes},
            {"target_mm", r.remesh.targetMm},
            {"min_target_mm", r.remesh.minTargetMm},
            {"min_edge_mm", r.remesh.minEdgeMm},
            {"mean_edge_mm", r.remesh.meanEdgeMm},
            {"max_edge_mm", r.remesh.maxEdgeMm},
            {"min_angle_deg", r.remesh.minAngleDeg}}}};
}

Surface mergedSurface(const LabelSurfaces& r) {
  Surface all;
  for (const auto& [label, res] : r) {
    const auto offset = int32_t(all.points.size());
    all.points.insert(all.points.end(), res.final.points.begin(), res.final.points.end());
    for (auto t : res.final.triangles) all.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
  return all;
}

Result<LabelSurfaces> runSurfaceRecipes(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx,
                                        double tetSizeMm, BodiesReport* report, LabelSurfaces* failed) {
  std::vector<int> wanted = p.labels.empty() ? std::vector<int>{p.label} : p.labels;
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  for (int l : wanted)
    if (l < 1 || l > 255) return badInput("surface: label " + std::to_string(l) + " is outside 1..255");
  BodiesReport rep;
  image::LabelVolume work = labels;
  if (wanted.size() > 1) {
    std::array<bool, 256> meshed{};
    for (int l : wanted) meshed[size_t(l)] = true;
    const auto& d = labels.geom.dims;
    // A bone's voxels within `reach` voxels (in any direction) of another meshed bone are left out,
    // on both sides: touching and nearly touching bones end at least a voxel apart.
    const int64_t reach = contactReach(p);
    std::vector<int64_t> contact;
    for (int64_t k = 0; k < d[2]; ++k)
      for (int64_t j = 0; j < d[1]; ++j)
        for (int64_t i = 0; i < d[0]; ++i) {
          const uint8_t a = labels.at(i, j, k);
          if (!meshed[a]) continue;
          bool near = false;
          for (int64_t c = -reach; c <= reach && !near; ++c)
            for (int64_t b = -reach; b <= reach && !near; ++b)
              for (int64_t e = -reach; e <= reach && !near; ++e) {
                const Index3 n{i + e, j + b, k + c};
                if (!labels.geom.contains(n)) continue;
                const uint8_t o = labels.at(n[0], n[1], n[2]);
                near = o != a && meshed[o];
              }
          if (near) contact.push_back(labels.geom.offset(i, j, k));
        }
    for (int64_t v : contact) work.data[size_t(v)] = 0;
    rep.contactVoxels = int64_t(contact.size());
  }
  LabelSurfaces out;
  for (size_t n = 0; n < wanted.size(); ++n) {
    if (ctx.cancelled()) return cancelledError();
    SurfaceParams q = p;
    q.label = wanted[n];
    q.labels.clear();
    SurfaceResult partial;
    auto r = runSurfaceRecipe(work, q, ctx, tetSizeMm, failed ? &partial : nullptr);
    if (!r) {
      if (failed && r.error().kind != ErrorKind::Cancelled) {
        out.emplace_back(wanted[n], std::move(partial));
        *failed = std::move(out);
      }
      return Error{r.error().kind, "label " + std::to_string(wanted[n]) + ": " + r.error().message};
    }
    out.emplace_back(wanted[n], std::move(r).value());
  }
  std::pair<int, int> first{-1, -1};  // the first two labels whose bodies cross
  std::vector<std::vector<int32_t>> crossing(out.size());  // each body's triangles that cross another body
  if (out.size() > 1) {
    const Surface all = mergedSurface(out);
    std::vector<int> body;
    std::vector<int32_t> start;  // each body's first triangle in `all`
    for (size_t b = 0; b < out.size(); ++b) {
      start.push_back(int32_t(body.size()));
      body.insert(body.end(), out[b].second.final.triangles.size(), int(b));
    }
    for (auto [x, y] : intersectingTriangles(all))
      if (body[size_t(x)] != body[size_t(y)]) {
        if (rep.crossings++ == 0) first = {out[size_t(body[size_t(x)])].first, out[size_t(body[size_t(y)])].first};
        for (int32_t t : {x, y}) crossing[size_t(body[size_t(t)])].push_back(t - start[size_t(body[size_t(t)])]);
      }
  }
  if (report) *report = rep;
  if (rep.crossings > 0) {
    const std::string message = "the bodies of labels " + std::to_string(first.first) + " and " +
                                std::to_string(first.second) + " overlap (" + std::to_string(rep.crossings) +
                                " crossing triangle pairs)";
    if (failed) {
      for (size_t b = 0; b < out.size(); ++b) {
        auto& t = crossing[b];
        std::sort(t.begin(), t.end());
        t.erase(std::unique(t.begin(), t.end()), t.end());
        if (t.empty()) continue;
        out[b].second.failedStage = "bodies";
        out[b].second.failure = message;
        out[b].second.offending = std::move(t);
      }
      *failed = std::move(out);
    }
    return badInput(message);
  }
  return out;
}

nlohmann::json toJson(const LabelSurfaces& r, const BodiesReport& report) {
  if (r.size() == 1) return toJson(r.front().second);
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& [label, res] : r) {
    auto j = toJson(res);
    j["label"] = label;
    bodies.push_back(j);
  }
  return {{"bodies", bodies}, {"contact_voxels_left_out", report.contactVoxels}, {"crossings_between_bodies", report.crossings}};
}

}  // namespace osteo::surface
