#include "segmentation/Brush.h"

#include <algorithm>
#include <cmath>

namespace osteo::segmentation {

std::vector<Index3> brushVoxels(const Geometry& g, const Index3& c, int normalAxis, const BrushShape& b) {
  int64_t lo[3], hi[3];
  double centre[3], half[3];
  for (int a = 0; a < 3; ++a) {
    const bool flat = !b.sphere && a == normalAxis;
    const int64_t n = flat ? 1 : std::max<int64_t>(1, std::llround(b.inMm ? b.size / g.spacing[a] : b.size));
    lo[a] = -(n / 2);
    hi[a] = (n - 1) / 2;
    centre[a] = (n % 2 == 0) ? -0.5 : 0.0;
    half[a] = n / 2.0;
  }
  std::vector<Index3> out;
  for (int64_t dk = lo[2]; dk <= hi[2]; ++dk)
    for (int64_t dj = lo[1]; dj <= hi[1]; ++dj)
      for (int64_t di = lo[0]; di <= hi[0]; ++di) {
        const int64_t d[3] = {di, dj, dk};
        if (b.round) {
          double r2 = 0;
          for (int a = 0; a < 3; ++a) {
            const double t = (double(d[a]) - centre[a]) / half[a];
            r2 += t * t;
          }
          if (r2 > 1.0 + 1e-9) continue;
        }
        const Index3 v{c[0] + di, c[1] + dj, c[2] + dk};
        bool inside = true;
        for (int a = 0; a < 3; ++a) inside = inside && v[a] >= 0 && v[a] < g.dims[a];
        if (inside) out.push_back(v);
      }
  return out;
}

std::vector<std::array<int64_t, 2>> polygonPixels(const std::vector<std::array<double, 2>>& poly, int64_t width,
                                                  int64_t height) {
  std::vector<std::array<int64_t, 2>> out;
  if (poly.size() < 3) return out;
  double vmin = poly[0][1], vmax = poly[0][1];
  for (const auto& p : poly) {
    vmin = std::min(vmin, p[1]);
    vmax = std::max(vmax, p[1]);
  }
  std::vector<double> xs;
  for (int64_t v = std::max<int64_t>(0, int64_t(std::ceil(vmin))); v <= std::min<int64_t>(height - 1, int64_t(std::floor(vmax))); ++v) {
    // Crossings of the row through voxel centres; half-open edges so a vertex on the row counts once.
    xs.clear();
    for (size_t i = 0; i < poly.size(); ++i) {
      const auto& a = poly[i];
      const auto& b = poly[(i + 1) % poly.size()];
      if ((a[1] <= double(v)) == (b[1] <= double(v))) continue;
      xs.push_back(a[0] + (double(v) - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t i = 0; i + 1 < xs.size(); i += 2) {
      const int64_t u0 = std::max<int64_t>(0, int64_t(std::ceil(xs[i])));
      const int64_t u1 = std::min<int64_t>(width - 1, int64_t(std::floor(xs[i + 1])));
      for (int64_t u = u0; u <= u1; ++u) out.push_back({u, v});
    }
  }
  return out;
}

}  // namespace osteo::segmentation
