#pragma once
// A spherical seed of the snake: centre as a voxel index of the scan, radius in millimetres.
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Geometry.h"
#include "base/JsonInteger.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct Bubble {
  std::array<int64_t, 3> center{0, 0, 0};  // voxel index i, j, k
  double radiusMm = 5;
  bool operator==(const Bubble&) const = default;
};

inline void to_json(nlohmann::json& j, const Bubble& b) { j = {{"center", b.center}, {"radius_mm", b.radiusMm}}; }
inline void from_json(const nlohmann::json& j, Bubble& b) {
  const auto& c = j.at("center");
  if (!c.is_array() || c.size() != 3) throw std::invalid_argument("a bubble's center is three voxel indices");
  for (size_t a = 0; a < 3; ++a) b.center[a] = jsonInteger<int64_t>(c[a]);
  j.at("radius_mm").get_to(b.radiusMm);
}

// Signed distance (mm) to the union of the bubbles on grid g, negative inside: the level set the snake
// starts from. `shift` is subtracted from the bubble centres (the ROI's first voxel).
image::FloatVolume bubbleLevelSet(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift);

}  // namespace osteo::segmentation
