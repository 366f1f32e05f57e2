#pragma once
// Per-bone presets: recipes without scan or output in resources/presets/<bone>.json, carrying the
// reference's filter chain, contrast, thresholds and snake parameters (Tables 9.5-9.7).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "pipeline/Recipe.h"

namespace osteo::pipeline {

// $OSTEO_PRESETS, else the installed share/osteomesh/presets beside the executable, else the source tree's.
std::string presetDirectory();
std::vector<std::string> presetNames();
Result<Recipe> loadPreset(const std::string& name);
// The preset's whole JSON, including the display contrast and the surface recipes.
Result<nlohmann::json> loadPresetJson(const std::string& name);

}  // namespace osteo::pipeline
