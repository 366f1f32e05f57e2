#pragma once
// The mesh half of a recipe: surface (SMOOTH/SDS/SQCS + repair), TetGen, export. Each stage is a
// function from the previous one's result; the recipe runner calls them in order and reports.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/AtomicFile.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "export/Formats.h"
#include "export/InpWriter.h"
#include "export/Materials.h"
#include "export/Provenance.h"
#include "image/Volume.h"
#include "base/Params.h"
#include "segmentation/LabelTable.h"
#include "surface/SurfaceRecipe.h"
#include "volmesh/Quality.h"
#include "volmesh/TetGenMesher.h"

namespace osteo::pipeline {

struct ExportParams {
  static constexpr const char* kStage = "export";
  static constexpr int kVersion = 1;
  std::string directory = ".";
  std::string name = "bone";  // file names: <name>.inp, <name>.msh, ...
  std::vector<std::string> formats{"inp", "msh", "vtu", "stl"};  // ids of exporter::kExportFormats
  exporter::MaterialParams materials;
  exporter::LoadParams load;
  template <class V>
  void visit(V& v) {
    v("directory", directory, kAny, "Folder the files are written to");
    v("name", name, kAny, "Base name of the files");
    v("formats", formats, kAny, "Formats (see osteomesh-cli --help): inp, msh, vtu, stl, ...");
    materials.visit(v);
    load.visit(v);
  }
};

struct TetResult {
  volmesh::TetMesh mesh;
  volmesh::ImproveReport improvement;
  std::vector<volmesh::ElementQuality> quality;
  volmesh::QualitySummary summary;
  bool retried = false;
  std::string switches;
};

// TetGen in a child process (osteomesh-tetgen beside workerExe); if it rejects the surface, the surface is
// repaired and TetGen retried once with its default quality bound (q2.0, no dihedral bound). Then
// the sliver removal pass (TetImprove.h); the report holds the quality before and after it.
Result<TetResult> meshVolume(const surface::Surface& s, const volmesh::TetParams& p, int region,
                             const std::string& workerExe, const TaskContext& ctx, nlohmann::json& report);

// One TetGen run (and sliver removal) per body, merged with the label as each element's region;
// bodies share no node. The report lists each body's TetGen report under "bodies".
Result<TetResult> meshBodies(const surface::LabelSurfaces& bodies, const volmesh::TetParams& p,
                             const std::string& workerExe, const TaskContext& ctx, nlohmann::json& report);

// Every format known, and those that need tetrahedra given them: checked before anything is
// computed or written.
Status checkExportFormats(const std::vector<std::string>& formats, bool withTets);

// Writes every format of `p` into `staged` (the folder too, if missing); the caller commits the set
// with its other outputs, so a failure anywhere leaves no export behind.
Result<nlohmann::json> exportMeshes(const surface::Surface& s, const TetResult* tets, const segmentation::LabelTable& labels,
                                    const image::ScanVolume* scan, const ExportParams& p,
                                    const exporter::Provenance& prov, FileSet& staged);

}  // namespace osteo::pipeline
