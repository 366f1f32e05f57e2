#include "image/Histogram.h"

#include <algorithm>

namespace osteo::image {

IntensityHistogram intensityHistogram(const ScanVolume& v, int binWidth, const Box* box) {
  IntensityHistogram h;
  h.binWidth = std::max(1, binWidth);
  if (v.empty()) return h;
  const Box all{{0, 0, 0}, {v.geom.dims[0] - 1, v.geom.dims[1] - 1, v.geom.dims[2] - 1}};
  const Box& b = box ? *box : all;
  auto forEach = [&](auto&& f) {
    for (int64_t k = b.lo[2]; k <= b.hi[2]; ++k)
      for (int64_t j = b.lo[1]; j <= b.hi[1]; ++j) {
        const int16_t* row = &v.at(b.lo[0], j, k);
        for (int64_t i = 0; i <= b.hi[0] - b.lo[0]; ++i) f(row[i]);
      }
  };
  int lo = 32767, hi = -32768;
  forEach([&](int16_t x) {
    lo = std::min<int>(lo, x);
    hi = std::max<int>(hi, x);
  });
  h.lo = lo;
  h.counts.assign(size_t((hi - lo) / h.binWidth + 1), 0);
  forEach([&](int16_t x) { ++h.counts[size_t((x - lo) / h.binWidth)]; });
  for (int64_t c : h.counts) h.total += c;
  return h;
}

}  // namespace osteo::image
