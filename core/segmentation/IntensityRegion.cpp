#include "segmentation/IntensityRegion.h"

#include <cmath>

#include "base/Parallel.h"
#include "base/ParamsJson.h"

namespace osteo::segmentation {

double intensityRegionValue(const IntensityRegionParams& p, double x) {
  return std::tanh((x - p.lower) / p.smoothness) + std::tanh((p.upper - x) / p.smoothness) - 1.0;
}

Result<image::FloatVolume> intensityRegion(image::FloatVolume in, const IntensityRegionParams& p) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (!(p.lower < p.upper)) return badInput("intensity_region: lower threshold must be below the upper one");
  parallelFor(0, int64_t(in.data.size()), [&](int64_t i) { in.data[i] = float(intensityRegionValue(p, in.data[i])); });
  return in;
}

Result<image::FloatVolume> intensityRegionIn(const image::ScanVolume& scan, const image::Box& box, const IntensityRegionParams& p) {
  return intensityRegion(image::cropAs<float>(scan, box), p);
}

}  // namespace osteo::segmentation
