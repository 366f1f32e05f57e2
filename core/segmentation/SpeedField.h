#pragma once
// The forces of the region competition, read by every front of a run from one bone probability map
// P in [-1, 1], with no float volume per force: each voxel is one 16-bit value and each force
// (alpha sign(P)|P|^n, beta |P|^m, gamma sign(P)|P|^n, ITK-SNAP's exponents) a table over the 65,536
// values. The values are either P itself as 16-bit fractions (a step of 1/32767, far below what
// moves a contour: the pipeline's filtered image or a classifier's map, half a float map), or the
// scan's own HU with the intensity region's function in the table (the workstation, whose filters
// write HU back into the scan): exact, and no volume at all beside the scan.
#include <cstdint>
#include <memory>
#include <variant>
#include <vector>

#include "image/Crop.h"
#include "image/Volume.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/RegionCompetition.h"

namespace osteo::segmentation {

// The intensity region of a box of the scan, as the speed's source.
struct ScanRegion {
  std::shared_ptr<const image::ScanVolume> scan;
  image::Box box;
  IntensityRegionParams region;
};
using SpeedSource = std::variant<image::FloatVolume, ScanRegion>;

class SpeedField {
 public:
  // A map's memory is handed back as it is read (the map and its 16-bit copy are never both whole).
  SpeedField(SpeedSource source, const SnakeParams& p);
  const Geometry& grid() const { return grid_; }  // the working grid (a scan region's box)
  // Where voxel (i, j, k) of the grid is stored.
  int64_t at(int64_t i, int64_t j, int64_t k) const { return base_ + i + stride_[0] * j + stride_[1] * k; }
  float propagation(int64_t s) const { return prop_[index(s)]; }
  float curvature(int64_t s) const { return curv_.empty() ? curvatureWeight_ : curv_[index(s)]; }
  float advection(int64_t s) const { return adv_[index(s)]; }
  bool advects() const { return !adv_.empty(); }
  float blockedPropagation() const { return blocked_; }  // where another front holds the voxel
  float probability(int64_t s) const { return prob_[index(s)]; }

 private:
  size_t index(int64_t s) const { return size_t(int32_t(values_[s]) + 32768); }
  Geometry grid_;
  std::vector<int16_t> code_;                          // P as fractions of 32767, or
  std::shared_ptr<const image::ScanVolume> scan_;      // the scan, in HU
  const int16_t* values_ = nullptr;
  int64_t base_ = 0, stride_[2] = {0, 0};
  std::vector<float> prob_, prop_, curv_, adv_;  // per value + 32768
  float curvatureWeight_ = 0, blocked_ = -1;
};

// The bubbles (indices into `bubbles`) with no voxel above 0 of the map in their sphere (the centre
// voxel at least; `shift`: the grid's first voxel in scan indices, a sphere read within the grid, a
// bubble whose centre lies off it counted): their fronts shrink away at once and grow nothing.
std::vector<size_t> bubblesOffBone(const SpeedField& f, const std::vector<Bubble>& bubbles, const Index3& shift);

}  // namespace osteo::segmentation
