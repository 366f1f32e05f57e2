#pragma once
// Runs a recipe from the scan on disk (or a label map) to a bone label map on the scan's full grid
// and, with mesh stages, to surfaces, tetrahedra and exported files; it records for every stage its
// wall time, the process's peak memory so far and its counts (the report).
#include <string>

#include <nlohmann/json.hpp>

#include "base/AtomicFile.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "io/LabelMapFile.h"
#include "io/Scan.h"
#include "pipeline/Recipe.h"

namespace osteo::pipeline {

struct RunOptions {
  std::string tetgenWorker;  // a program beside which osteomesh-tetgen is (osteomesh-cli)
  // Where export stages stage their files, for the caller to commit with its own outputs; without
  // it each export is committed when its stage ends.
  FileSet* outputs = nullptr;
  // A reference label map on the scan's grid: after each stage that changes the labels, the Dice of
  // every label against it goes into that stage's report (dice_per_label), and the last stage's,
  // with the labels' names and voxel counts, into the report's dice_per_label.
  const io::LabelMap* truth = nullptr;
};

struct SegmentResult {
  image::LabelVolume labels;  // on the scan's grid: the label of each bone grown (empty if none made)
  segmentation::LabelTable table;  // names and colours of the labels in `labels`
  nlohmann::json report;      // {"recipe", "scan", "stages": [...], "total_seconds", "peak_rss_mb", ...}
};

// `scan`: an already loaded scan to use instead of reading recipe.scan; `labels`: recipe.labels
// already read (the caller looked at its labels); both are consumed.
Result<SegmentResult> runRecipe(const Recipe& recipe, const RunOptions& options, TaskContext& ctx,
                                io::Scan* scan = nullptr, io::LabelMap* labels = nullptr);

// Those stages on a label map of `scan`'s grid, in order, as a run does them after its snake
// (`seeds`: the bubbles, scan voxels, each with its label, whose components the clean-up keeps):
// what the workstation's "Clean up as the preset" runs. Each stage's figures, in order; on an error
// `labels` is as it was given.
Result<nlohmann::json> cleanUpLabels(image::LabelVolume& labels, const image::ScanVolume& scan, const std::vector<Stage>& stages,
                                     const std::vector<segmentation::Bubble>& seeds, TaskContext& ctx);

// Dice overlap 2|A∩B| / (|A| + |B|) of label a in `x` and label b in `y` (same grid).
Result<double> dice(const image::LabelVolume& x, uint8_t a, const image::LabelVolume& y, uint8_t b);

// Dice of every label present in either map (same value in both), in one pass; in label order.
struct LabelOverlap {
  uint8_t label = 0;
  int64_t voxelsA = 0, voxelsB = 0, both = 0;
  double dice() const { return voxelsA + voxelsB ? 2.0 * double(both) / double(voxelsA + voxelsB) : 0.0; }
};
Result<std::vector<LabelOverlap>> dicePerLabel(const image::LabelVolume& x, const image::LabelVolume& y);
// The same with `x` a box of y's grid whose first voxel is y's voxel `at`: y's voxels outside the box
// count as x's background.
std::vector<LabelOverlap> dicePerLabelAt(const image::LabelVolume& x, const Index3& at, const image::LabelVolume& y);

nlohmann::json scanInfoToJson(const io::ScanInfo& info);

}  // namespace osteo::pipeline
