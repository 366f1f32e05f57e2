#include "document/Project.h"

#include <filesystem>
#include <fstream>

#include <algorithm>
#include <cmath>

#include "base/AtomicFile.h"
#include "base/JsonFormat.h"
#include "base/JsonInteger.h"
#include "base/JsonText.h"

namespace osteo::document {
namespace {

image::Box boxFrom(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 6) throw std::invalid_argument("a box is six voxel indices");
  std::array<int64_t, 6> v;
  for (size_t i = 0; i < 6; ++i) v[i] = jsonInteger<int64_t>(j[i]);
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
}

Geometry gridFrom(const nlohmann::json& j) {
  Geometry g;
  const auto& dims = j.at("dims");
  const auto& spacing = j.at("spacing");
  const auto& origin = j.at("origin");
  const auto& direction = j.at("direction");
  if (dims.size() != 3 || spacing.size() != 3 || origin.size() != 3 || direction.size() != 9)
    throw std::invalid_argument("a grid is three dims, spacings and origin coordinates and nine direction cosines");
  for (size_t a = 0; a < 3; ++a) {
    g.dims[a] = jsonInteger<int64_t>(dims[a]);
    g.spacing[a] = spacing[a].get<double>();
    g.origin[a] = origin[a].get<double>();
    if (g.dims[a] < 1 || !(g.spacing[a] > 0) || !std::isfinite(g.spacing[a]) || !std::isfinite(g.origin[a]))
      throw std::invalid_argument("a grid needs positive dims and spacings and a finite origin");
    for (size_t b = 0; b < 3; ++b) {
      g.direction[a][b] = direction[3 * a + b].get<double>();
      if (!std::isfinite(g.direction[a][b])) throw std::invalid_argument("a grid's direction cosines must be finite");
    }
  }
  return g;
}

}  // namespace

nlohmann::json gridJson(const Geometry& g) {
  nlohmann::json direction = nlohmann::json::array();
  for (const auto& row : g.direction)
    for (double v : row) direction.push_back(v);
  return {{"dims", g.dims}, {"spacing", g.spacing}, {"origin", g.origin}, {"direction", direction}};
}

Result<Geometry> gridFromJson(const nlohmann::json& j) {
  try {
    return gridFrom(j);
  } catch (const std::exception& e) {
    return badInput(std::string("grid: ") + e.what());
  }
}

nlohmann::json openRecord(const std::string& scan, const std::string& seriesUid, const Geometry& grid) {
  return {{"op", "open"}, {"scan", scan}, {"series_uid", seriesUid}, {"grid", gridJson(grid)}};
}

nlohmann::json boxJson(const image::Box& b) { return {b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]}; }
Result<image::Box> boxFromJson(const nlohmann::json& j) {
  try {
    return boxFrom(j);
  } catch (const std::exception& e) {
    return badInput(std::string("box: ") + e.what());
  }
}

Result<image::Box> boxInGrid(const nlohmann::json& j, const Geometry& g) {
  auto box = boxFromJson(j);
  if (!box) return box.error();
  if (auto s = image::checkBox(*box, g); !s) return s.error();
  return box;
}

bool isEdit(const nlohmann::json& r) {
  const std::string op = r.value("op", "");
  return op == "crop" || op == "filter" || op == "label";
}

int ProjectState::cropCount() const {
  return int(std::count_if(edits.begin(), edits.end(), [](const nlohmann::json& e) { return e.value("op", "") == "crop"; }));
}

nlohmann::json cropRecord(const image::Box& b) { return {{"op", "crop"}, {"box", boxJson(b)}}; }
nlohmann::json roiRecord(const std::optional<image::Box>& b) {
  return {{"op", "roi"}, {"box", b ? boxJson(*b) : nlohmann::json()}};
}

nlohmann::json toJson(const ProjectState& s) {
  return {{"format", "osteomesh-project"},
          {"version", 2},
          {"scan", s.scan},
          {"series_uid", s.seriesUid},
          {"scan_grid", s.scanGrid ? gridJson(*s.scanGrid) : nlohmann::json()},
          {"window", s.window},
          {"level", s.level},
          {"replace_defective", s.replaceDefective},
          {"roi", s.roi ? boxJson(*s.roi) : nlohmann::json()},
          {"edits", s.edits},
          {"redo", s.redo},
          {"settings", s.settings}};
}

Result<ProjectState> projectFromJson(const nlohmann::json& j) {
  if (!isFormat(j, "osteomesh-project")) return badInput("not an OsteoMesh project");
  ProjectState s;
  try {
    s.scan = j.at("scan").get<std::string>();
    s.seriesUid = j.value("series_uid", "");
    if (j.contains("scan_grid") && !j.at("scan_grid").is_null()) s.scanGrid = gridFrom(j.at("scan_grid"));
    s.window = j.value("window", s.window);
    s.level = j.value("level", s.level);
    s.replaceDefective = j.value("replace_defective", false);
    if (j.contains("roi") && !j.at("roi").is_null()) s.roi = boxFrom(j.at("roi"));
    for (const auto& e : j.value("edits", nlohmann::json::array())) {
      if (!isEdit(e)) return badInput("project: '" + jsonText(e) + "' is not an edit");
      s.edits.push_back(e);
    }
    for (const auto& e : j.value("redo", nlohmann::json::array())) {
      if (!isEdit(e)) return badInput("project: '" + jsonText(e) + "' is not an edit");
      s.redo.push_back(e);
    }
    s.settings = j.value("settings", nlohmann::json::object());
    if (!s.settings.is_object()) return badInput("project: settings must be an object");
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
      if (r.contains("grid")) s.scanGrid = gridFrom(r.at("grid"));
    } else if (op == "state") {
      auto p = projectFromJson(r.at("project"));
      if (!p) return p.error();
      s = std::move(p).value();
    } else if (isEdit(r)) {
      if (op == "crop") {
        boxFrom(r.at("box"));
        s.roi.reset();
      }
      s.edits.push_back(r);
      s.redo.clear();
    } else if (op == "undo") {
      if (s.edits.empty()) return badInput("journal: undo with nothing to undo");
      if (s.edits.back().value("op", "") == "crop") s.roi.reset();
      s.redo.push_back(s.edits.back());
      s.edits.pop_back();
    } else if (op == "redo") {
      if (s.redo.empty()) return badInput("journal: redo with nothing to redo");
      if (s.redo.back().value("op", "") == "crop") s.roi.reset();
      s.edits.push_back(s.redo.back());
      s.redo.pop_back();
    } else if (op == "set") {
      s.settings[r.at("key").get<std::string>()] = r.at("value");
    } else if (op == "roi") {
      if (r.at("box").is_null()) s.roi.reset();
      else s.roi = boxFrom(r.at("box"));
    } else if (op == "replace_defective") {
      if (s.cropCount() > 0) return badInput("journal: slices are replaced before cropping");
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
  return writeTextFile((std::filesystem::path(folder) / "project.json").string(), jsonText(toJson(s), 2) + "\n");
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
