#include "surface/Surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/VecMath.h"

namespace osteo::surface {

SurfaceStats statsOf(const Surface& s) {
  SurfaceStats st;
  st.elements = int64_t(s.triangles.size());
  st.nodes = int64_t(s.points.size());
  st.memoryMb = double(12 * st.nodes + 16 * st.elements) / 1e6;
  return st;
}

Vec3 triangleNormal(const Surface& s, const Triangle& t) {
  return cross(sub(s.points[t[1]], s.points[t[0]]), sub(s.points[t[2]], s.points[t[0]]));
}

double signedVolume(const Surface& s) {
  double v = 0;
  for (const auto& t : s.triangles) {
    const Vec3 &a = s.points[t[0]], &b = s.points[t[1]], &c = s.points[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6.0;
}

double area(const Surface& s) {
  double a = 0;
  for (const auto& t : s.triangles) {
    a += 0.5 * norm(triangleNormal(s, t));
  }
  return a;
}

double boundingDiagonal(const Surface& s) {
  if (s.points.empty()) return 0;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const auto& p : s.points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], p[a]);
      hi[a] = std::max(hi[a], p[a]);
    }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) + (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

std::vector<Vec3> nodeNormals(const Surface& s) {
  std::vector<Vec3> n(s.points.size(), Vec3{0, 0, 0});
  for (const auto& t : s.triangles) {
    const Vec3 f = triangleNormal(s, t);
    for (int32_t v : t)
      for (int a = 0; a < 3; ++a) n[v][a] += f[a];
  }
  for (auto& v : n) v = unit(v);
  return n;
}

}  // namespace osteo::surface
