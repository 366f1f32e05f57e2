#pragma once
// A spherical seed of the snake: centre as a voxel index of the scan, radius in millimetres, and the
// label it grows (0 = the run's own label). Seeds of different labels compete (LabelCompetition).
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Geometry.h"
#include "base/JsonInteger.h"
#include "image/Volume.h"
#include "segmentation/BlockLevelSet.h"

namespace osteo::segmentation {

struct Bubble {
  std::array<int64_t, 3> center{0, 0, 0};  // voxel index i, j, k
  double radiusMm = 5;
  uint8_t label = 0;
  bool operator==(const Bubble&) const = default;
};

// A seed in world millimetres, which transfers to another scan of the same patient position:
// JSON [x, y, z, radius] or [x, y, z, radius, label].
struct BubbleMm {
  std::array<double, 3> center{0, 0, 0};
  double radiusMm = 5;
  uint8_t label = 0;
  bool operator==(const BubbleMm&) const = default;
};

inline void to_json(nlohmann::json& j, const Bubble& b) {
  j = {{"center", b.center}, {"radius_mm", b.radiusMm}};
  if (b.label) j["label"] = b.label;
}
inline void from_json(const nlohmann::json& j, Bubble& b) {
  const auto& c = j.at("center");
  if (!c.is_array() || c.size() != 3) throw std::invalid_argument("a bubble's center is three voxel indices");
  for (size_t a = 0; a < 3; ++a) b.center[a] = jsonInteger<int64_t>(c[a]);
  j.at("radius_mm").get_to(b.radiusMm);
  b.label = j.contains("label") ? jsonInteger<uint8_t>(j.at("label")) : 0;
}

inline void to_json(nlohmann::json& j, const BubbleMm& b) {
  j = {b.center[0], b.center[1], b.center[2], b.radiusMm};
  if (b.label) j.push_back(b.label);
}
inline void from_json(const nlohmann::json& j, BubbleMm& b) {
  if (!j.is_array() || (j.size() != 4 && j.size() != 5))
    throw std::invalid_argument("a bubble_mm is [x, y, z, radius] or [x, y, z, radius, label]");
  for (size_t a = 0; a < 3; ++a) j[a].get_to(b.center[a]);
  j[3].get_to(b.radiusMm);
  b.label = j.size() == 5 ? jsonInteger<uint8_t>(j[4]) : 0;
}

// Signed distance (mm) to the union of the bubbles on grid g, negative inside: the level set the snake
// starts from. `shift` is subtracted from the bubble centres (the ROI's first voxel).
image::FloatVolume bubbleLevelSet(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift);
// The same level set in blocks: values where the contour passes, elsewhere only the side (+-far).
BlockLevelSet bubbleBlocks(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift, float far);

}  // namespace osteo::segmentation
