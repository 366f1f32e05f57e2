#include "surface/TriangleIntersection.h"

#include <tetgen.h>

#include <algorithm>
#include <cmath>

#include "base/VecMath.h"

namespace osteo::surface {
namespace {

using V = Vec3;

double orient(const V& a, const V& b, const V& c, const V& d) {
  return orient3d(const_cast<double*>(a.data()), const_cast<double*>(b.data()), const_cast<double*>(c.data()),
                  const_cast<double*>(d.data()));
}
int sign(double x) { return (x > 0) - (x < 0); }

// 2D work in the plane of a triangle: drop the axis its normal is largest along.
struct Plane2 {
  int u = 0, v = 1;
  explicit Plane2(const V& n) {
    const int drop = std::abs(n[0]) >= std::abs(n[1]) && std::abs(n[0]) >= std::abs(n[2]) ? 0
                     : std::abs(n[1]) >= std::abs(n[2])                                   ? 1
                                                                                          : 2;
    u = (drop + 1) % 3;
    v = (drop + 2) % 3;
  }
  int orient2(const V& a, const V& b, const V& c) const {
    return sign((b[u] - a[u]) * (c[v] - a[v]) - (b[v] - a[v]) * (c[u] - a[u]));
  }
  bool onSegment(const V& p, const V& a, const V& b) const {
    return std::min(a[u], b[u]) <= p[u] && p[u] <= std::max(a[u], b[u]) && std::min(a[v], b[v]) <= p[v] &&
           p[v] <= std::max(a[v], b[v]);
  }
  bool segmentsMeet(const V& p, const V& q, const V& a, const V& b) const {
    const int o1 = orient2(p, q, a), o2 = orient2(p, q, b), o3 = orient2(a, b, p), o4 = orient2(a, b, q);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    return (o1 == 0 && onSegment(a, p, q)) || (o2 == 0 && onSegment(b, p, q)) || (o3 == 0 && onSegment(p, a, b)) ||
           (o4 == 0 && onSegment(q, a, b));
  }
  bool inside(const V& p, const V& a, const V& b, const V& c) const {
    const int s1 = orient2(a, b, p), s2 = orient2(b, c, p), s3 = orient2(c, a, p);
    return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
  }
};

// Does the closed segment pq meet the closed triangle abc?
bool segmentMeetsTriangle(const V& p, const V& q, const V& a, const V& b, const V& c) {
  const int o1 = sign(orient(a, b, c, p)), o2 = sign(orient(a, b, c, q));
  if (o1 * o2 > 0) return false;
  if (o1 == 0 && o2 == 0) {
    const Plane2 pl(cross(sub(b, a), sub(c, a)));
    return pl.inside(p, a, b, c) || pl.segmentsMeet(p, q, a, b) || pl.segmentsMeet(p, q, b, c) ||
           pl.segmentsMeet(p, q, c, a);
  }
  const int s1 = sign(orient(p, q, a, b)), s2 = sign(orient(p, q, b, c)), s3 = sign(orient(p, q, c, a));
  return (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
}

bool disjointTrianglesMeet(const V* x, const V* y) {
  for (int e = 0; e < 3; ++e)
    if (segmentMeetsTriangle(x[e], x[(e + 1) % 3], y[0], y[1], y[2]) ||
        segmentMeetsTriangle(y[e], y[(e + 1) % 3], x[0], x[1], x[2]))
      return true;
  return false;
}

// Triangles (v, b, c) and (v, q, r): do they meet anywhere but at v?
bool apexTrianglesMeet(const V& v, const V& b, const V& c, const V& q, const V& r) {
  const bool coplanar = sign(orient(v, b, c, q)) == 0 && sign(orient(v, b, c, r)) == 0;
  if (!coplanar) return segmentMeetsTriangle(b, c, v, q, r) || segmentMeetsTriangle(q, r, v, b, c);
  // In one plane they overlap iff their angular sectors at v overlap.
  const Plane2 pl(cross(sub(b, v), sub(c, v)));
  auto strictlyIn = [&](const V& d, V s0, V s1) {
    if (pl.orient2(v, s0, s1) < 0) std::swap(s0, s1);
    return pl.orient2(v, s0, d) > 0 && pl.orient2(v, d, s1) > 0;
  };
  if (strictlyIn(q, b, c) || strictlyIn(r, b, c) || strictlyIn(b, q, r) || strictlyIn(c, q, r)) return true;
  // Same directions on both sides (one sector on top of the other).
  auto sameRay = [&](const V& d, const V& e) { return pl.orient2(v, d, e) == 0 && dot(sub(d, v), sub(e, v)) > 0; };
  return (sameRay(b, q) && sameRay(c, r)) || (sameRay(b, r) && sameRay(c, q)) ||
         segmentMeetsTriangle(b, c, v, q, r) || segmentMeetsTriangle(q, r, v, b, c);
}

}  // namespace

void initExactPredicates() {
  // No static filter: its error bound is computed from coordinate bounds given here, and a wrong
  // bound returns inexact signs (seen on a skull surface 470 mm from the origin). Shewchuk's
  // adaptive filters alone are exact for any coordinates.
  exactinit(0, 0, 1, 1, 1, 1);
}

bool trianglesIntersect(const Surface& s, const Triangle& x, const Triangle& y) {
  int shared = 0, xi[3] = {-1, -1, -1}, yi[3] = {-1, -1, -1};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (x[a] == y[b]) {
        xi[shared] = a;
        yi[shared] = b;
        ++shared;
      }
  const auto& P = s.points;
  const V px[3] = {P[x[0]], P[x[1]], P[x[2]]}, py[3] = {P[y[0]], P[y[1]], P[y[2]]};
  if (shared == 0) return disjointTrianglesMeet(px, py);
  if (shared == 1) {
    const int a = xi[0], b = yi[0];
    return apexTrianglesMeet(px[a], px[(a + 1) % 3], px[(a + 2) % 3], py[(b + 1) % 3], py[(b + 2) % 3]);
  }
  if (shared == 2) {
    const V &u = px[xi[0]], &w = px[xi[1]], &ox = px[3 - xi[0] - xi[1]], &oy = py[3 - yi[0] - yi[1]];
    if (sign(orient(u, w, ox, oy)) != 0) return false;
    const Plane2 pl(cross(sub(w, u), sub(ox, u)));
    return pl.orient2(u, w, ox) * pl.orient2(u, w, oy) > 0;  // folded onto the same side
  }
  return false;  // the same triangle twice: counted as a duplicate, not here
}

}  // namespace osteo::surface
