#include "surface/Validation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "base/VecMath.h"
#include "surface/MeshTopology.h"
#include "surface/TriangleGrid.h"
#include "surface/TriangleIntersection.h"

namespace osteo::surface {

namespace {

bool repeatsNode(const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }
bool zeroArea(const Surface& s, const Triangle& t, double diag) { return norm(triangleNormal(s, t)) <= 1e-12 * diag * diag; }

}  // namespace

// Pairs of triangles that meet other than through their common nodes and edges, exactly: each
// triangle is tested against the later triangles of the grid cells its bounding box covers.
std::vector<std::pair<int32_t, int32_t>> intersectingTriangles(const Surface& s) {
  std::vector<std::pair<int32_t, int32_t>> out;
  if (s.triangles.empty()) return out;
  initExactPredicates();
  const TriangleGrid grid(s);
  std::vector<int32_t> candidates;
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t) {
    const Triangle& x = s.triangles[t];
    Vec3 lo = s.points[x[0]], hi = lo;
    for (int v = 1; v < 3; ++v)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], s.points[x[v]][a]);
        hi[a] = std::max(hi[a], s.points[x[v]][a]);
      }
    const auto c0 = grid.cellOf(lo), c1 = grid.cellOf(hi);
    candidates.clear();
    for (int64_t i = c0[0]; i <= c1[0]; ++i)
      for (int64_t j = c0[1]; j <= c1[1]; ++j)
        for (int64_t k = c0[2]; k <= c1[2]; ++k)
          if (const auto* tris = grid.triangles(i, j, k))
            for (int32_t u : *tris)
              if (u > t) candidates.push_back(u);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (int32_t u : candidates)
      if (trianglesIntersect(s, x, s.triangles[u])) out.emplace_back(t, u);
  }
  return out;
}

ValidationReport validateSurface(const Surface& s, int pieces) {
  ValidationReport r;
  r.pieces = pieces;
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
    if (repeatsNode(t)) {
      ++r.degenerateTriangles;
      continue;
    }
    if (zeroArea(s, t, diag)) ++r.degenerateTriangles;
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

std::vector<int32_t> offendingTriangles(const Surface& s) {
  const auto n = int32_t(s.triangles.size());
  std::vector<char> bad(size_t(n), 0);
  const auto edges = edgeUses(s);
  const double diag = boundingDiagonal(s);
  std::set<std::array<int32_t, 3>> seen;
  for (int32_t t = 0; t < n; ++t) {
    const Triangle& x = s.triangles[t];
    for (int e = 0; e < 3; ++e) {
      const EdgeUse& use = edges.at(edgeKey(x[e], x[(e + 1) % 3]));
      bad[t] |= use.count != 2 || use.balance != 0;
    }
    bad[t] |= repeatsNode(x) || zeroArea(s, x, diag);
    std::array<int32_t, 3> sorted = x;
    std::sort(sorted.begin(), sorted.end());
    bad[t] |= !seen.insert(sorted).second;
  }
  for (const auto& [v, fans] : nonManifoldVertices(s))
    for (const auto& fan : fans)
      for (int32_t t : fan) bad[t] = 1;
  for (auto [a, b] : intersectingTriangles(s)) bad[a] = bad[b] = 1;
  std::vector<int32_t> comp;
  if (const int parts = connectedTriangleComponents(s, edges, comp); parts > 1) {
    std::vector<int64_t> size(size_t(parts), 0);
    for (int32_t c : comp) ++size[size_t(c)];
    const auto largest = int32_t(std::max_element(size.begin(), size.end()) - size.begin());
    for (int32_t t = 0; t < n; ++t) bad[t] |= comp[t] != largest;
  }
  std::vector<int32_t> out;
  for (int32_t t = 0; t < n; ++t)
    if (bad[t]) out.push_back(t);
  return out;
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
  if (components != pieces)
    p += (p.empty() ? "" : ", ") + std::to_string(components) + " components" +
         (pieces == 1 ? std::string() : " (" + std::to_string(pieces) + " pieces expected)");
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
          {"pieces", r.pieces},
          {"volume_mm3", r.volumeMm3},
          {"watertight", r.watertight()}};
}

}  // namespace osteo::surface
