#pragma once
// The document's parameters, typed: what the workstation's panels set and a project stores under
// "settings" (one journal "set" record per key that changed). Read back with the panels' current
// values (or the defaults) for keys a project does not hold; a key that does not read is named and
// keeps that value. "meshed" holds the parameters the shown meshes were made with, which the panels
// may since have left: a replay or a reopened project remakes those meshes, not the panels' ones.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "image/ContrastStretch.h"
#include "pipeline/FilterChain.h"
#include "pipeline/MeshStages.h"
#include "segmentation/Classifier.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/LabelEdit.h"
#include "segmentation/LabelTable.h"
#include "segmentation/RegionCompetition.h"
#include "surface/SurfaceRecipe.h"
#include "volmesh/TetGenMesher.h"

namespace osteo::document {

struct Meshed {
  std::optional<surface::SurfaceParams> surface;  // the surfaces shown were made with these
  std::optional<volmesh::TetParams> tetgen;       // and the tetrahedra with these
};

// The classification presegmentation as the workstation holds it: the labels the user paints the
// "bone" and "not bone" strokes in (the strokes are label-map edits, so undo, journal and project
// keep them), the forest's size, and the model the last training made. With `use`, the model's
// map is the snake's speed in place of the thresholds'.
struct ClassifierSettings {
  static constexpr const char* kStage = "classifier";  // the settings key (not a recipe stage)
  bool use = false;
  int boneLabel = 6;     // as Settings::activeLabel
  int notBoneLabel = 0;  // 0: not made yet (the first "not bone" stroke adds the label)
  int trees = 8;
  int depth = 8;
  segmentation::Forest model;
  segmentation::ClassifyParams stage() const {  // the recipe stage that gives the same map
    segmentation::ClassifyParams p;
    p.trees = trees;
    p.depth = depth;
    p.model = model;
    return p;
  }
  template <class V>
  void visit(V& v) {
    v("use", use, kAny, "The snake runs on the classifier's map, not the thresholds'");
    v("bone_label", boneLabel, Range{1, 255}, "The label the bone strokes are painted in");
    v("not_bone_label", notBoneLabel, Range{0, 255}, "The label the not-bone strokes are painted in (0: none yet)");
    v("trees", trees, Range{1, 200}, "Trees in the forest");
    v("depth", depth, Range{1, 20}, "Largest depth of a tree");
    v("model", model, kAny, "The forest the last training made");
  }
};

struct Settings {
  pipeline::FilterChain filters;
  image::StretchParams stretch;
  segmentation::IntensityRegionParams region;
  bool regionShown = false;
  segmentation::SnakeParams snake;  // its bubbles included
  ClassifierSettings classifier;
  segmentation::LabelTable labels = segmentation::LabelTable::bones();
  uint8_t activeLabel = 6;
  segmentation::DrawRule drawOver;
  surface::SurfaceParams surface;  // the labels ticked for meshing in `label` and `labels`
  volmesh::TetParams tetgen;
  pipeline::ExportParams exports;
  Meshed meshed;

  // The mesh parameters a replay uses: as the shown meshes were made, else as the panels say.
  surface::SurfaceParams surfaceToMake() const { return meshed.surface.value_or(surface); }
  volmesh::TetParams tetgenToMake() const { return meshed.tetgen.value_or(tetgen); }
};

nlohmann::json settingsToJson(const Settings& s);  // {"filters", "stretch", "region", ..., "meshed"}

struct ReadSettings {
  Settings settings;
  std::string problems;  // "snake: unknown parameter 'itesations'; ..." (empty: every key read)
};
// Keys `j` does not hold keep `base`'s values, as do keys that do not read (named in `problems`).
ReadSettings settingsFromJson(const nlohmann::json& j, const Settings& base = {});

}  // namespace osteo::document
