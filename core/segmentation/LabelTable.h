#pragma once
// Named, coloured labels of a label map. Value 0 is always background. The default table holds the
// seven bones of the reference, in ITK-SNAP-like distinct colours.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct Label {
  uint8_t value = 1;
  std::string name;
  std::array<uint8_t, 3> color{255, 0, 0};
  bool visible = true;
  double opacity = 1.0;
  bool operator==(const Label&) const = default;
};

void to_json(nlohmann::json& j, const Label& l);
void from_json(const nlohmann::json& j, Label& l);

struct LabelTable {
  std::vector<Label> labels;
  static LabelTable bones();  // humerus=1 ... fibula=7
  std::optional<Label> find(uint8_t value) const;
  bool operator==(const LabelTable&) const = default;
};

// The non-zero values a label map holds, ascending.
std::vector<uint8_t> labelsIn(const image::LabelVolume& labels);
// Those of them a clean-up stage's `labels` names (every one if it names none); an error names the
// stage if a value is not in [1, 255].
Result<std::vector<uint8_t>> labelsChosen(const image::LabelVolume& labels, const std::vector<int>& chosen, const char* stage);
// A table naming `values`: each from `given` if it has it, else from the bones' table, else "label N".
LabelTable tableFor(const std::vector<uint8_t>& values, const LabelTable& given);
// The name of `value`: first's, else second's, else the bones' table's, else "label N".
std::string nameOf(uint8_t value, const LabelTable& first, const LabelTable& second);

void to_json(nlohmann::json& j, const LabelTable& t);
void from_json(const nlohmann::json& j, LabelTable& t);

}  // namespace osteo::segmentation
