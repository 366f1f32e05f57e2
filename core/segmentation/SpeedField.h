#pragma once
// The forces of the region competition, read by every front of a run from one bone probability map
// P in [-1, 1]: P is kept once, as 16-bit fractions (half a float map; a step of 1/32767, far below
// what moves a contour), and each force is a table over those values, so ITK-SNAP's exponents
// (alpha sign(P)|P|^n, beta |P|^m, gamma sign(P)|P|^n) cost no volume of their own.
#include <cstdint>
#include <vector>

#include "image/Volume.h"
#include "segmentation/RegionCompetition.h"

namespace osteo::segmentation {

class SpeedField {
 public:
  // The map's memory is handed back as it is read (the two never both take their whole size).
  SpeedField(image::FloatVolume&& probability, const SnakeParams& p);
  const Geometry& grid() const { return grid_; }
  float propagation(int64_t o) const { return prop_[size_t(code_[size_t(o)] + kScale)]; }
  float curvature(int64_t o) const { return curv_.empty() ? curvatureWeight_ : curv_[size_t(code_[size_t(o)] + kScale)]; }
  float advection(int64_t o) const { return adv_[size_t(code_[size_t(o)] + kScale)]; }
  bool curvatureVaries() const { return !curv_.empty(); }
  float curvatureWeight() const { return curvatureWeight_; }
  bool advects() const { return !adv_.empty(); }
  float blockedPropagation() const { return blocked_; }  // where another front holds the voxel
  float probability(int64_t o) const { return float(code_[size_t(o)]) / float(kScale); }

 private:
  static constexpr int kScale = 32767;
  Geometry grid_;
  std::vector<int16_t> code_;
  std::vector<float> prop_, curv_, adv_;  // per code + kScale
  float curvatureWeight_ = 0, blocked_ = -1;
};

}  // namespace osteo::segmentation
