#pragma once
// Label maps on disk: the image (uint8 or uint16 voxels) plus a sidecar "<name>.labels.json" with the
// label names, colours, visibility and opacity (NIfTI/NRRD/MHA cannot hold them).
#include <string>

#include "base/AtomicFile.h"
#include "base/Result.h"
#include "image/Volume.h"
#include "segmentation/LabelTable.h"

namespace osteo::io {

struct LabelMap {
  image::LabelVolume labels;
  segmentation::LabelTable table;
};

std::string labelSidecarPath(const std::string& imagePath);
Status writeLabelMap(const LabelMap& map, const std::string& path, int bits = 8);
// Writes the image and its sidecar as part of `files`, which the caller commits with its other outputs.
Status stageLabelMap(FileSet& files, const LabelMap& map, const std::string& path, int bits = 8);
// Labels above 255 are refused. Without a sidecar (a map another tool wrote) the table names the values
// present from a list beside it (STEM.json of {"value", "name"} entries, as datasets ship names), else
// from the bones' table or "label N".
Result<LabelMap> readLabelMap(const std::string& path);

}  // namespace osteo::io
