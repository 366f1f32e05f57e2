#include "io/LabelMapFile.h"

#include <filesystem>
#include <fstream>
#include <set>

#include "base/AtomicFile.h"
#include "base/JsonText.h"
#include "io/ImageFile.h"

namespace osteo::io {

std::string labelSidecarPath(const std::string& imagePath) {
  std::string base = imagePath;
  for (const char* ext : {".nii.gz", ".nii", ".nrrd", ".mha", ".mhd"}) {
    const std::string e(ext);
    if (base.size() > e.size() && base.compare(base.size() - e.size(), e.size(), e) == 0) {
      base.resize(base.size() - e.size());
      break;
    }
  }
  return base + ".labels.json";
}

Status stageLabelMap(FileSet& files, const LabelMap& map, const std::string& path, int bits) {
  if (bits != 8 && bits != 16) return badInput("label maps are written with 8 or 16 bits");
  auto image = files.stage(path);
  if (!image) return image.error();
  Status st = bits == 16 ? writeImage(image::convertVolume<uint16_t>(map.labels), *image) : writeImage(map.labels, *image);
  if (!st) return st;
  return files.stageText(labelSidecarPath(path), jsonText(nlohmann::json(map.table), 2) + "\n");
}

Status writeLabelMap(const LabelMap& map, const std::string& path, int bits) {
  FileSet both;  // the image and its label table appear together or not at all
  if (Status st = stageLabelMap(both, map, path, bits); !st) return st;
  return both.commit();
}

Result<LabelMap> readLabelMap(const std::string& path) {
  auto vol = readImage<uint8_t>(path);
  if (!vol) return badInput(vol.error().message + " (label maps hold labels 0..255)");
  LabelMap map;
  map.labels = std::move(vol).value();
  std::ifstream in(labelSidecarPath(path));
  if (in) {
    try {
      map.table = nlohmann::json::parse(in).get<segmentation::LabelTable>();
    } catch (const std::exception& e) {
      return badInput(labelSidecarPath(path) + " is not a valid label table: " + e.what());
    }
  } else {
    const auto bones = segmentation::LabelTable::bones();
    std::set<uint8_t> present(map.labels.data.begin(), map.labels.data.end());
    for (uint8_t v : present)
      if (v) map.table.labels.push_back(bones.find(v).value_or(segmentation::Label{v, "label " + std::to_string(v)}));
  }
  return map;
}

}  // namespace osteo::io
