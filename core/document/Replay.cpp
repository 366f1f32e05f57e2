#include "document/Replay.h"

#include <array>

#include "image/Crop.h"
#include "io/SliceCheck.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/FilterChain.h"
#include "document/Document.h"

namespace osteo::document {
namespace {

// A filter edit recomputed on `scan`: the chain is deterministic.
Result<image::ScanVolume> filtered(const image::ScanVolume& scan, const nlohmann::json& e, TaskContext& ctx) {
  auto chain = pipeline::chainFromJson(e.contains("chain") ? e.at("chain") : nlohmann::json());
  if (!chain) return chain.error();
  std::optional<image::Box> box;
  if (e.contains("box") && !e.at("box").is_null()) {
    auto b = boxInGrid(e.at("box"), scan.geom);
    if (!b) return b.error();
    box = *b;
  }
  return pipeline::filterScan(scan, *chain, box, ctx);
}

}  // namespace

Error editError(size_t index, const nlohmann::json& e, const std::string& message) {
  return {ErrorKind::BadInput, "edit " + std::to_string(index + 1) + " (" + e.value("op", "?") + ") does not apply: " + message};
}

Result<ReplayedProject> replayProject(const ProjectState& project, TaskContext& ctx) {
  if (project.scan.empty()) return badInput("the project names no scan");
  io::Scan scan;
  if (project.scan == "phantom") {
    scan = phantom::phantomScan();
  } else {
    auto read = io::readScan(project.scan, project.seriesUid, ctx);
    if (!read) return read.error();
    scan = std::move(read).value();
  }
  if (project.replaceDefective)
    if (auto s = io::replaceSlices(scan.volume, io::defectiveSlices(scan.info)); !s) return s.error();
  ReplayedProject d;
  d.info = std::move(scan.info);
  auto volume = std::make_shared<const image::ScanVolume>(std::move(scan.volume));
  Document doc;
  if (auto s = doc.open(volume, nullptr); !s) return s.error();
  const FilterResults filters = replayFilters(std::move(volume), project.edits, ctx);
  if (filters.error && filters.error->kind == ErrorKind::Cancelled) return *filters.error;
  if (auto s = doc.replay(project, filters, false); !s) return s.error();
  d.edits = int(doc.done().size());
  d.volume = doc.volume();
  d.labels = doc.labels();
  try {
    if (project.settings.contains("labels")) d.table = project.settings.at("labels").get<segmentation::LabelTable>();
  } catch (const std::exception& e) {
    return badInput(std::string("the project's label table: ") + e.what());
  }
  std::array<bool, 256> present{};
  for (uint8_t v : d.labels->data) present[v] = true;
  const auto bones = segmentation::LabelTable::bones();
  for (int v = 1; v < 256; ++v)
    if (present[size_t(v)] && !d.table.find(uint8_t(v)))
      d.table.labels.push_back(bones.find(uint8_t(v)).value_or(segmentation::Label{uint8_t(v), "label " + std::to_string(v)}));
  return d;
}

FilterResults replayFilters(std::shared_ptr<const image::ScanVolume> scan, const std::vector<nlohmann::json>& edits,
                            TaskContext& ctx) {
  FilterResults out;
  for (size_t i = 0; i < edits.size() && !out.error; ++i) {
    const auto& e = edits[i];
    try {
      const std::string op = e.at("op").get<std::string>();
      if (op == "crop") {
        auto box = boxInGrid(e.at("box"), scan->geom);
        if (!box) out.error = editError(i, e, box.error().message);
        else scan = std::make_shared<const image::ScanVolume>(image::crop(*scan, *box));
      } else if (op == "filter") {
        auto f = filtered(*scan, e, ctx);
        if (!f) {
          out.error = f.error().kind == ErrorKind::Cancelled ? f.error() : editError(i, e, f.error().message);
        } else {  // shared with the caller: each result is held once
          scan = std::make_shared<const image::ScanVolume>(std::move(f).value());
          out.volumes.push_back(scan);
        }
      }
    } catch (const std::exception& ex) {
      out.error = editError(i, e, ex.what());
    }
  }
  return out;
}

}  // namespace osteo::document
