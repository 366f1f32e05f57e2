#include "image/MedianFilter.h"

#include <vector>

#include "base/Median.h"
#include "base/Parallel.h"
#include "image/Neighbourhood.h"
#include "image/SliceWise.h"
#include "base/ParamsJson.h"

namespace osteo::image {
namespace {

FloatVolume median(const FloatVolume& in, int size, bool threaded, const TaskContext& ctx) {
  const Index3 d = in.geom.dims;
  const auto r = activeRadii(in.geom, size);
  FloatVolume out(in.geom);
  auto row = [&](int64_t jk) {
    if (ctx.cancelled()) return;
    const int64_t j = jk % d[1], k = jk / d[1];
    std::vector<float> win;
    win.reserve((2 * r[0] + 1) * (2 * r[1] + 1) * (2 * r[2] + 1));
    for (int64_t i = 0; i < d[0]; ++i) {
      win.clear();
      for (int64_t c = k - r[2]; c <= k + r[2]; ++c)
        for (int64_t b = j - r[1]; b <= j + r[1]; ++b)
          for (int64_t a = i - r[0]; a <= i + r[0]; ++a)
            win.push_back(in.at(clampIndex(a, d[0]), clampIndex(b, d[1]), clampIndex(c, d[2])));
      out.at(i, j, k) = medianInPlace(win);
    }
  };
  if (threaded)
    parallelFor(0, d[1] * d[2], row);
  else
    for (int64_t jk = 0; jk < d[1] * d[2]; ++jk) row(jk);
  return out;
}

}  // namespace

Result<FloatVolume> medianFilter(FloatVolume in, const MedianParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (p.size % 2 == 0) return badInput("median: size must be odd, got " + std::to_string(p.size));
  return applyInPlane(std::move(in), p.plane,
                      [&p](FloatVolume b, bool threaded, const TaskContext& c) { return median(b, p.size, threaded, c); },
                      ctx, p.size / 2);
}

}  // namespace osteo::image
