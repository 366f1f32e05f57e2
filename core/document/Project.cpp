#include "document/Project.h"

#include <filesystem>
#include <fstream>

#include "base/AtomicFile.h"

namespace osteo::document {
namespace {

nlohmann::json boxJson(const image::Box& b) { return {b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]}; }
image::Box boxFrom(const nlohmann::json& j) {
  const auto v = j.get<std::array<int64_t, 6>>();
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

}  // namespace

nlohmann::json cropRecord(const image::Box& b) { return {{"op", "crop"}, {"box", boxJson(b)}}; }
nlohmann::json roiRecord(const std::optional<image::Box>& b) {
  return {{"op", "roi"}, {"box", b ? boxJson(*b) : nlohmann::json()}};
}

nlohmann::json toJson(const ProjectState& s) {
  nlohmann::json crops = nlohmann::json::array(), redo = nlohmann::json::array();
  for (const auto& b : s.crops) crops.push_back(boxJson(b));
  for (const auto& b : s.redo) redo.push_back(boxJson(b));
  return {{"format", "osteomesh-project"}, {"version", 1},     {"scan", s.scan},
          {"series_uid", s.seriesUid},     {"window", s.window}, {"level", s.level}, {"replace_defective", s.replaceDefective},
          {"roi", s.roi ? boxJson(*s.roi) : nlohmann::json()},  {"crops", crops}, {"redo", redo}};
}

Result<ProjectState> projectFromJson(const nlohmann::json& j) {
  if (!j.is_object() || j.value("format", "") != "osteomesh-project") return badInput("not an OsteoMesh project");
  ProjectState s;
  try {
    s.scan = j.at("scan").get<std::string>();
    s.seriesUid = j.value("series_uid", "");
    s.window = j.value("window", s.window);
    s.level = j.value("level", s.level);
    s.replaceDefective = j.value("replace_defective", false);
    if (j.contains("roi") && !j.at("roi").is_null()) s.roi = boxFrom(j.at("roi"));
    for (const auto& b : j.value("crops", nlohmann::json::array())) s.crops.push_back(boxFrom(b));
    for (const auto& b : j.value("redo", nlohmann::json::array())) s.redo.push_back(boxFrom(b));
  } catch (const std::exception& e) {
    return badInput(std::string("project: ") + e.what());
  }
  return s;
}

Status applyRecord(ProjectState& s, const nlohmann::json& r) {
  try {
    const std::string op = r.at("op").get<std::string>();
    if (op == "open") {
      s = ProjectState{};
      s.scan = r.at("scan").get<std::string>();
      s.seriesUid = r.value("series_uid", "");
    } else if (op == "state") {
      auto p = projectFromJson(r.at("project"));
      if (!p) return p.error();
      s = std::move(p).value();
    } else if (op == "crop") {
      s.crops.push_back(boxFrom(r.at("box")));
      s.redo.clear();
      s.roi.reset();
    } else if (op == "undo") {
      if (s.crops.empty()) return badInput("journal: undo with nothing to undo");
      s.redo.push_back(s.crops.back());
      s.crops.pop_back();
      s.roi.reset();
    } else if (op == "redo") {
      if (s.redo.empty()) return badInput("journal: redo with nothing to redo");
      s.crops.push_back(s.redo.back());
      s.redo.pop_back();
      s.roi.reset();
    } else if (op == "roi") {
      if (r.at("box").is_null()) s.roi.reset();
      else s.roi = boxFrom(r.at("box"));
    } else if (op == "replace_defective") {
      if (!s.crops.empty()) return badInput("journal: slices are replaced before cropping");
      s.replaceDefective = true;
    } else if (op == "window_level") {
      s.window = r.at("window").get<double>();
      s.level = r.at("level").get<double>();
    } else {
      return badInput("journal: unknown record '" + op + "'");
    }
  } catch (const std::exception& e) {
    return badInput(std::string("journal: ") + e.what());
  }
  return ok();
}

Status saveProject(const ProjectState& s, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return ioError("cannot create " + folder + ": " + ec.message());
  return writeTextFile((std::filesystem::path(folder) / "project.json").string(), toJson(s).dump(2) + "\n");
}

Result<ProjectState> loadProject(const std::string& folder) {
  const auto file = std::filesystem::path(folder) / "project.json";
  std::ifstream in(file);
  if (!in) return badInput("no project at " + folder + " (project.json missing)");
  try {
    return projectFromJson(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    return badInput(file.string() + " is not valid JSON: " + e.what());
  }
}

}  // namespace osteo::document
