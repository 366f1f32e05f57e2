#pragma once
// A cohort's manifest for `osteomesh-cli batch`: a CSV file, one scan per row. The header names
// the columns: `id` (a unique name, the row's output folder: letters, digits, '.', '_', '-') and
// `scan` are required; `series`, `truth` and `truth_label` are optional; any other column is named
// STAGE.FIELD and sets that parameter of the recipe for its row (an empty cell leaves it), as
// --set does, e.g. `region_competition.bubbles_mm` with [[x, y, z, r], ...] in world millimetres.
// Fields may be quoted ("a, b" and "" for a quote); relative paths are relative to the manifest's
// folder. Every problem is named with its line.
#include <string>
#include <vector>

#include "base/Result.h"

namespace osteo::pipeline {

struct ManifestRow {
  int line = 0;  // in the file (the header is line 1)
  std::string id, scan, series, truth;
  int truthLabel = 0;             // 0: the recipe's label
  std::vector<std::string> sets;  // "STAGE.FIELD=VALUE"
};

// `folder`: what relative paths are relative to.
Result<std::vector<ManifestRow>> parseManifest(const std::string& text, const std::string& folder);
Result<std::vector<ManifestRow>> readManifest(const std::string& path);

// One CSV field, quoted when it must be (for the summary a batch writes).
std::string csvField(const std::string& value);

}  // namespace osteo::pipeline
