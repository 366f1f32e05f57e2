#pragma once
// Bubble suggestions: one seed per bright component of the bone probability map (P > 0, 6-connected)
// of at least a volume, at its deepest voxel (farthest from where P <= 0), with that depth as radius
// (capped), largest components first. The user keeps or deletes them; recipes add them before the snake.
#include <cstdint>
#include <vector>

#include "base/Params.h"
#include "image/Volume.h"
#include "segmentation/Bubble.h"

namespace osteo::segmentation {

struct SuggestBubblesParams {
  static constexpr const char* kStage = "suggest_bubbles";
  static constexpr int kVersion = 1;
  double minVolumeMm3 = 1000;  // smaller bright components (vessels, calcifications, noise) get none
  double maxRadiusMm = 5;
  int maxBubbles = 20;
  template <class V>
  void visit(V& v) {
    v("min_volume_mm3", minVolumeMm3, Range{0, 1e9}, "Smallest bright component that gets a bubble, mm^3");
    v("max_radius_mm", maxRadiusMm, Range{0.1, 100}, "Largest bubble radius, mm");
    v("max_bubbles", maxBubbles, Range{1, 1000}, "At most this many bubbles, largest components first");
  }
};

// `probability`: the intensity region's map in [-1, 1]; `shift`: the index of its first voxel in the
// scan (an ROI's corner), so the bubbles are in the scan's voxel indices.
std::vector<Bubble> suggestBubbles(const image::FloatVolume& probability, const Index3& shift, const SuggestBubblesParams& p);

}  // namespace osteo::segmentation
