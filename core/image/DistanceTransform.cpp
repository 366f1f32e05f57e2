#include "image/DistanceTransform.h"

#include <limits>

#include "base/Parallel.h"

namespace osteo::image {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// One line: out[i] = min_j f[j] + (h (i - j))^2, by the lower envelope of the parabolas rooted at
// the finite f[j]. v holds the parabolas' positions, z the boundaries between them.
void line(const float* f, float* out, int64_t n, int64_t stride, double h, std::vector<int64_t>& v, std::vector<double>& z) {
  v.resize(size_t(n));
  z.resize(size_t(n) + 1);
  int64_t k = -1;
  const double h2 = h * h;
  for (int64_t q = 0; q < n; ++q) {
    const double fq = f[q * stride];
    if (fq == double(kInf)) continue;
    while (k >= 0) {
      const int64_t p = v[size_t(k)];
      const double fp = f[p * stride];
      // Where parabola q overtakes parabola p.
      const double s = ((fq + h2 * double(q) * double(q)) - (fp + h2 * double(p) * double(p))) / (2.0 * h2 * double(q - p));
      if (s > z[size_t(k)]) {
        v[size_t(++k)] = q;
        z[size_t(k)] = s;
        break;
      }
      --k;
    }
    if (k < 0) {
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      k = 0;
    }
    z[size_t(k) + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    for (int64_t q = 0; q < n; ++q) out[q * stride] = kInf;
    return;
  }
  int64_t j = 0;
  for (int64_t q = 0; q < n; ++q) {
    while (z[size_t(j) + 1] < double(q)) ++j;
    const int64_t p = v[size_t(j)];
    const double d = h * double(q - p);
    out[q * stride] = float(d * d + double(f[p * stride]));
  }
}

}  // namespace

std::vector<float> squaredDistanceMm(const std::vector<uint8_t>& mask, const Index3& dims, const Vec3& spacing) {
  const int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  std::vector<float> d(mask.size());
  for (size_t i = 0; i < mask.size(); ++i) d[i] = mask[i] ? 0.0f : kInf;
  std::vector<float> tmp(d.size());
  // Axis by axis; each pass reads `d` and writes `tmp`, then they swap.
  auto pass = [&](int64_t lines, auto start, int64_t n, int64_t stride, double h) {
    parallelFor(0, lines, [&](int64_t l) {
      thread_local std::vector<int64_t> v;
      thread_local std::vector<double> z;
      const int64_t s = start(l);
      line(d.data() + s, tmp.data() + s, n, stride, h, v, z);
    });
    d.swap(tmp);
  };
  pass(ny * nz, [&](int64_t l) { return l * nx; }, nx, 1, spacing[0]);
  pass(nx * nz, [&](int64_t l) { return (l / nx) * nx * ny + (l % nx); }, ny, nx, spacing[1]);
  pass(nx * ny, [&](int64_t l) { return l; }, nz, nx * ny, spacing[2]);
  return d;
}

void closeMm(std::vector<uint8_t>& mask, const Index3& dims, const Vec3& spacing, double radiusMm) {
  // The ball holds the voxels at radiusMm too, to the grids' tolerance: a header's float spacing
  // (1.5000001 mm) must not take the tips of a 3 mm ball off one axis, and the squared distances
  // are floats.
  const double r = radiusMm + kGridToleranceMm;
  const float r2 = float(r * r);
  const std::vector<float> toMask = squaredDistanceMm(mask, dims, spacing);
  std::vector<uint8_t> beyond(mask.size());
  for (size_t o = 0; o < mask.size(); ++o) beyond[o] = toMask[o] > r2;
  const std::vector<float> toBeyond = squaredDistanceMm(beyond, dims, spacing);
  for (size_t o = 0; o < mask.size(); ++o) mask[o] = mask[o] || toBeyond[o] > r2;
}

}  // namespace osteo::image
