#include "surface/Validation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "base/VecMath.h"
#include "surface/MeshTopology.h"
#include "surface/TriangleGrid.h"

namespace osteo::surface {
namespace {

using V = Vec3;

// Does the open segment p->q cross the interior of triangle (a, b, c)? (Möller–Trumbore)
bool segmentCrossesTriangle(const V& p, const V& q, const V& a, const V& b, const V& c) {
  const V d = sub(q, p), e1 = sub(b, a), e2 = sub(c, a);
  const V h = cross(d, e2);
  const double det = dot(e1, h);
  const double scale = std::sqrt(dot(e1, e1) * dot(e2, e2) * dot(d, d));
  if (std::abs(det) <= 1e-12 * scale) return false;  // parallel or coplanar
  const double inv = 1.0 / det;
  const V s = sub(p, a);
  const double u = dot(s, h) * inv;
  if (u <= 1e-9 || u >= 1 - 1e-9) return false;
  const V qv = cross(s, e1);
  const double v = dot(d, qv) * inv;
  if (v <= 1e-9 || u + v >= 1 - 1e-9) return false;
  const double t = dot(e2, qv) * inv;
  return t > 1e-9 && t < 1 - 1e-9;
}

bool trianglesCross(const Surface& s, const Triangle& x, const Triangle& y) {
  const auto& P = s.points;
  for (int e = 0; e < 3; ++e) {
    if (segmentCrossesTriangle(P[x[e]], P[x[(e + 1) % 3]], P[y[0]], P[y[1]], P[y[2]])) return true;
    if (segmentCrossesTriangle(P[y[e]], P[y[(e + 1) % 3]], P[x[0]], P[x[1]], P[x[2]])) return true;
  }
  return false;
}

}  // namespace

std::vector<std::pair<int32_t, int32_t>> intersectingTriangles(const Surface& s) {
  std::vector<std::pair<int32_t, int32_t>> out;
  if (s.triangles.empty()) return out;
  const TriangleGrid grid(s);
  std::set<std::pair<int32_t, int32_t>> seen;
  for (const auto& [key, tris] : grid.cells())
    for (size_t a = 0; a < tris.size(); ++a)
      for (size_t b = a + 1; b < tris.size(); ++b) {
        const Triangle &x = s.triangles[tris[a]], &y = s.triangles[tris[b]];
        bool shared = false;
        for (int32_t u : x)
          for (int32_t w : y) shared |= u == w;
        if (shared) continue;
        const auto pair = std::minmax(tris[a], tris[b]);
        if (seen.count(pair)) continue;
        if (trianglesCross(s, x, y)) {
          seen.insert(pair);
          out.push_back(pair);
        }
      }
  return out;
}

ValidationReport validateSurface(const Surface& s) {
  ValidationReport r;
  r.triangles = int64_t(s.triangles.size());
  r.nodes = int64_t(s.points.size());
  const auto edges = edgeUses(s);
  for (const auto& [key, use] : edges) {
    if (use.count == 1) ++r.boundaryEdges;
    else if (use.count > 2) ++r.nonManifoldEdges;
    else if (use.balance != 0) ++r.inconsistentEdges;
  }
  r.nonManifoldVertices = int64_t(nonManifoldVertices(s).size());
  const double diag = boundingDiagonal(s);
  std::set<std::array<int32_t, 3>> seen;
  for (const auto& t : s.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++r.degenerateTriangles;
      continue;
    }
    const V n = triangleNormal(s, t);
    if (norm(n) <= 1e-12 * diag * diag) ++r.degenerateTriangles;
    std::array<int32_t, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) ++r.duplicateTriangles;
  }
  std::vector<int32_t> comp;
  r.components = connectedTriangleComponents(s, edges, comp);
  r.selfIntersections = int64_t(intersectingTriangles(s).size());
  r.volumeMm3 = signedVolume(s);
  return r;
}

std::string ValidationReport::problems() const {
  std::string p;
  auto add = [&p](int64_t n, const char* what) {
    if (n) p += (p.empty() ? "" : ", ") + std::to_string(n) + " " + what;
  };
  add(boundaryEdges, "boundary (hole) edges");
  add(nonManifoldEdges, "non-manifold edges");
  add(nonManifoldVertices, "non-manifold vertices");
  add(inconsistentEdges, "inconsistently oriented edges");
  add(degenerateTriangles, "degenerate triangles");
  add(duplicateTriangles, "duplicate triangles");
  add(selfIntersections, "self-intersecting triangle pairs");
  if (components != 1) p += (p.empty() ? "" : ", ") + std::to_string(components) + " components";
  if (volumeMm3 <= 0) p += std::string(p.empty() ? "" : ", ") + "facing inwards";
  return p;
}

nlohmann::json toJson(const ValidationReport& r) {
  return {{"triangles", r.triangles},
          {"nodes", r.nodes},
          {"boundary_edges", r.boundaryEdges},
          {"non_manifold_edges", r.nonManifoldEdges},
          {"non_manifold_vertices", r.nonManifoldVertices},
          {"inconsistent_edges", r.inconsistentEdges},
          {"degenerate_triangles", r.degenerateTriangles},
          {"duplicate_triangles", r.duplicateTriangles},
          {"self_intersections", r.selfIntersections},
          {"components", r.components},
          {"volume_mm3", r.volumeMm3},
          {"watertight", r.watertight()}};
}

}  // namespace osteo::surface
