#pragma once
// Reversible edits of a label map. A LabelDelta holds the voxels an edit changed as runs of
// consecutive voxels (x-fastest offsets) sharing one old and one new value, so a brush stroke costs
// a few hundred bytes whatever the volume; undo reverts it, redo applies it, the journal stores it.
// A LabelStroke paints voxels under a draw-over rule (ITK-SNAP's "draw over": all labels, unlabeled
// voxels only, or one chosen label) and records its delta as it goes.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/EnumJson.h"
#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::segmentation {

enum class DrawOver { All, Unlabeled, OneLabel };
inline constexpr std::array<std::pair<DrawOver, const char*>, 3> kDrawOverNames{
    {{DrawOver::All, "all"}, {DrawOver::Unlabeled, "unlabeled"}, {DrawOver::OneLabel, "one_label"}}};
inline void to_json(nlohmann::json& j, DrawOver d) { enumToJson(j, d, kDrawOverNames); }
inline void from_json(const nlohmann::json& j, DrawOver& d) { enumFromJson(j, d, kDrawOverNames); }

struct DrawRule {
  DrawOver mode = DrawOver::All;
  uint8_t only = 0;  // the label that may be overwritten with DrawOver::OneLabel
  bool allows(uint8_t current) const {
    return mode == DrawOver::All || (mode == DrawOver::Unlabeled ? current == 0 : current == only);
  }
};

struct LabelRun {
  int64_t start = 0;
  int32_t length = 0;
  uint8_t before = 0, after = 0;
  bool operator==(const LabelRun&) const = default;
};

class LabelDelta {
 public:
  static LabelDelta between(const image::LabelVolume& before, const image::LabelVolume& after);  // same grid
  // From changed voxels (offset, old value, new value), in any order, each offset once.
  struct Change {
    int64_t offset;
    uint8_t before, after;
  };
  static LabelDelta fromChanges(std::vector<Change> changes);
  // Every voxel of label `from` becomes `into`: two labels merged into one bone.
  static LabelDelta relabel(const image::LabelVolume& labels, uint8_t from, uint8_t into);

  void apply(image::LabelVolume& labels) const;
  void revert(image::LabelVolume& labels) const;
  int64_t voxels() const;
  int64_t bytes() const { return int64_t(runs_.size() * sizeof(LabelRun)); }
  bool empty() const { return runs_.empty(); }
  const std::vector<LabelRun>& runs() const { return runs_; }

  nlohmann::json toJson() const;  // flat [start, length, before, after, ...]
  static Result<LabelDelta> fromJson(const nlohmann::json& j, int64_t voxelCount);
  bool operator==(const LabelDelta&) const = default;

 private:
  std::vector<LabelRun> runs_;  // sorted by start, not overlapping
};

class LabelStroke {
 public:
  // value 0 erases. The label map must outlive the stroke.
  LabelStroke(image::LabelVolume& labels, uint8_t value, DrawRule rule) : labels_(labels), value_(value), rule_(rule) {}
  // Paints one voxel if the rule allows; a voxel already painted keeps its first old value.
  void paint(int64_t offset) {
    uint8_t& v = labels_.data[size_t(offset)];
    if (v == value_ || !rule_.allows(v)) return;
    changes_.push_back({offset, v, value_});
    v = value_;
  }
  void paint(int64_t i, int64_t j, int64_t k) { paint(labels_.geom.offset(i, j, k)); }
  int64_t changed() const { return int64_t(changes_.size()); }
  LabelDelta finish() { return LabelDelta::fromChanges(std::move(changes_)); }

 private:
  image::LabelVolume& labels_;
  uint8_t value_;
  DrawRule rule_;
  std::vector<LabelDelta::Change> changes_;
};

}  // namespace osteo::segmentation
