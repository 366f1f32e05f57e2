#pragma once
// The classifier's random forest: trees of threshold splits on the voxel features, each leaf the
// fraction of bone samples that reached it; its JSON ({"spacing_mm": [x, y, z], "trees": [a flat
// array of nodes per tree]}, or the bare trees of a model from before the spacing was kept) is what
// a recipe stores, checked on reading so that no walk can leave a tree or loop.
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

namespace osteo::segmentation {

inline constexpr int kClassifierFeatures = 8;

struct ForestNode {
  int32_t feature = -1;  // -1: a leaf
  float threshold = 0;   // feature < threshold: left child, else right
  int32_t left = 0;      // index of the left child; the right one follows it
  float bone = 0;        // leaf: the fraction of bone samples that reached it
};

struct Forest {
  std::vector<std::vector<ForestNode>> trees;
  // The voxel size of the scan it was trained on (mm), so that on a scan of another its
  // neighbourhoods span the same millimetres; 0 for a model kept before it was recorded (its
  // neighbourhoods stay the voxels they are).
  std::array<double, 3> spacingMm{0, 0, 0};
  bool empty() const { return trees.empty(); }
};

void to_json(nlohmann::json& j, const Forest& f);
void from_json(const nlohmann::json& j, Forest& f);

}  // namespace osteo::segmentation
