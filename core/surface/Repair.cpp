#include "surface/Repair.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <queue>
#include <set>
#include <unordered_map>

#include "base/VecMath.h"
#include "surface/MeshTopology.h"
#include "surface/SurfaceDistance.h"

namespace osteo::surface {
namespace {

struct Work {
  Surface s;
};

int64_t weld(Work& w, double tol) {
  std::map<std::array<int64_t, 3>, int32_t> cells;
  std::vector<int32_t> remap(w.s.points.size());
  Work out;
  for (size_t i = 0; i < w.s.points.size(); ++i) {
    const auto& p = w.s.points[i];
    const std::array<int64_t, 3> key{std::llround(p[0] / tol), std::llround(p[1] / tol), std::llround(p[2] / tol)};
    auto [it, added] = cells.try_emplace(key, int32_t(out.s.points.size()));
    if (added) out.s.points.push_back(p);
    remap[i] = it->second;
  }
  const int64_t welded = int64_t(w.s.points.size() - out.s.points.size());
  for (auto t : w.s.triangles) out.s.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  w = std::move(out);
  return welded;
}

void dropDegenerateAndDuplicates(Work& w, double diag, RepairReport& r) {
  std::set<std::array<int32_t, 3>> seen;
  std::vector<Triangle> kept;
  for (const auto& t : w.s.triangles) {
    const Vec3 n = triangleNormal(w.s, t);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        norm(n) <= 1e-12 * diag * diag) {
      ++r.removedDegenerate;
      continue;
    }
    auto sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(sorted).second) {
      ++r.removedDuplicate;
      continue;
    }
    kept.push_back(t);
  }
  w.s.triangles = std::move(kept);
}

void dropNonManifoldEdges(Work& w, RepairReport& r) {
  const auto edges = edgeUses(w.s);
  std::vector<Triangle> kept;
  for (const auto& t : w.s.triangles) {
    bool bad = false;
    for (int e = 0; e < 3; ++e) bad |= edges.at(edgeKey(t[e], t[(e + 1) % 3])).count > 2;
    if (bad) ++r.removedNonManifold;
    else kept.push_back(t);
  }
  w.s.triangles = std::move(kept);
}

void splitBowTies(Work& w, RepairReport& r) {
  for (auto& [v, fans] : nonManifoldVertices(w.s))
    for (size_t f = 1; f < fans.size(); ++f) {
      const int32_t copy = int32_t(w.s.points.size());
      w.s.points.push_back(w.s.points[v]);
      for (int32_t t : fans[f])
        for (auto& x : w.s.triangles[t])
          if (x == v) x = copy;
      ++r.splitVertices;
    }
}

// Breadth-first over shared edges, flipping neighbours to traverse each edge opposite ways.
void orientConsistently(Work& w) {
  const auto edges = edgeUses(w.s);
  const size_t n = w.s.triangles.size();
  std::vector<char> done(n, 0);
  auto traverses = [&](int32_t t, int32_t a, int32_t b) {
    const Triangle& x = w.s.triangles[t];
    for (int e = 0; e < 3; ++e)
      if (x[e] == a && x[(e + 1) % 3] == b) return true;
    return false;
  };
  for (size_t seed = 0; seed < n; ++seed) {
    if (done[seed]) continue;
    done[seed] = 1;
    std::queue<int32_t> q;
    q.push(int32_t(seed));
    while (!q.empty()) {
      const int32_t t = q.front();
      q.pop();
      const Triangle x = w.s.triangles[t];
      for (int e = 0; e < 3; ++e) {
        const int32_t a = x[e], b = x[(e + 1) % 3];
        const EdgeUse& u = edges.at(edgeKey(a, b));
        if (u.count != 2) continue;
        const int32_t other = u.first == t ? u.second : u.first;
        if (done[other]) continue;
        if (traverses(other, a, b)) std::swap(w.s.triangles[other][1], w.s.triangles[other][2]);
        done[other] = 1;
        q.push(other);
      }
    }
  }
}

// Each piece on its own: one turned inside out is flipped whole.
void faceOutwards(Work& w) {
  std::vector<int32_t> comp;
  const int n = connectedTriangleComponents(w.s, edgeUses(w.s), comp);
  const std::vector<double> volume = componentVolumes6(w.s, comp, n);
  for (size_t t = 0; t < w.s.triangles.size(); ++t)
    if (volume[size_t(comp[t])] < 0) std::swap(w.s.triangles[t][1], w.s.triangles[t][2]);
}

