#include "pipeline/MeshStages.h"

#include <filesystem>
#include <set>

#include "base/AtomicFile.h"
#include "export/SurfaceWriters.h"
#include "export/VolumeWriters.h"
#include "base/ParamsJson.h"

namespace osteo::pipeline {

namespace fs = std::filesystem;

Result<TetResult> meshVolume(const surface::Surface& s, const volmesh::TetParams& p, int region,
                             const std::string& workerExe, const TaskContext& ctx, nlohmann::json& report) {
  TetResult r;
  r.switches = volmesh::tetgenSwitches(p);
  auto m = volmesh::tetrahedralizeInChild(s, p, workerExe, ctx);
  // A rejected surface (or TetGen's crash in its cleanup after rejecting one) is worth a repair
  // and a second try; a size past the time or element cap is not.
  const bool capped = !m && m.error().message.find("the cap of") != std::string::npos;
  if (!m && m.error().kind == ErrorKind::BadInput && !capped) {
    report["first_attempt"] = m.error().message;
    surface::RepairReport rr;
    auto fixed = surface::repairSurface(s, {}, rr);
    if (!fixed) return badInput("TetGen rejected the surface (" + m.error().message + ") and repair failed: " + fixed.error().message);
    volmesh::TetParams relaxed = p;
    relaxed.radiusEdge = 2.0;
    relaxed.minDihedral = 0;
    r.retried = true;
    r.switches = volmesh::tetgenSwitches(relaxed);
    m = volmesh::tetrahedralizeInChild(*fixed, relaxed, workerExe, ctx);
    if (!m) return Error{m.error().kind, "TetGen failed twice, the second time on the repaired surface: " + m.error().message};
  }
  if (!m) return m.error();
  r.mesh = std::move(m).value();
  r.mesh.region.assign(r.mesh.tets.size(), region);
  if (auto st = volmesh::improveMesh(r.mesh, p.improve, ctx, r.improvement); !st) return st.error();
  report["improvement"] = volmesh::toJson(r.improvement);
  r.quality = volmesh::meshQuality(r.mesh);
  r.summary = volmesh::summarize(r.mesh, r.quality);
  report["switches"] = r.switches;
  report["retried"] = r.retried;
  report["quality"] = volmesh::toJson(r.summary);
  return r;
}

Result<TetResult> meshBodies(const surface::LabelSurfaces& bodies, const volmesh::TetParams& p,
                             const std::string& workerExe, const TaskContext& ctx, nlohmann::json& report) {
  if (bodies.size() == 1) return meshVolume(bodies.front().second.final, p, bodies.front().first, workerExe, ctx, report);
  TetResult merged;
  report["bodies"] = nlohmann::json::array();
  for (const auto& [label, r] : bodies) {
    nlohmann::json one;
    auto t = meshVolume(r.final, p, label, workerExe, ctx, one);
    if (!t) return Error{t.error().kind, "label " + std::to_string(label) + ": " + t.error().message};
    one["label"] = label;
    report["bodies"].push_back(one);
    const auto offset = int32_t(merged.mesh.points.size());
    merged.mesh.points.insert(merged.mesh.points.end(), t->mesh.points.begin(), t->mesh.points.end());
    for (auto tet : t->mesh.tets) {
      for (auto& n : tet) n += offset;
      merged.mesh.tets.push_back(tet);
    }
    merged.mesh.region.insert(merged.mesh.region.end(), t->mesh.region.begin(), t->mesh.region.end());
    merged.quality.insert(merged.quality.end(), t->quality.begin(), t->quality.end());
    merged.retried = merged.retried || t->retried;
    merged.switches = t->switches;
    auto& im = merged.improvement;
    im.nodeMoves += t->improvement.nodeMoves;
    im.boundaryMoves += t->improvement.boundaryMoves;
    im.flips23 += t->improvement.flips23;
    im.edgeRemovals += t->improvement.edgeRemovals;
    im.exuded += t->improvement.exuded;
    im.collapsed += t->improvement.collapsed;
    im.seconds += t->improvement.seconds;
    im.rounds = std::max(im.rounds, t->improvement.rounds);
    volmesh::combine(im.before, t->improvement.before);
  }
  merged.summary = volmesh::summarize(merged.mesh, merged.quality);
  merged.improvement.after = merged.summary;
  report["switches"] = merged.switches;
  report["retried"] = merged.retried;
  report["quality"] = volmesh::toJson(merged.summary);
  return merged;
}

Status checkExportFormats(const std::vector<std::string>& formats, bool withTets) {
  for (const std::string& f : formats) {
    const auto* format = exporter::findExportFormat(f);
    if (!format) return badInput("unknown export format '" + f + "' (" + exporter::exportFormatIds(", ") + ")");
    if (format->volume && !withTets) return badInput("format " + f + " needs a volume mesh: add a tetgen stage");
  }
  return ok();
}

Result<nlohmann::json> exportMeshes(const surface::Surface& s, const TetResult* tets, const segmentation::LabelTable& labels,
                                    const image::ScanVolume* scan, const ExportParams& p,
                                    const exporter::Provenance& prov, FileSet& staged) {
  if (auto v = validate(p.materials); !v) return v.error();
  if (auto f = checkExportFormats(p.formats, tets != nullptr); !f) return f.error();
  if (auto st = staged.makeFolder(p.directory); !st) return st.error();
  nlohmann::json files = nlohmann::json::array();
  for (const std::string& f : p.formats) {
    const std::string finalPath = (fs::path(p.directory) / (p.name + exporter::findExportFormat(f)->ending)).string();
    auto staging = staged.stage(finalPath);
    if (!staging) return staging.error();
    const std::string& file = *staging;
    Status st = ok();
    nlohmann::json extra = nlohmann::json::object();
    if (f == "inp") {
      auto mats = exporter::assignMaterials(tets->mesh, p.materials, scan);
      if (!mats) return mats.error();
      auto sum = exporter::writeInp(tets->mesh, labels, *mats, p.load, file, prov);
      if (!sum) return sum.error();
      extra = {{"materials", sum->materials}, {"fixed_nodes", sum->fixedNodes}, {"loaded_nodes", sum->loadedNodes},
               {"elements", sum->elements}, {"nodes", sum->nodes}};
    } else if (f == "msh" || f == "msh22") {
      st = exporter::writeMsh(tets->mesh, labels, file, f == "msh", prov);
    } else if (f == "vtu") {
      auto mats = exporter::assignMaterials(tets->mesh, p.materials, scan);
      if (!mats) return mats.error();
      std::vector<double> rho;
      for (const auto& q : tets->quality) rho.push_back(q.rho);
      st = exporter::writeVtu(tets->mesh, rho, mats->material, file, prov);
    } else if (f == "stl" || f == "stl_ascii") {
      st = exporter::writeStl(s, file, f == "stl", prov);
    } else if (f == "ply") {
      st = exporter::writePly(s, file, prov);
    } else {  // obj
      st = exporter::writeObj(s, file, prov);
    }
    if (!st) return st.error();
    extra["format"] = f;
    extra["file"] = finalPath;
    extra["bytes"] = int64_t(fs::file_size(file));
    files.push_back(extra);
  }
  return files;
}

}  // namespace osteo::pipeline
