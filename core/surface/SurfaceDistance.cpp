#include "surface/SurfaceDistance.h"

#include <algorithm>
#include <cmath>

#include "base/VecMath.h"

namespace osteo::surface {
// Closest point on a triangle by its Voronoi regions (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  Vec3 q;
  if (d1 <= 0 && d2 <= 0) {
    q = a;
  } else {
    const Vec3 bp = sub(p, b);
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    const Vec3 cp = sub(p, c);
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
  return q;
}

double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  return norm(sub(p, closestPointOnTriangle(p, a, b, c)));
}

SurfaceDistance::SurfaceDistance(const Surface& s) : s_(s), grid_(s) {}

double SurfaceDistance::operator()(const Vec3& p, double limit) const { return nearest(p, limit).distance; }

// Cells in growing shells around p's cell; a triangle first met in shell r + 1 is at least r cells
// away, so the search stops once the best distance is within that.
SurfaceDistance::Nearest SurfaceDistance::nearest(const Vec3& p, double limit, const Vec3* facing, double minCos) const {
  const int64_t rmax = int64_t(std::ceil(limit / grid_.cell()));
  const auto c = grid_.cellOf(p);
  Nearest best{limit, p, -1};
  for (int64_t r = 0; r <= rmax; ++r) {
    for (int64_t i = c[0] - r; i <= c[0] + r; ++i)
      for (int64_t j = c[1] - r; j <= c[1] + r; ++j)
        for (int64_t k = c[2] - r; k <= c[2] + r; ++k) {
          if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(k - c[2])}) != r) continue;
          if (const auto* tris = grid_.triangles(i, j, k))
            for (int32_t t : *tris) {
              const auto& tr = s_.triangles[t];
              if (facing) {
                const Vec3 n = triangleNormal(s_, tr);
                const double len = norm(n);
                if (len <= 0 || dot(n, *facing) < minCos * len) continue;
              }
              const Vec3 q = closestPointOnTriangle(p, s_.points[tr[0]], s_.points[tr[1]], s_.points[tr[2]]);
              const double d = norm(sub(p, q));
              if (d < best.distance) best = {d, q, t};
            }
        }
    if (best.triangle >= 0 && best.distance <= double(r) * grid_.cell()) break;
  }
  return best;
}

double rayDistance(const Surface& s, const TriangleGrid& grid, const Vec3& p, const Vec3& d, double limit, int32_t skipNode) {
  double best = limit;
  std::vector<int32_t> seen;
  const double stepLen = 0.5 * grid.cell();
  for (double t = 0; t <= best + grid.cell(); t += stepLen) {
    const Vec3 q{p[0] + t * d[0], p[1] + t * d[1], p[2] + t * d[2]};
    const auto c = grid.cellOf(q);
    const auto* tris = grid.triangles(c[0], c[1], c[2]);
    if (!tris) continue;
    for (int32_t tri : *tris) {
      const auto& T = s.triangles[tri];
      if (T[0] == skipNode || T[1] == skipNode || T[2] == skipNode) continue;
      if (std::find(seen.begin(), seen.end(), tri) != seen.end()) continue;
      seen.push_back(tri);
      const Vec3 &a = s.points[T[0]], e1 = sub(s.points[T[1]], a), e2 = sub(s.points[T[2]], a);
      const Vec3 h = cross(d, e2);
      const double det = dot(e1, h);
      if (std::abs(det) < 1e-14) continue;
      const Vec3 sv = sub(p, a);
      const double u = dot(sv, h) / det;
      if (u < 0 || u > 1) continue;
      const Vec3 qv = cross(sv, e1);
      const double v = dot(d, qv) / det;
      if (v < 0 || u + v > 1) continue;
      const double dist = dot(e2, qv) / det;
      if (dist > 1e-9 && dist < best) best = dist;
    }
  }
  return best;
}

}  // namespace osteo::surface
