#pragma once
// Piecewise-linear histogram stretch (reference ch. 5, Fig. 5.1): control points (input HU, output
// value) sorted by input; values below the first / above the last point take its output (saturation).
#include <array>
#include <vector>

#include "base/Result.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct StretchParams {
  static constexpr const char* kStage = "stretch";
  static constexpr int kVersion = 1;
  std::vector<std::array<double, 2>> points{{-1024, -1024}, {3071, 3071}};  // identity over CT range
  template <class V>
  void visit(V& v) {
    v("points", points, kAny, "Control points [input HU, output value], increasing input");
  }
  // The reference's Table 9.6 form: map [level, level + window] linearly onto [outLow, outHigh].
  static StretchParams fromLevelWindow(double level, double window, double outLow, double outHigh);
};

// Evaluates the curve at x.
double stretchValue(const StretchParams& p, double x);
Status validateStretch(const StretchParams& p);
Result<FloatVolume> contrastStretch(FloatVolume in, const StretchParams& p);  // in place

}  // namespace osteo::image
