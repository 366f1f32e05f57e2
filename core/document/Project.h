#pragma once
// The workstation's document, as data: the scan it shows and every edit on it, so that saving,
// reopening and crash recovery all rebuild exactly the same state. Edits so far: crop to a box
// (undoable); the ROI and the window/level are view state saved with it.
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
  bool replaceDefective = false;  // defective slices interpolated before any crop
  double window = 2000, level = 300;
  std::optional<image::Box> roi;
  std::vector<image::Box> crops;   // applied in order
  std::vector<image::Box> redo;    // undone crops, most recent last
  bool operator==(const ProjectState&) const = default;
};

nlohmann::json toJson(const ProjectState& s);
Result<ProjectState> projectFromJson(const nlohmann::json& j);

// Journal records: {"op": "open", "scan", "series_uid"} | {"op": "crop", "box"} | {"op": "undo"} |
// {"op": "redo"} | {"op": "replace_defective"} | {"op": "roi", "box" (or null)} | {"op": "window_level", "window", "level"} |
// {"op": "state", ...ProjectState} (a whole state, e.g. a project opened from disk).
Status applyRecord(ProjectState& s, const nlohmann::json& record);
nlohmann::json cropRecord(const image::Box& b);
nlohmann::json roiRecord(const std::optional<image::Box>& b);

Status saveProject(const ProjectState& s, const std::string& folder);  // NAME.osteo/project.json
Result<ProjectState> loadProject(const std::string& folder);

}  // namespace osteo::document
