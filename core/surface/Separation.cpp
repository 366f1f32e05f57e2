#include "surface/Separation.h"

#include <algorithm>

#include "base/VecMath.h"
#include "surface/SurfaceDistance.h"
#include "surface/Untangle.h"

namespace osteo::surface {

int64_t separateSheets(Surface& s, double minGap, double maxMove) {
  const Surface start = s;
  for (int pass = 0; pass < 4; ++pass) {
    const TriangleGrid grid(s);
    const auto normals = nodeNormals(s);
    std::vector<double> shift(s.points.size(), 0.0);
    bool any = false;
    for (size_t v = 0; v < s.points.size(); ++v) {
      const Vec3& n = normals[v];
      if (norm(n) == 0) continue;
      const Vec3 in{-n[0], -n[1], -n[2]};
      const double wall = rayDistance(s, grid, s.points[v], in, minGap, int32_t(v));
      const double gap = rayDistance(s, grid, s.points[v], n, minGap, int32_t(v));
      shift[v] = 0.5 * ((minGap - wall) - (minGap - gap));  // out of a thin wall, back from a near wall
      any |= shift[v] != 0;
    }
    if (!any) break;
    const Surface before = s;
    for (size_t v = 0; v < s.points.size(); ++v) {
      if (shift[v] == 0) continue;
      Vec3 q = along(s.points[v], normals[v], shift[v]);
      const Vec3 d = sub(q, start.points[v]);
      const double len = norm(d);
      if (len > maxMove) q = along(start.points[v], d, maxMove / len);
      s.points[v] = q;
    }
    untangle(s, before);
  }
  int64_t moved = 0;
  for (size_t v = 0; v < s.points.size(); ++v) moved += s.points[v] != start.points[v];
  return moved;
}

}  // namespace osteo::surface
