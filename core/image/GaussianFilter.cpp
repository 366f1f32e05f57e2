#include "image/GaussianFilter.h"

#include <cmath>

#include "base/Parallel.h"
#include "image/Neighbourhood.h"
#include "image/SliceWise.h"
#include "base/ParamsJson.h"

namespace osteo::image {

void convolveAxisInto(const float* in, float* out, const Index3& d, int axis, const std::vector<double>& kernel,
                      bool threaded) {
  const int64_t r = int64_t(kernel.size()) / 2;
  const int64_t stride = axis == 0 ? 1 : axis == 1 ? d[0] : d[0] * d[1];
  const int64_t n = d[axis];
  // Lines along `axis`: enumerate by the offset of their first voxel.
  const int64_t lines = d[0] * d[1] * d[2] / n;
  auto line = [&](int64_t l) {
    int64_t base;
    if (axis == 0) base = l * d[0];
    else if (axis == 1) base = (l % d[0]) + (l / d[0]) * d[0] * d[1];
    else base = l;
    const float* src = in + base;
    float* dst = out + base;
    for (int64_t i = 0; i < n; ++i) {
      double s = 0;
      for (int64_t t = -r; t <= r; ++t) s += kernel[t + r] * src[clampIndex(i + t, n) * stride];
      dst[i * stride] = float(s);
    }
  };
  if (threaded)
    parallelFor(0, lines, line);
  else
    for (int64_t l = 0; l < lines; ++l) line(l);
}

FloatVolume convolveAxis(const FloatVolume& in, int axis, const std::vector<double>& kernel, bool threaded) {
  FloatVolume out(in.geom);
  convolveAxisInto(in.data.data(), out.data.data(), in.geom.dims, axis, kernel, threaded);
  return out;
}

Result<FloatVolume> gaussianFilter(FloatVolume in, const GaussianParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (p.size % 2 == 0) return badInput("gaussian: size must be odd, got " + std::to_string(p.size));
  std::vector<double> k(p.size);
  double sum = 0;
  for (int t = 0; t < p.size; ++t) {
    const double x = t - p.size / 2;
    sum += k[t] = std::exp(-x * x / (2 * p.sigma * p.sigma));
  }
  for (double& w : k) w /= sum;
  return applyInPlane(std::move(in), p.plane,
                      [&k](FloatVolume b, bool threaded, const TaskContext& c) {
                        for (int a = 0; a < 3 && !c.cancelled(); ++a)
                          if (b.geom.dims[a] > 1) b = convolveAxis(b, a, k, threaded);
                        return b;
                      },
                      ctx, p.size / 2);
}

}  // namespace osteo::image