// A triangle by where its corners are (on the weld's grid, so that welded and split nodes count as
// the one they were), turned to start at its least corner: the same for every rotation of it.
using Corners = std::array<std::array<int64_t, 3>, 3>;
Corners cornersOf(const Surface& s, const Triangle& t, double tol) {
  Corners c;
  for (int e = 0; e < 3; ++e)
    for (int a = 0; a < 3; ++a) c[size_t(e)][size_t(a)] = std::llround(s.points[size_t(t[e])][a] / tol);
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}

// The input's triangles the result holds the other way round. Counted once at the end: orienting a
// piece and facing it out may turn a triangle twice (an open piece faced out by its open volume and
// back once its holes are filled), which is no flip.
int64_t flippedFrom(const Surface& in, const Surface& out, double tol) {
  std::vector<Corners> given;  // sorted: none of a set's per-node memory
  given.reserve(in.triangles.size());
  for (const auto& t : in.triangles) given.push_back(cornersOf(in, t, tol));
  std::sort(given.begin(), given.end());
  const auto held = [&](const Corners& c) { return std::binary_search(given.begin(), given.end(), c); };
  int64_t flipped = 0;
  for (const auto& t : out.triangles)
    if (!held(cornersOf(out, t, tol)) && held(cornersOf(out, {t[0], t[2], t[1]}, tol))) ++flipped;
  return flipped;
}

void keepPieces(Work& w, double minPieceMm3, int& pieces, RepairReport& r) {
  KeptPieces kept;
  w.s = keepPieces(w.s, minPieceMm3, &kept);
  pieces = kept.pieces;
  r.removedComponentTriangles += kept.removedTriangles;
}

Status fillHoles(Work& w, const RepairParams& p, RepairReport& r) {
  const auto edges = edgeUses(w.s);
  // Hole loops run against the boundary triangles: a triangle edge a->b on a hole gives b->a.
  std::multimap<int32_t, int32_t> next;
  for (const auto& t : w.s.triangles)
    for (int e = 0; e < 3; ++e) {
      const int32_t a = t[e], b = t[(e + 1) % 3];
      if (edges.at(edgeKey(a, b)).count == 1) next.emplace(b, a);
    }
  while (!next.empty()) {
    std::vector<int32_t> loop{next.begin()->first};
    int32_t v = next.begin()->second;
    next.erase(next.begin());
    while (v != loop.front()) {
      auto it = next.find(v);
      if (it == next.end()) return badInput("a hole's boundary is not a closed loop: the surface is not closable");
      loop.push_back(v);
      v = it->second;
      next.erase(it);
      if (int64_t(loop.size()) > p.maxHoleEdges)
        return badInput("a hole of more than " + std::to_string(p.maxHoleEdges) + " edges: the surface is not closable");
    }
    ++r.filledHoles;
    if (loop.size() == 3) {
      w.s.triangles.push_back({loop[0], loop[1], loop[2]});
      continue;
    }
    Vec3 c{0, 0, 0};
    for (int32_t x : loop)
      for (int a = 0; a < 3; ++a) c[a] += w.s.points[x][a] / double(loop.size());
    const int32_t ci = int32_t(w.s.points.size());
    w.s.points.push_back(c);
    for (size_t i = 0; i < loop.size(); ++i) w.s.triangles.push_back({loop[i], loop[(i + 1) % loop.size()], ci});
  }
  return ok();
}

// Relaxes the nodes of crossing triangles and their neighbours towards their neighbours' mean.
void relaxIntersections(Work& w, RepairReport& r) {
  const auto nbr = nodeNeighbours(w.s);  // the triangles stay as they are
  for (int round = 0; round < 30; ++round) {
    const auto pairs = intersectingTriangles(w.s);
    if (pairs.empty()) return;
    std::set<int32_t> nodes;
    for (auto [a, b] : pairs)
      for (int32_t t : {a, b})
        for (int32_t v : w.s.triangles[t]) nodes.insert(v);
    std::set<int32_t> ring = nodes;
    for (int32_t v : nodes) ring.insert(nbr[v].begin(), nbr[v].end());
    std::vector<std::pair<int32_t, Vec3>> moves;
    for (int32_t v : ring) {
      Vec3 m{0, 0, 0};
      for (int32_t u : nbr[v])
        for (int a = 0; a < 3; ++a) m[a] += w.s.points[u][a] / double(nbr[v].size());
      Vec3 x = w.s.points[v];
      for (int a = 0; a < 3; ++a) x[a] = 0.5 * x[a] + 0.5 * m[a];
      moves.emplace_back(v, x);
    }
    for (auto& [v, x] : moves) w.s.points[v] = x;
    r.smoothedNodes += int64_t(moves.size());
  }
}

