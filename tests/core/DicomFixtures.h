#pragma once
// Writes small synthetic CT series with GDCM, for the reader tests.
#include <array>
#include <string>
#include <vector>

#include "image/Volume.h"

namespace osteo::test {

struct DicomSlice {
  std::string fileName;
  std::array<double, 3> position{0, 0, 0};
  std::vector<int16_t> hu;  // rows x columns, stored as hu - intercept (uint16) with slope 1
};

struct DicomSeriesSpec {
  std::string seriesUid = "1.2.826.0.1.3680043.2.1125.99.1";
  int rows = 8, columns = 10;
  double pixelMm = 0.7;
  double intercept = -1024;
  std::vector<DicomSlice> slices;
};

// A series whose slice k is filled with the value 100 * k - 500 (HU) plus a column ramp.
DicomSeriesSpec rampSeries(int slices, double sliceMm);

void writeDicomSeries(const DicomSeriesSpec& spec, const std::string& folder);

}  // namespace osteo::test
