#include "io/LabelMapFile.h"

#include <filesystem>
#include <fstream>
#include <map>

#include "base/AtomicFile.h"
#include "base/JsonText.h"
#include "io/ImageFile.h"

namespace osteo::io {

namespace {

// The image's path without its extension.
std::string stemOf(const std::string& imagePath) {
  std::string base = imagePath;
  for (const char* ext : {".nii.gz", ".nii", ".nrrd", ".mha", ".mhd"}) {
    const std::string e(ext);
    if (base.size() > e.size() && base.compare(base.size() - e.size(), e.size(), e) == 0) {
      base.resize(base.size() - e.size());
      break;
    }
  }
  return base;
}

// The names a list beside a map from another tool gives its values, as datasets ship them
// (STEM.json: [{"value": 1, "name": "clavicula_left", ...}, ...]); nothing if there is no such list
// (a file of another kind of that name is not ours to refuse).
std::map<uint8_t, std::string> namesBeside(const std::string& imagePath) {
  std::ifstream in(stemOf(imagePath) + ".json");
  if (!in) return {};
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (!j.is_array()) return {};
  std::map<uint8_t, std::string> names;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("value") || !e.contains("name") || !e["value"].is_number_integer() || !e["name"].is_string())
      return {};
    const int64_t v = e["value"].get<int64_t>();
    if (v < 1 || v > 255) return {};
    names[uint8_t(v)] = e["name"].get<std::string>();
  }
  return names;
}

}  // namespace

std::string labelSidecarPath(const std::string& imagePath) { return stemOf(imagePath) + ".labels.json"; }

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
  } else {  // another tool's map: named by the list beside it, else as the bones' table numbers them
    map.table = segmentation::tableFor(segmentation::labelsIn(map.labels), {});
    const auto names = namesBeside(path);
    for (auto& l : map.table.labels)
      if (const auto n = names.find(l.value); n != names.end()) l.name = n->second;
  }
  return map;
}

}  // namespace osteo::io
