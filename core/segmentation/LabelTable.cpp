#include "segmentation/LabelTable.h"

#include "base/JsonInteger.h"

namespace osteo::segmentation {

void to_json(nlohmann::json& j, const Label& l) {
  j = {{"value", l.value}, {"name", l.name}, {"color", l.color}, {"visible", l.visible}, {"opacity", l.opacity}};
}

void from_json(const nlohmann::json& j, Label& l) {
  l.value = jsonInteger<uint8_t>(j.at("value"));
  j.at("name").get_to(l.name);
  if (j.contains("color")) {
    const auto& c = j.at("color");
    if (!c.is_array() || c.size() != 3) throw std::invalid_argument("a label's color is three values 0..255");
    for (size_t a = 0; a < 3; ++a) l.color[a] = jsonInteger<uint8_t>(c[a]);
  }
  if (j.contains("visible")) j.at("visible").get_to(l.visible);
  if (j.contains("opacity")) j.at("opacity").get_to(l.opacity);
}

void to_json(nlohmann::json& j, const LabelTable& t) { j = t.labels; }
void from_json(const nlohmann::json& j, LabelTable& t) { j.get_to(t.labels); }

LabelTable LabelTable::bones() {
  return {{{1, "humerus", {230, 25, 75}},
           {2, "radius", {60, 180, 75}},
           {3, "ulna", {255, 225, 25}},
           {4, "femur", {0, 130, 200}},
           {5, "patella", {245, 130, 48}},
           {6, "tibia", {145, 30, 180}},
           {7, "fibula", {70, 240, 240}}}};
}

std::optional<Label> LabelTable::find(uint8_t value) const {
  for (const auto& l : labels)
    if (l.value == value) return l;
  return std::nullopt;
}

std::vector<uint8_t> labelsIn(const image::LabelVolume& labels) {
  std::array<bool, 256> seen{};
  for (uint8_t v : labels.data) seen[v] = true;
  std::vector<uint8_t> out;
  for (int v = 1; v < 256; ++v)
    if (seen[size_t(v)]) out.push_back(uint8_t(v));
  return out;
}

Result<std::vector<uint8_t>> labelsChosen(const image::LabelVolume& labels, const std::vector<int>& chosen, const char* stage) {
  std::array<bool, 256> wanted{};
  for (int l : chosen) {
    if (l < 1 || l > 255) return badInput(std::string(stage) + ": labels must be label values in [1, 255]");
    wanted[size_t(l)] = true;
  }
  std::vector<uint8_t> out = labelsIn(labels);
  if (!chosen.empty()) std::erase_if(out, [&](uint8_t v) { return !wanted[v]; });
  return out;
}

LabelTable tableFor(const std::vector<uint8_t>& values, const LabelTable& given) {
  static const LabelTable bones = LabelTable::bones();
  LabelTable out;
  for (uint8_t v : values)
    out.labels.push_back(given.find(v).value_or(bones.find(v).value_or(Label{v, "label " + std::to_string(int(v)), {uint8_t(v * 97), uint8_t(255 - v * 57), uint8_t(v * 151)}})));
  return out;
}

std::string nameOf(uint8_t value, const LabelTable& first, const LabelTable& second) {
  auto l = first.find(value);
  if (!l) l = second.find(value);
  return tableFor({value}, l ? LabelTable{{*l}} : LabelTable{}).labels[0].name;
}

}  // namespace osteo::segmentation
