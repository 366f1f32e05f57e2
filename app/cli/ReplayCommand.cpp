// osteomesh-cli replay: a workstation project rebuilt headless, its label map written, and with
// --mesh its surfaces, tetrahedra and exports made with the project's own settings.
#include <cstdio>
#include <filesystem>

#include "CommandSupport.h"
#include "document/Replay.h"
#include "document/Settings.h"
#include "document/SessionRecipe.h"
#include "io/Scan.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/MeshStages.h"

namespace osteo::cli {

namespace fs = std::filesystem;

namespace {

// The project's own scan's grid as read (the session's voxel positions become world mm on it); a
// project saved before the grid was stored reads its scan again.
Result<Geometry> projectScanGrid(const document::ProjectState& project) {
  if (project.scanGrid) return *project.scanGrid;  // stored by the workstation: the scan itself is not needed
  if (project.scan == "phantom") return phantom::phantomScan().volume.geom;
  TaskContext ctx;
  auto scan = io::readScan(project.scan, project.seriesUid, ctx);
  if (!scan) return badInput("the project's own scan is needed to place its ROI and bubbles: " + scan.error().message);
  return scan->volume.geom;
}

// The session's recipe (document::recipeFromProject) run on another scan.
int replayOnOtherScan(const document::ProjectState& project, const Args& a, std::vector<pipeline::Stage> meshStages) {
  auto grid = projectScanGrid(project);
  if (!grid) return fail(grid.error());
  auto session = document::recipeFromProject(project, *grid);
  if (!session) return fail(session.error());
  pipeline::Recipe r = std::move(session->recipe);
  r.scan = a.get("scan");
  r.seriesUid = a.get("series");
  r.output = (fs::path(a.get("out")) / "labels.nii.gz").string();
  r.stages.insert(r.stages.end(), meshStages.begin(), meshStages.end());
  if (session->handEdits)
    std::printf("the session's %d hand edit(s) of the labels do not transfer to another scan\n", session->handEdits);
  FileSet outputs;
  if (auto s = outputs.makeFolder(a.get("out")); !s) return fail(s.error());
  return execute(std::move(r), a, nullptr, &outputs);
}

}  // namespace

int replayCommand(const Argv& argv) {
  auto a = parseOr(argv, {"out", "formats", "report", "set", "bits", "scan", "series", "truth", "truth-label"}, {"mesh"}, 1,
                   "replay PROJECT.osteo --out DIR [--scan OTHER [--series UID] [--truth LABELS]] "
                   "[--mesh [--formats inp,...]] [--report REPORT.json]");
  if (!a) return fail(a.error());
  if (!a->has("out")) return fail(badInput("replay needs --out DIR"));
  if (a->has("formats") && !a->has("mesh")) return fail(badInput("--formats needs --mesh"));
  auto bits = labelBits(*a);  // checked before the replay, not after
  if (!bits) return fail(bits.error());
  auto project = document::loadProject(a->positional()[0]);
  if (!project) return fail(project.error());
  pipeline::Recipe r;
  if (a->has("mesh")) {
    // As the session's meshes were made, else as its panels were left, else the defaults.
    const auto saved = document::settingsFromJson(project->settings);
    if (!saved.problems.empty()) return fail(badInput("the project's settings: " + saved.problems));
    pipeline::ExportParams exports = saved.settings.exports;
    exports.directory = a->get("out");
    if (a->has("formats")) exports.formats = formatList(a->get("formats"));
    bool volume = false;
    for (const auto& f : exports.formats)
      if (const auto* format = exporter::findExportFormat(f)) volume |= format->volume;
    if (auto f = pipeline::checkExportFormats(exports.formats, volume); !f) return fail(f.error());
    r.stages.push_back(saved.settings.surfaceToMake());
    if (volume) r.stages.push_back(saved.settings.tetgenToMake());
    r.stages.push_back(exports);
  }
  for (const char* option : {"series", "truth", "truth-label"})
    if (a->has(option) && !a->has("scan")) return fail(badInput(std::string("--") + option + " needs --scan"));
  if (a->has("scan")) return replayOnOtherScan(*project, *a, r.stages);
  TaskContext ctx;
  auto replayed = document::replayProject(*project, ctx);
  if (!replayed) return fail(replayed.error());
  std::printf("replayed %d edit(s) on %s\n", replayed->edits, project->scan.c_str());
  const std::string labelsPath = (fs::path(a->get("out")) / "labels.nii.gz").string();
  io::LabelMap map{std::move(*replayed->labels), std::move(replayed->table)};
  FileSet outputs;  // the label map with the meshes and the report, or nothing
  if (auto s = outputs.makeFolder(a->get("out")); !s) return fail(s.error());
  if (auto s = io::stageLabelMap(outputs, map, labelsPath, *bits); !s) return fail(s.error());
  if (!a->has("mesh")) {
    if (auto s = outputs.commit(); !s) return fail(s.error());
    std::printf("wrote %s\n", labelsPath.c_str());
    return 0;
  }
  r.labels = labelsPath;
  if (auto l = map.table.find(uint8_t(r.find<surface::SurfaceParams>()->label))) r.label = *l;
  const int status = execute(std::move(r), *a, &map, &outputs);
  if (status == 0) std::printf("wrote %s\n", labelsPath.c_str());
  return status;
}

}  // namespace osteo::cli
