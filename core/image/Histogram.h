#pragma once
// Intensity histogram of a scan, or of a box inside it: one bin per `binWidth` HU from the minimum
// to the maximum value present.
#include <cstdint>
#include <vector>

#include "image/Crop.h"
#include "image/Volume.h"

namespace osteo::image {

struct IntensityHistogram {
  int lo = 0;            // HU at the left edge of bin 0
  int binWidth = 1;      // HU per bin
  std::vector<int64_t> counts;
  int64_t total = 0;
  double binCentre(size_t b) const { return lo + (double(b) + 0.5) * binWidth; }
};

IntensityHistogram intensityHistogram(const ScanVolume& v, int binWidth = 8, const Box* box = nullptr);

}  // namespace osteo::image