void dropUnusedNodes(Work& w) {
  std::vector<int32_t> remap(w.s.points.size(), -1);
  Work out;
  for (auto t : w.s.triangles) {
    for (auto& v : t) {
      if (remap[v] < 0) {
        remap[v] = int32_t(out.s.points.size());
        out.s.points.push_back(w.s.points[v]);
      }
      v = remap[v];
    }
    out.s.triangles.push_back(t);
  }
  w = std::move(out);
}

}  // namespace

nlohmann::json toJson(const RepairReport& r) {
  return {{"before", toJson(r.before)},
          {"after", toJson(r.after)},
          {"welded_nodes", r.weldedNodes},
          {"removed_degenerate", r.removedDegenerate},
          {"removed_duplicate", r.removedDuplicate},
          {"removed_non_manifold", r.removedNonManifold},
          {"split_vertices", r.splitVertices},
          {"flipped_triangles", r.flippedTriangles},
          {"removed_component_triangles", r.removedComponentTriangles},
          {"filled_holes", r.filledHoles},
          {"smoothed_nodes", r.smoothedNodes},
          {"max_displacement_mm", r.maxDisplacementMm},
          {"diagonal_mm", r.diagonalMm}};
}

Result<Surface> repairSurface(const Surface& in, const RepairParams& p, RepairReport& r, double minPieceMm3) {
  r = {};
  int pieces = countPieces(in, minPieceMm3).pieces;  // as keepPieces would leave them
  r.before = validateSurface(in, pieces);
  r.diagonalMm = boundingDiagonal(in);
  if (in.empty()) return badInput("the surface is empty");
  if (r.before.watertight()) {
    r.after = r.before;
    return in;
  }
  Work w{in};
  const double weldTolerance = 1e-7 * r.diagonalMm;
  r.weldedNodes = weld(w, weldTolerance);
  for (int pass = 0; pass < 4; ++pass) {
    dropDegenerateAndDuplicates(w, r.diagonalMm, r);
    dropNonManifoldEdges(w, r);
    splitBowTies(w, r);
    orientConsistently(w);
    faceOutwards(w);  // a piece's volume tells it from a fragment only when it faces out
    keepPieces(w, minPieceMm3, pieces, r);
    if (w.s.triangles.empty()) return badInput("nothing is left of the surface after removing its defects");
    if (auto s = fillHoles(w, p, r); !s) return s.error();
    const auto edges = edgeUses(w.s);
    bool clean = nonManifoldVertices(w.s).empty();
    for (const auto& [k, u] : edges) clean &= u.count == 2 && u.balance == 0;
    if (clean) break;
  }
  faceOutwards(w);
  r.flippedTriangles = flippedFrom(in, w.s, weldTolerance);  // before any node moves
  relaxIntersections(w, r);
  dropUnusedNodes(w);
  // How far the repaired surface is from the input: each node's distance to the input triangles
  // (hole patches and relaxed nodes are the ones that can be away from it).
  const double bound = p.maxDisplacement * r.diagonalMm;
  if (bound > 0) {  // 0: unbounded
    const SurfaceDistance distance(in);
    for (const auto& pt : w.s.points) r.maxDisplacementMm = std::max(r.maxDisplacementMm, distance(pt, 2 * bound));
  }
  r.after = validateSurface(w.s, pieces);
  if (bound > 0 && r.maxDisplacementMm > bound) {
    char b[200];
    std::snprintf(b, sizeof b, "repair would move the surface by %s%.3g mm, more than %.3g %% of its diagonal (%.3g mm)",
                  r.maxDisplacementMm >= 2 * bound ? "at least " : "", r.maxDisplacementMm, p.maxDisplacement * 100, bound);
    return badInput(b);
  }
  if (!r.after.watertight()) return badInput("the surface could not be made watertight: " + r.after.problems());
  return w.s;
}

}  // namespace osteo::surface
