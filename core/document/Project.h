#pragma once
// The workstation's document, as data: the scan it shows and every edit on it, so that saving,
// reopening and crash recovery all rebuild exactly the same state. Undoable edits (crop to a box, a
// filter chain applied, a label-map change as runs of voxels) are kept in order with the undone ones;
// the ROI, the window/level and the panels' parameters (filter chain, stretch curve, thresholds,
// bubbles and snake weights, label table) are saved with them.
// A project is a folder NAME.osteo holding project.json; the journal of the running session lives
// beside the autosave in the session folder (see Session).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "image/Crop.h"

namespace osteo::document {

struct ProjectState {
  std::string scan;       // path of the scan, or "phantom" for the bundled phantom
  std::string seriesUid;
  // The scan's grid as read, before any crop: the session's voxel positions (ROI, bubbles) become
  // world millimetres on it, so a replay on another scan does not need this one.
  std::optional<Geometry> scanGrid;
  bool replaceDefective = false;  // defective slices interpolated before any crop
  double window = 2000, level = 300;
  std::optional<image::Box> roi;
  std::vector<nlohmann::json> edits;  // undoable edit records (crop, filter, label), applied in order
  std::vector<nlohmann::json> redo;   // undone edits, most recent last
  nlohmann::json settings = nlohmann::json::object();  // panel parameters by name, as the GUI saved them
  int cropCount() const;
  bool operator==(const ProjectState&) const = default;
};

nlohmann::json toJson(const ProjectState& s);
Result<ProjectState> projectFromJson(const nlohmann::json& j);

// Journal records: {"op": "open", "scan", "series_uid", "grid"} | the edits {"op": "crop", "box"},
// {"op": "filter", "chain": [stages], "box" (or null)}, {"op": "label", "what", "runs"} | {"op": "undo"} |
// {"op": "redo"} | {"op": "replace_defective"} | {"op": "roi", "box" (or null)} | {"op": "window_level", "window", "level"} |
// {"op": "set", "key", "value"} (a panel's parameters) | {"op": "state", "project"} (a whole state, e.g. a project opened from disk).
Status applyRecord(ProjectState& s, const nlohmann::json& record);
nlohmann::json openRecord(const std::string& scan, const std::string& seriesUid, const Geometry& grid);
nlohmann::json cropRecord(const image::Box& b);
nlohmann::json gridJson(const Geometry& g);  // {"dims", "spacing", "origin", "direction"}
Result<Geometry> gridFromJson(const nlohmann::json& j);
nlohmann::json roiRecord(const std::optional<image::Box>& b);
nlohmann::json boxJson(const image::Box& b);
Result<image::Box> boxFromJson(const nlohmann::json& j);
// A box read from a record and checked to lie inside `g` (a crop or filter box replayed on its grid).
Result<image::Box> boxInGrid(const nlohmann::json& j, const Geometry& g);
bool isEdit(const nlohmann::json& record);  // crop, filter or label

Status saveProject(const ProjectState& s, const std::string& folder);  // NAME.osteo/project.json
Result<ProjectState> loadProject(const std::string& folder);

}  // namespace osteo::document
