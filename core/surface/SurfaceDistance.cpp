#include "surface/SurfaceDistance.h"

#include <algorithm>
#include <cmath>

namespace osteo::surface {
namespace {

using V = Vec3;
V sub(const V& a, const V& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V along(const V& a, const V& d, double t) { return {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]}; }
uint64_t key(int64_t i, int64_t j, int64_t k) {
  return (uint64_t(i & 0x1fffff) << 42) | (uint64_t(j & 0x1fffff) << 21) | uint64_t(k & 0x1fffff);
}

}  // namespace

// Closest point on a triangle by its Voronoi regions (Ericson, Real-Time Collision Detection 5.1.5).
double pointTriangleDistance(const V& p, const V& a, const V& b, const V& c) {
  const V ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  V q;
  if (d1 <= 0 && d2 <= 0) {
    q = a;
  } else {
    const V bp = sub(p, b);
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    const V cp = sub(p, c);
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d3 >= 0 && d4 <= d3) q = b;
    else if (d6 >= 0 && d5 <= d6) q = c;
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) q = along(a, ab, d1 / (d1 - d3));
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) q = along(a, ac, d2 / (d2 - d6));
    else if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) q = along(b, sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6)));
    else {
      const double den = 1.0 / (va + vb + vc), v = vb * den, w = vc * den;
      q = {a[0] + ab[0] * v + ac[0] * w, a[1] + ab[1] * v + ac[1] * w, a[2] + ab[2] * v + ac[2] * w};
    }
  }
  const V d = sub(p, q);
  return std::sqrt(dot(d, d));
}

SurfaceDistance::SurfaceDistance(const Surface& s) : s_(s) {
  double edges = 0;
  for (const auto& t : s.triangles) edges += std::sqrt(dot(sub(s.points[t[1]], s.points[t[0]]), sub(s.points[t[1]], s.points[t[0]])));
  cell_ = std::max(2.0 * edges / double(std::max<size_t>(s.triangles.size(), 1)), 1e-9);
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t) {
    int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      double l = s.points[s.triangles[t][0]][a], h = l;
      for (int v = 1; v < 3; ++v) {
        l = std::min(l, s.points[s.triangles[t][v]][a]);
        h = std::max(h, s.points[s.triangles[t][v]][a]);
      }
      lo[a] = int64_t(std::floor(l / cell_));
      hi[a] = int64_t(std::floor(h / cell_));
    }
    for (int64_t i = lo[0]; i <= hi[0]; ++i)
      for (int64_t j = lo[1]; j <= hi[1]; ++j)
        for (int64_t k = lo[2]; k <= hi[2]; ++k) grid_[key(i, j, k)].push_back(t);
  }
}

double SurfaceDistance::operator()(const Vec3& p, double limit) const {
  const int64_t r = int64_t(std::ceil(limit / cell_));
  const int64_t c[3] = {int64_t(std::floor(p[0] / cell_)), int64_t(std::floor(p[1] / cell_)), int64_t(std::floor(p[2] / cell_))};
  double best = limit;
  for (int64_t i = c[0] - r; i <= c[0] + r; ++i)
    for (int64_t j = c[1] - r; j <= c[1] + r; ++j)
      for (int64_t k = c[2] - r; k <= c[2] + r; ++k) {
        auto it = grid_.find(key(i, j, k));
        if (it == grid_.end()) continue;
        for (int32_t t : it->second) {
          const auto& tr = s_.triangles[t];
          best = std::min(best, pointTriangleDistance(p, s_.points[tr[0]], s_.points[tr[1]], s_.points[tr[2]]));
        }
      }
  return best;
}

}  // namespace osteo::surface
