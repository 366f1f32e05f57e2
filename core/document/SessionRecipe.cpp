#include "document/SessionRecipe.h"

#include "base/JsonInteger.h"
#include "image/Crop.h"
#include "io/SliceCheck.h"
#include "pipeline/FilterChain.h"
#include "segmentation/RegionCompetition.h"

namespace osteo::document {
namespace {

// The world corners of a voxel box of grid g (voxel centres), as CropParams::roiMm reads them.
std::vector<double> worldBox(const image::Box& b, const Geometry& g) {
  const Vec3 lo = g.toWorld({double(b.lo[0]), double(b.lo[1]), double(b.lo[2])});
  const Vec3 hi = g.toWorld({double(b.hi[0]), double(b.hi[1]), double(b.hi[2])});
  return {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
}

struct Walk {
  Geometry grid;                            // the document's grid at this point of the edits
  std::vector<pipeline::Stage> filters;     // every filter chain applied, in order
  std::optional<std::vector<double>> roiMm;  // the last snake's ROI
  std::vector<pipeline::Stage> snake;       // its intensity region and snake
  std::vector<pipeline::Stage> after;       // clean-up stages after it
  std::optional<uint8_t> label;
  int handEdits = 0;
};

Status walkLabelEdit(Walk& w, const nlohmann::json& e) {
  if (!e.contains("from")) {
    ++w.handEdits;
    return ok();
  }
  const auto& from = e.at("from");
  std::vector<pipeline::Stage> stages;
  for (const auto& s : from.at("stages")) {
    auto st = pipeline::stageFromJson(s);
    if (!st) return st.error();
    stages.push_back(std::move(st).value());
  }
  if (stages.size() == 2 && std::holds_alternative<segmentation::SnakeParams>(stages[1])) {
    auto& snake = std::get<segmentation::SnakeParams>(stages[1]);
    for (const auto& b : snake.bubbles) {  // to world mm on the grid the snake ran on
      const Vec3 c = w.grid.toWorld({double(b.center[0]), double(b.center[1]), double(b.center[2])});
      snake.bubblesMm.push_back({{c[0], c[1], c[2]}, b.radiusMm, b.label});
    }
    snake.bubbles.clear();
    auto roi = boxFromJson(from.at("roi"));
    if (!roi) return roi.error();
    w.roiMm = worldBox(*roi, w.grid);
    w.snake = std::move(stages);
    w.after.clear();
  } else if (!w.snake.empty()) {
    w.after.insert(w.after.end(), stages.begin(), stages.end());
  }
  if (from.contains("label")) w.label = jsonInteger<uint8_t>(from.at("label"));
  return ok();
}

}  // namespace

Result<SessionRecipe> recipeFromProject(const ProjectState& project, const Geometry& scanGrid) {
  Walk w;
  w.grid = scanGrid;
  try {
    for (const auto& e : project.edits) {
      const std::string op = e.at("op").get<std::string>();
      if (op == "crop") {
        auto box = boxInGrid(e.at("box"), w.grid);
        if (!box) return box.error();
        w.grid = image::cropGeometry(w.grid, *box);
      } else if (op == "filter") {
        auto chain = pipeline::chainFromJson(e.at("chain"));
        if (!chain) return chain.error();
        for (const auto& f : *chain) std::visit([&](const auto& p) { w.filters.push_back(p); }, f);
      } else if (op == "label") {
        if (auto s = walkLabelEdit(w, e); !s) return s.error();
      }
    }
  } catch (const std::exception& ex) {
    return badInput(std::string("the project's edits: ") + ex.what());
  }
  if (w.snake.empty()) return badInput("the session has no snake result to make a recipe of (Finish the snake first)");
  pipeline::Recipe r;
  r.scan = project.scan;  // "phantom": the built-in one, which `run` makes again
  r.seriesUid = project.seriesUid;
  try {
    const auto table = project.settings.contains("labels") ? project.settings.at("labels").get<segmentation::LabelTable>()
                                                          : segmentation::LabelTable::bones();
    const uint8_t value = w.label.value_or(r.label.value);
    r.label = table.find(value).value_or(segmentation::Label{value, "label " + std::to_string(int(value))});
    r.labelTable = table;  // names the other labels the bubbles carry
  } catch (const std::exception& ex) {
    return badInput(std::string("the project's label table: ") + ex.what());
  }
  if (project.replaceDefective) r.stages.push_back(io::ReplaceSlicesParams{});
  image::CropParams crop;
  crop.roiMm = *w.roiMm;
  r.stages.push_back(crop);
  r.stages.insert(r.stages.end(), w.filters.begin(), w.filters.end());
  r.stages.insert(r.stages.end(), w.snake.begin(), w.snake.end());
  r.stages.insert(r.stages.end(), w.after.begin(), w.after.end());
  return SessionRecipe{std::move(r), w.handEdits};
}

}  // namespace osteo::document
