#include "image/WienerFilter.h"

#include <algorithm>

#include "image/GaussianFilter.h"
#include "image/SliceWise.h"
#include "base/ParamsJson.h"

namespace osteo::image {
namespace {

FloatVolume wiener(const FloatVolume& in, const WienerParams& p, bool threaded) {
  const std::vector<double> box(p.size, 1.0 / p.size);
  FloatVolume mean = in, sq = in;
  for (float& x : sq.data) x = x * x;
  for (int a = 0; a < 3; ++a)
    if (in.geom.dims[a] > 1) {
      mean = convolveAxis(mean, a, box, threaded);
      sq = convolveAxis(sq, a, box, threaded);
    }
  FloatVolume& var = sq;
  double total = 0;
  for (size_t i = 0; i < var.data.size(); ++i) {
    var.data[i] = std::max(0.0f, var.data[i] - mean.data[i] * mean.data[i]);
    total += var.data[i];
  }
  const double n = p.noise >= 0 ? p.noise : total / double(var.data.size());
  FloatVolume out(in.geom);
  for (size_t i = 0; i < out.data.size(); ++i) {
    const double v = var.data[i], m = mean.data[i], den = std::max(v, n);
    out.data[i] = float(den > 0 ? m + std::max(0.0, v - n) / den * (in.data[i] - m) : m);
  }
  return out;
}

}  // namespace

Result<FloatVolume> wienerFilter(FloatVolume in, const WienerParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (p.size % 2 == 0) return badInput("wiener: size must be odd, got " + std::to_string(p.size));
  return applyInPlane(std::move(in), p.plane,
                      [&p](const FloatVolume& b, bool threaded, const TaskContext&) { return wiener(b, p, threaded); },
                      ctx);  // one block: the noise is the mean local variance of the whole volume
}

}  // namespace osteo::image
