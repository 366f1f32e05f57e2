#pragma once
// Intensity-region filter (reference ch. 6, Fig. 6.3; the speed image of ITK-SNAP's threshold mode):
//   P(x) = tanh((x - lower) / s) + tanh((upper - x) / s) - 1,   s = smoothness (HU)
// P is +1 well inside [lower, upper] (bone), -1 well outside and 0 at either threshold.
#include "base/Result.h"
#include "image/Crop.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::segmentation {

struct IntensityRegionParams {
  static constexpr const char* kStage = "intensity_region";
  static constexpr int kVersion = 1;
  double lower = 170;       // HU, reference Table 9.6 (tibia)
  double upper = 2156;      // HU
  double smoothness = 10;   // HU: width of the sigmoid transitions at both thresholds
  bool operator==(const IntensityRegionParams&) const = default;
  template <class V>
  void visit(V& v) {
    v("lower", lower, Range{-4096, 65535}, "Lower threshold (HU)");
    v("upper", upper, Range{-4096, 65535}, "Upper threshold (HU)");
    v("smoothness", smoothness, Range{1e-3, 10000}, "Width of the threshold transitions (HU)");
  }
};

double intensityRegionValue(const IntensityRegionParams& p, double x);
Result<image::FloatVolume> intensityRegion(image::FloatVolume in, const IntensityRegionParams& p);  // in place
// The map of the scan inside `box` (an ROI; its first voxel is the map's first).
Result<image::FloatVolume> intensityRegionIn(const image::ScanVolume& scan, const image::Box& box, const IntensityRegionParams& p);

}  // namespace osteo::segmentation
