#include "segmentation/LabelEdit.h"

#include <algorithm>

#include "base/JsonInteger.h"

namespace osteo::segmentation {

LabelDelta LabelDelta::between(const image::LabelVolume& before, const image::LabelVolume& after) {
  LabelDelta d;
  const auto n = int64_t(before.data.size());
  for (int64_t i = 0; i < n;) {
    if (before.data[size_t(i)] == after.data[size_t(i)]) {
      ++i;
      continue;
    }
    LabelRun r{i, 0, before.data[size_t(i)], after.data[size_t(i)]};
    while (i < n && before.data[size_t(i)] == r.before && after.data[size_t(i)] == r.after &&
           r.length < INT32_MAX) {
      ++r.length;
      ++i;
    }
    d.runs_.push_back(r);
  }
  return d;
}

LabelDelta LabelDelta::fromChanges(std::vector<Change> changes) {
  std::sort(changes.begin(), changes.end(), [](const Change& a, const Change& b) { return a.offset < b.offset; });
  LabelDelta d;
  for (const Change& c : changes) {
    if (!d.runs_.empty()) {
      LabelRun& last = d.runs_.back();
      if (last.start + last.length == c.offset && last.before == c.before && last.after == c.after &&
          last.length < INT32_MAX) {
        ++last.length;
        continue;
      }
    }
    d.runs_.push_back({c.offset, 1, c.before, c.after});
  }
  return d;
}

LabelDelta LabelDelta::relabel(const image::LabelVolume& labels, uint8_t from, uint8_t into) {
  LabelDelta d;
  if (from == into) return d;
  const int64_t n = int64_t(labels.data.size());
  for (int64_t o = 0; o < n;) {
    if (labels.data[size_t(o)] != from) {
      ++o;
      continue;
    }
    int64_t end = o + 1;
    while (end < n && labels.data[size_t(end)] == from && end - o < INT32_MAX) ++end;
    d.runs_.push_back({o, int32_t(end - o), from, into});
    o = end;
  }
  return d;
}

void LabelDelta::apply(image::LabelVolume& labels) const {
  for (const LabelRun& r : runs_) std::fill_n(labels.data.begin() + r.start, r.length, r.after);
}

void LabelDelta::revert(image::LabelVolume& labels) const {
  for (const LabelRun& r : runs_) std::fill_n(labels.data.begin() + r.start, r.length, r.before);
}

int64_t LabelDelta::voxels() const {
  int64_t n = 0;
  for (const LabelRun& r : runs_) n += r.length;
  return n;
}

nlohmann::json LabelDelta::toJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const LabelRun& r : runs_) {
    j.push_back(r.start);
    j.push_back(r.length);
    j.push_back(r.before);
    j.push_back(r.after);
  }
  return j;
}

Result<LabelDelta> LabelDelta::fromJson(const nlohmann::json& j, int64_t voxelCount) {
  if (!j.is_array() || j.size() % 4 != 0) return badInput("label edit: runs must be a flat array of 4-tuples");
  LabelDelta d;
  int64_t end = 0;
  try {
    for (size_t i = 0; i < j.size(); i += 4) {
      LabelRun r{jsonInteger<int64_t>(j[i]), jsonInteger<int32_t>(j[i + 1]), jsonInteger<uint8_t>(j[i + 2]), jsonInteger<uint8_t>(j[i + 3])};
      if (r.start < end || r.length <= 0 || r.start + r.length > voxelCount)
        return badInput("label edit: run " + std::to_string(i / 4) + " is outside the label map or out of order");
      end = r.start + r.length;
      d.runs_.push_back(r);
    }
  } catch (const std::exception& e) {
    return badInput(std::string("label edit: ") + e.what());
  }
  return d;
}

}  // namespace osteo::segmentation
