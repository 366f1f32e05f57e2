#pragma once
// A spherical seed of the snake: centre as a voxel index of the scan, radius in millimetres.
#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Geometry.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct Bubble {
  std::array<int64_t, 3> center{0, 0, 0};  // voxel index i, j, k
  double radiusMm = 5;
  bool operator==(const Bubble&) const = default;
};

inline void to_json(nlohmann::json& j, const Bubble& b) { j = {{"center", b.center}, {"radius_mm", b.radiusMm}}; }
inline void from_json(const nlohmann::json& j, Bubble& b) {
  j.at("center").get_to(b.center);
  j.at("radius_mm").get_to(b.radiusMm);
}

// Signed distance (mm) to the union of the bubbles on grid g, negative inside: the level set the snake
// starts from. `shift` is subtracted from the bubble centres (the ROI's first voxel).
image::FloatVolume bubbleLevelSet(const Geometry& g, const std::vector<Bubble>& bubbles, const Index3& shift);

}  // namespace osteo::segmentation
