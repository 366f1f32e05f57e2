#include "pipeline/Presets.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "base/ParamsJson.h"

namespace osteo::pipeline {

namespace fs = std::filesystem;

std::string presetDirectory() {
  if (const char* env = std::getenv("OSTEO_PRESETS")) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "osteomesh" / "presets";
    if (fs::is_directory(installed)) return installed.string();
  }
  return OSTEO_SOURCE_PRESETS;
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(presetDirectory(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

namespace {

Result<Preset> presetFromJson(const nlohmann::json& j, const std::string& path) {
  auto recipe = recipeFromJson(j);
  if (!recipe) return badInput("preset " + path + ": " + recipe.error().message);
  Preset p;
  p.recipe = std::move(recipe).value();
  if (j.contains("description")) {
    if (!j.at("description").is_string()) return badInput("preset " + path + ": \"description\" must be text");
    p.description = j.at("description").get<std::string>();
  }
  if (j.contains("contrast")) {
    auto c = paramsFromJson<ContrastParams>(j.at("contrast"));
    if (!c) return badInput("preset " + path + ": " + c.error().message);
    p.contrast = *c;
  }
  if (j.contains("surface")) {
    const auto& blocks = j.at("surface");
    if (!blocks.is_object()) return badInput("preset " + path + ": \"surface\" must be an object of recipes");
    for (const auto& [name, block] : blocks.items()) {
      surface::SurfaceRecipeKind kind;
      try {
        kind = nlohmann::json(name).get<surface::SurfaceRecipeKind>();
      } catch (const std::exception& e) {
        return badInput("preset " + path + ": surface recipe '" + name + "': " + e.what());
      }
      if (auto s = paramsFromJson<surface::SurfaceParams>(block); !s)
        return badInput("preset " + path + ": surface." + name + ": " + s.error().message);
      p.surface[kind] = block;
    }
  }
  return p;
}

}  // namespace

surface::SurfaceParams Preset::surfaceFor(surface::SurfaceParams base) const {
  // SMOOTH has no table of its own: it takes SDS's (its first smoothing is SMOOTH's one smoothing).
  const auto kind = base.recipe == surface::SurfaceRecipeKind::Smooth ? surface::SurfaceRecipeKind::Sds : base.recipe;
  const auto block = surface.find(kind);
  if (block == surface.end()) return base;
  auto merged = paramsFromJson(block->second, base);  // checked when the preset was loaded
  return merged ? *merged : base;
}

Result<Preset> loadPresetFile(const std::string& name) {
  const fs::path path = fs::path(presetDirectory()) / (name + ".json");
  std::ifstream in(path);
  if (!in) {
    std::string known;
    for (const auto& n : presetNames()) known += " " + n;
    return badInput("no preset '" + name + "'; presets:" + known);
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return badInput("preset " + path.string() + " is not valid JSON: " + e.what());
  }
  return presetFromJson(j, path.string());
}

Result<Recipe> loadPreset(const std::string& name) {
  auto p = loadPresetFile(name);
  if (!p) return p.error();
  return std::move(p->recipe);
}

}  // namespace osteo::pipeline
