#pragma once
// A recipe: the scan (or a label map), every stage in order with its parameters, the label written
// and the output; segmentation stages, then optionally surface, tetgen and export.
// It is what `osteomesh-cli run` replays, what a preset holds (without scan and output) and what the
// report records. JSON: {"format": "osteomesh-recipe", "version": 1, "scan", "series_uid", "output",
// "label", "label_table" (optional), "stages": [{"stage": id, "version": n, "params": {...}}, ...]}.
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "image/AnisotropicDiffusion.h"
#include "image/ContrastStretch.h"
#include "image/CortexReach.h"
#include "image/Crop.h"
#include "image/GaussianFilter.h"
#include "image/JointGaps.h"
#include "image/MedianFilter.h"
#include "image/WienerFilter.h"
#include "io/SliceCheck.h"
#include "pipeline/MeshStages.h"
#include "segmentation/BubbleSuggestions.h"
#include "segmentation/Classifier.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/EdgeTrim.h"
#include "segmentation/HoleFill.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/JointSplit.h"
#include "segmentation/LabelTable.h"
#include "segmentation/RegionCompetition.h"
#include "segmentation/Solidify.h"
#include "segmentation/TableRemoval.h"

namespace osteo::pipeline {

using Stage = std::variant<io::ReplaceSlicesParams, segmentation::TableRemovalParams, image::CropParams,
                           image::StretchParams, image::AnisoParams, image::GaussianParams, image::MedianParams,
                           image::WienerParams, image::JointGapParams, image::CortexReachParams,
                           segmentation::IntensityRegionParams, segmentation::ClassifyParams,
                           segmentation::SuggestBubblesParams,
                           segmentation::SnakeParams,
                           segmentation::HoleFillParams, segmentation::SolidifyParams, segmentation::EdgeTrimParams,
                           segmentation::JointSplitParams,
                           segmentation::ComponentsParams,
                           surface::SurfaceParams,
                           volmesh::TetParams, ExportParams>;

const char* stageId(const Stage& s);
// Whether a stage is one of the clean-up after the snake (fill_holes, solidify, trim_edges,
// split_joints, components).
bool isCleanup(const Stage& s);

struct Recipe {
  std::string scan;       // DICOM folder or file, NIfTI, NRRD, MHA, Analyze
  std::string labels;     // a label map to start from instead of segmenting (mesh-only recipes)
  std::string seriesUid;  // "" = the folder's only series
  std::string output;     // label map path (.nii.gz, .nii, .nrrd, .mha)
  segmentation::Label label{6, "tibia", {145, 30, 180}};  // what bubbles without a label grow
  // Names and colours of the other labels bubbles carry (optional; else the bones' table or "label N").
  segmentation::LabelTable labelTable;
  // Every label the recipe names: its own, then the table's.
  segmentation::LabelTable namedLabels() const {
    segmentation::LabelTable all = labelTable;
    all.labels.insert(all.labels.begin(), label);
    return all;
  }
  std::vector<Stage> stages;

  template <class P>
  P* find() {
    for (auto& s : stages)
      if (auto* p = std::get_if<P>(&s)) return p;
    return nullptr;
  }
  template <class P>
  const P* find() const {
    return const_cast<Recipe*>(this)->find<P>();
  }
};

nlohmann::json stageToJson(const Stage& s);
Result<Stage> stageFromJson(const nlohmann::json& j);
nlohmann::json recipeToJson(const Recipe& r);
Result<Recipe> recipeFromJson(const nlohmann::json& j);
Result<Recipe> loadRecipe(const std::string& path);
// "stage.field=value" (the command line's --set): sets one parameter of the recipe's first stage of
// that id, checked as a recipe file's would be. The value is read as JSON (5, 0.25, true, [1,2,3],
// "text") or else taken as text (sagittal).
Status setParameter(Recipe& r, const std::string& assignment);
// The recipe as saved (indented JSON and a final newline), for callers that stage it with other files.
std::string recipeText(const Recipe& r);
Status saveRecipe(const Recipe& r, const std::string& path);

}  // namespace osteo::pipeline
