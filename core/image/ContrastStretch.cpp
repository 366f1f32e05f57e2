#include "image/ContrastStretch.h"

#include "base/Parallel.h"

namespace osteo::image {

StretchParams StretchParams::fromLevelWindow(double level, double window, double outLow, double outHigh) {
  StretchParams p;
  p.points = {{level, outLow}, {level + window, outHigh}};
  return p;
}

Status validateStretch(const StretchParams& p) {
  if (p.points.empty()) return badInput("stretch: at least one control point is needed");
  for (size_t i = 1; i < p.points.size(); ++i)
    if (!(p.points[i][0] > p.points[i - 1][0]))
      return badInput("stretch: control point inputs must increase strictly (point " + std::to_string(i) + ")");
  return ok();
}

double stretchValue(const StretchParams& p, double x) {
  const auto& pts = p.points;
  if (x <= pts.front()[0]) return pts.front()[1];
  if (x >= pts.back()[0]) return pts.back()[1];
  size_t i = 1;
  while (pts[i][0] < x) ++i;
  const double t = (x - pts[i - 1][0]) / (pts[i][0] - pts[i - 1][0]);
  return pts[i - 1][1] + t * (pts[i][1] - pts[i - 1][1]);
}

Result<FloatVolume> contrastStretch(FloatVolume in, const StretchParams& p) {
  if (auto s = validateStretch(p); !s) return s.error();
  parallelFor(0, int64_t(in.data.size()), [&](int64_t i) { in.data[i] = float(stretchValue(p, in.data[i])); });
  return in;
}

}  // namespace osteo::image
