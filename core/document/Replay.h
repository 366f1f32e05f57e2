#pragma once
// A project's document rebuilt without a display, as the workstation rebuilds it on reopening: the
// scan read again (or the bundled phantom), defective slices replaced if the project did, then every
// edit in order (crops, filter chains, label-map changes as runs of voxels), each checked against the
// volume before it is applied. Undone edits are not applied. The result is the label map the session
// left, voxel for voxel, on the grid the session left it (cropped if it was).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "document/Project.h"
#include "image/Volume.h"
#include "io/Scan.h"
#include "segmentation/LabelTable.h"

namespace osteo::document {

struct ReplayedProject {
  io::ScanInfo info;               // of the scan as read
  std::shared_ptr<const image::ScanVolume> volume;  // after every crop and filter
  std::shared_ptr<image::LabelVolume> labels;       // on that grid
  segmentation::LabelTable table;  // the project's, else the bones of the values present
  int edits = 0;                   // edits applied
};

Result<ReplayedProject> replayProject(const ProjectState& project, TaskContext& ctx);

// "edit 3 (crop) does not apply: ..." for the 0-based `index`-th edit record `e`.
Error editError(size_t index, const nlohmann::json& e, const std::string& message);

// The scan after each filter edit of `edits`, computed in order with the crops between them (label
// edits skipped): the costly part of a replay, for a caller that applies the edits itself (the
// workstation, off its GUI thread). On an edit that does not apply: the volumes before it and the error.
struct FilterResults {
  std::vector<std::shared_ptr<const image::ScanVolume>> volumes;  // one per filter edit, in order
  std::optional<Error> error;  // the first edit that does not apply, named
};
FilterResults replayFilters(std::shared_ptr<const image::ScanVolume> scan, const std::vector<nlohmann::json>& edits,
                            TaskContext& ctx);

}  // namespace osteo::document
