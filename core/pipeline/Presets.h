#pragma once
// Per-bone presets: recipes without scan or output in resources/presets/<bone>.json, carrying the
// reference's filter chain, contrast, thresholds and snake parameters (Tables 9.5-9.7).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Params.h"
#include "base/Result.h"
#include "pipeline/Recipe.h"
#include "surface/SurfaceRecipe.h"

namespace osteo::pipeline {

// $OSTEO_PRESETS, else the installed share/osteomesh/presets beside the executable, else the source tree's.
std::string presetDirectory();
std::vector<std::string> presetNames();
// Table 9.6's display contrast: "level" is the lower end of the stretched interval, "window" its width (HU).
struct ContrastParams {
  static constexpr const char* kStage = "contrast";
  static constexpr int kVersion = 1;
  double level = 0;
  double window = 2000;
  template <class V>
  void visit(V& v) {
    v("level", level, Range{-32768, 32767}, "Lower end of the stretched interval (HU)");
    v("window", window, Range{1, 65535}, "Width of the stretched interval (HU)");
  }
};

// A bone's preset: its recipe, and beside it what a recipe does not hold: the display contrast and,
// per surface recipe, the surface fields the reference's tables set (Tables 9.6, 9.7). Every block is
// read through visit() when the preset is loaded, so a wrong type or an unknown field is an error there.
struct Preset {
  std::string description;
  Recipe recipe;
  std::optional<ContrastParams> contrast;
  std::map<surface::SurfaceRecipeKind, nlohmann::json> surface;  // each block checked against SurfaceParams
  // `base` with the bone's fields for base.recipe (SMOOTH: SDS's), if the preset has them.
  surface::SurfaceParams surfaceFor(surface::SurfaceParams base) const;
};

Result<Preset> loadPresetFile(const std::string& name);
Result<Recipe> loadPreset(const std::string& name);

}  // namespace osteo::pipeline
