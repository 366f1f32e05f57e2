#include "pipeline/Presets.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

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

Result<nlohmann::json> loadPresetJson(const std::string& name) {
  const fs::path path = fs::path(presetDirectory()) / (name + ".json");
  std::ifstream in(path);
  if (!in) {
    std::string known;
    for (const auto& n : presetNames()) known += " " + n;
    return badInput("no preset '" + name + "'; presets:" + known);
  }
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    return badInput("preset " + path.string() + " is not valid JSON: " + e.what());
  }
}

Result<Recipe> loadPreset(const std::string& name) {
  auto j = loadPresetJson(name);
  if (!j) return j.error();
  return recipeFromJson(*j);
}

}  // namespace osteo::pipeline
