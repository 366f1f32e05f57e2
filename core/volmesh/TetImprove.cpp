#include "volmesh/TetImprove.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "base/Parallel.h"
#include "base/VecMath.h"
#include "base/ParamsJson.h"
#include "surface/SurfaceDistance.h"

namespace osteo::volmesh {
namespace {

using V = Vec3;
using Face = std::array<int32_t, 3>;

Face sortedFace(Face f) {
  std::sort(f.begin(), f.end());
  return f;
}

// Polygon triangulations of a ring of n = 3..7 nodes (index triples), built once.
using Triangulation = std::vector<std::array<int, 3>>;
void triangulate(int lo, int hi, Triangulation& cur, std::vector<Triangulation>& out, std::vector<std::pair<int, int>>& todo) {
  if (hi - lo < 2) {
    if (todo.empty()) {
      out.push_back(cur);
      return;
    }
    auto [l, h] = todo.back();
    todo.pop_back();
    triangulate(l, h, cur, out, todo);
    todo.emplace_back(l, h);
    return;
  }
  for (int k = lo + 1; k < hi; ++k) {
    cur.push_back({lo, k, hi});
    todo.emplace_back(k, hi);
    triangulate(lo, k, cur, out, todo);
    todo.pop_back();
    cur.pop_back();
  }
}
const std::vector<Triangulation>& triangulations(int n) {
  static const auto all = [] {
    std::vector<std::vector<Triangulation>> t(8);
    for (int k = 3; k <= 7; ++k) {
      Triangulation cur;
      std::vector<std::pair<int, int>> todo;
      triangulate(0, k - 1, cur, t[k], todo);
    }
    return t;
  }();
  return all[n];
}

class Improver {
 public:
  Improver(TetMesh& m, const ImproveParams& p)
      : m_(m),
        p_(p),
        dihedralScale_(std::max(p.goalDihedral, 1.0)),
        rhoScale_(std::max(p.goalRho, 0.01)),
        rhoFloor_(std::min(rhoScale_, kFeReadyRho)) {
    alive_.assign(m_.tets.size(), 1);
    vt_.resize(m_.points.size());
    for (int32_t t = 0; t < int32_t(m_.tets.size()); ++t)
      for (int32_t v : m_.tets[t]) vt_[v].push_back(t);
    nodeFaces_.resize(m_.points.size());
    hullPoints_ = m_.points;
    std::vector<uint8_t> open(m_.tets.size(), 0);  // bit f: face f is on the boundary
    parallelFor(0, int64_t(m_.tets.size()), [&](int64_t t) {
      for (int f = 0; f < 4; ++f)
        if (across(int32_t(t), outwardFace(int32_t(t), f)) < 0) open[size_t(t)] |= uint8_t(1u << f);
    });
    std::vector<BoundaryFace> bfs;
    for (int32_t t = 0; t < int32_t(m_.tets.size()); ++t)
      for (int f = 0; f < 4; ++f)
        if (open[size_t(t)] & (1u << f)) bfs.push_back({t, f});
    std::vector<std::vector<int32_t>> hullAt(m_.points.size());
    for (const auto& bf : bfs) {
      const Face f = outwardFace(bf.tet, bf.face);
      for (int32_t v : f) {
        nodeFaces_[v].push_back(f);
        hullAt[v].push_back(int32_t(hull_.size()));
      }
      hull_.push_back(f);
    }
    // A boundary node moves by less than its edges, so the surface it goes back onto is within the
    // faces two rings around it: a search there instead of a grid's costs a fifth of the pass.
    nearHull_.resize(m_.points.size());
    for (int32_t v = 0; v < int32_t(m_.points.size()); ++v) {
      if (hullAt[v].empty()) continue;
      auto& near = nearHull_[v];
      for (int32_t f : hullAt[v])
        for (int32_t u : hull_[f]) near.insert(near.end(), hullAt[u].begin(), hullAt[u].end());
      std::sort(near.begin(), near.end());
      near.erase(std::unique(near.begin(), near.end()), near.end());
    }
  }

  // The other element that holds face g of element t, or -1 on the boundary.
  int32_t across(int32_t t, Face g) const {
    if (vt_[g[1]].size() < vt_[g[0]].size()) std::swap(g[0], g[1]);
    if (vt_[g[2]].size() < vt_[g[0]].size()) std::swap(g[0], g[2]);
    for (int32_t u : vt_[g[0]]) {
      if (u == t) continue;
      const Tet& x = m_.tets[u];
      if (std::find(x.begin(), x.end(), g[1]) != x.end() && std::find(x.begin(), x.end(), g[2]) != x.end()) return u;
    }
    return -1;
  }

  double quality(const Tet& t) const { return qualityAt(t, -1, {}); }
  double quality(int32_t t) const { return quality(m_.tets[t]); }
  bool bad(const ElementQuality& q) const {
    return q.volume <= 0 || q.minDihedralDeg < p_.goalDihedral || q.rho < p_.goalRho;
  }
  bool bad(int32_t t) const { return bad(elementQuality(m_, m_.tets[t])); }
  bool alive(int32_t t) const { return alive_[t] != 0; }
  // The elements created or reshaped since the last call.
  std::vector<int32_t> takeTouched() { return std::exchange(touched_, {}); }

  // Tries to improve element t; true if the mesh changed.
  bool work(int32_t t, ImproveReport& r) {
    if (!alive_[t]) return false;
    const Tet tet = m_.tets[t];
    static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (const auto& e : kEdges)
      if (removeEdge(tet[e[0]], tet[e[1]])) {
        ++r.edgeRemovals;
        return true;
      }
    for (int f = 0; f < 4; ++f)
      if (flip23(t, f)) {
        ++r.flips23;
        return true;
      }
    bool moved = false;
    for (int32_t v : tet) {
      const bool boundary = !nodeFaces_[v].empty();
      if (moveNode(v)) {
        moved = true;
        ++(boundary ? r.boundaryMoves : r.nodeMoves);
      }
    }
    if (moved) return true;
    if (exude(t)) {
      ++r.exuded;
      return true;
    }
    if (!feReady(elementQuality(m_, tet))) {
      std::vector<std::pair<double, std::array<int32_t, 2>>> edges;
      for (const auto& e : kEdges)
        edges.push_back({norm(sub(m_.points[tet[e[0]]], m_.points[tet[e[1]]])), {tet[e[0]], tet[e[1]]}});
      std::sort(edges.begin(), edges.end());
      for (const auto& [length, e] : edges)
        if (collapse(e[0], e[1]) || collapse(e[1], e[0])) {
          ++r.collapsed;
          return true;
        }
    }
    return false;
  }

  std::vector<int32_t> aliveTets() const {
    std::vector<int32_t> out;
    for (int32_t t = 0; t < int32_t(alive_.size()); ++t)
      if (alive_[t]) out.push_back(t);
    return out;
  }

  // Drops removed elements and unused nodes.
  void compact() { m_ = subMesh(m_, aliveTets()); }

 private:
  Face outwardFace(int32_t t, int f) const {
    const Tet& x = m_.tets[t];
    return {x[kTetFaces[f][0]], x[kTetFaces[f][1]], x[kTetFaces[f][2]]};
  }

  // Q of t with node `moved` (if >= 0) at position at; -1 if it inverts.
  double qualityAt(const Tet& t, int32_t moved, const V& at) const {
    V p[4];
    for (int i = 0; i < 4; ++i) p[i] = t[i] == moved ? at : m_.points[t[i]];
    const auto q = elementQuality(p[0], p[1], p[2], p[3]);
    if (q.volume <= 0) return -2;
    // The dihedral angle first: an element below its goal ranks below every element that meets it
    // (in [-1, 0), where rho counts only under the FE-ready floor), so no move trades a dihedral
    // angle for rho; with the angle met, both count over their goals (in [0, 1) until both are met).
    const double dihedral = q.minDihedralDeg / dihedralScale_;
    if (dihedral < 1) return std::min(dihedral, q.rho / rhoFloor_) - 1;
    return std::min(dihedral, q.rho / rhoScale_);
  }
  double worstAround(int32_t v, const V& at) const {
    double w = std::numeric_limits<double>::infinity();
    for (int32_t t : vt_[v]) w = std::min(w, qualityAt(m_.tets[t], v, at));
    return w;
  }

  // Not normalised: length = 2 x the face's area.
  V faceNormal(const Face& f) const {
    return cross(sub(m_.points[f[1]], m_.points[f[0]]), sub(m_.points[f[2]], m_.points[f[0]]));
  }

  // Boundary nodes slide only where their boundary faces are nearly coplanar.
  bool slidable(int32_t v) const {
    V mean{0, 0, 0};
    std::vector<V> normals;
    for (const auto& f : nodeFaces_[v]) {
      normals.push_back(unit(faceNormal(f)));
      mean = along(mean, normals.back(), 1);
    }
    mean = unit(mean);
    // Smooth, not a ridge or a cut face's rim: a move may turn each face by the flat angle.
    const double c = std::cos(3 * p_.flatAngle * std::numbers::pi / 180);
    for (const auto& n : normals)
      if (dot(n, mean) < c) return false;
    return true;
  }
  // A boundary node at `at`: projected onto the original surface; its faces must not turn by more
  // than the flat angle.
  bool placeOnSurface(int32_t v, V& at) const {
    double nearest = std::numeric_limits<double>::infinity();
    V onHull = at;
    for (int32_t h : nearHull_[v]) {
      const Face& f = hull_[h];
      const V q = surface::closestPointOnTriangle(at, hullPoints_[f[0]], hullPoints_[f[1]], hullPoints_[f[2]]);
      if (const double d = norm(sub(q, at)); d < nearest) {
        nearest = d;
        onHull = q;
      }
    }
    at = onHull;
    const double c = std::cos(p_.flatAngle * std::numbers::pi / 180);
    for (const auto& f : nodeFaces_[v]) {
      V q[3];
      for (int i = 0; i < 3; ++i) q[i] = f[i] == v ? at : m_.points[f[i]];
      const V before = unit(faceNormal(f));
      const V after = cross(sub(q[1], q[0]), sub(q[2], q[0]));
      if (norm(after) <= 0 || dot(before, unit(after)) < c) return false;
    }
    return true;
  }

  bool moveNode(int32_t v) {
    const bool boundary = !nodeFaces_[v].empty();
    if (boundary && !slidable(v)) return false;
    const V start = m_.points[v];
    const double q0 = worstAround(v, start);
    double best = q0;
    V bestAt = start;
    auto tryAt = [&](V at) {
      if (boundary && !placeOnSurface(v, at)) return false;
      const double q = worstAround(v, at);
      if (q > best + 1e-9) {
        best = q;
        bestAt = at;
        return true;
      }
      return false;
    };
    // Candidate 1: the mean of the neighbours.
    V mean{0, 0, 0};
    double edge = 0;
    int n = 0;
    for (int32_t t : vt_[v])
      for (int32_t u : m_.tets[t])
        if (u != v) {
          mean = along(mean, m_.points[u], 1);
          edge += norm(sub(m_.points[u], start));
          ++n;
        }
    if (n == 0) return false;
    for (double& x : mean) x /= n;
    edge /= n;
    tryAt(mean);
    // Candidate 2: away from the face opposite v in its worst element.
    int32_t worst = -1;
    double wq = std::numeric_limits<double>::infinity();
    for (int32_t t : vt_[v]) {
      const double q = qualityAt(m_.tets[t], -1, {});
      if (q < wq) {
        wq = q;
        worst = t;
      }
    }
    if (worst >= 0) {
      const Tet& x = m_.tets[worst];
      const int i = int(std::find(x.begin(), x.end(), v) - x.begin());
      const V& a = m_.points[x[kTetFaces[i][0]]];
      const V dir = unit(cross(sub(m_.points[x[kTetFaces[i][1]]], a), sub(m_.points[x[kTetFaces[i][2]]], a)));
      // The outward normal of the opposite face points away from v: go against it.
      for (double s : {0.05, 0.1, 0.2, 0.4}) tryAt(along(bestAt, dir, -s * edge));
    }
    // Compass search around the best so far.
    static const V kDirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (double s = 0.1 * edge; s > 0.005 * edge; s *= 0.5)
      for (int rep = 0; rep < 3; ++rep) {
        bool any = false;
        for (const V& d : kDirs) any |= tryAt(along(bestAt, d, s));
        if (!any) break;
      }
    if (best <= q0 + 1e-9) return false;
    m_.points[v] = bestAt;
    touched_.insert(touched_.end(), vt_[v].begin(), vt_[v].end());
    return true;
  }

  std::vector<int32_t> tetsWith(int32_t a, int32_t b) const {
    std::vector<int32_t> out;
    for (int32_t t : vt_[a])
      if (std::find(m_.tets[t].begin(), m_.tets[t].end(), b) != m_.tets[t].end()) out.push_back(t);
    return out;
  }
  // A candidate element, turned positive; its |volume| is added to `vol`.
  Tet oriented(Tet t, double& vol) const {
    const double v = tetVolume(m_, t);
    if (v < 0) std::swap(t[0], t[1]);
    vol += std::abs(v);
    return t;
  }
  // Replaces elements `old` by `fresh` (same region) if they fill the same volume and raise the
  // worst quality.
  bool replace(const std::vector<int32_t>& old, const std::vector<Tet>& fresh, double freshVolume) {
    double oldVolume = 0, oldQ = std::numeric_limits<double>::infinity(), newQ = oldQ;
    for (int32_t t : old) {
      oldVolume += tetVolume(m_, m_.tets[t]);
      oldQ = std::min(oldQ, quality(t));
    }
    if (std::abs(freshVolume - oldVolume) > 1e-9 * std::max(oldVolume, 1e-30)) return false;
    for (const auto& t : fresh) newQ = std::min(newQ, quality(t));
    if (newQ <= oldQ + 1e-9) return false;
    const int32_t region = m_.region[old[0]];
    for (int32_t t : old)
      if (m_.region[t] != region) return false;
    for (int32_t t : old) {
      alive_[t] = 0;
      for (int32_t v : m_.tets[t]) std::erase(vt_[v], t);
    }
    for (const auto& t : fresh) {
      const int32_t id = int32_t(m_.tets.size());
      touched_.push_back(id);
      m_.tets.push_back(t);
      m_.region.push_back(region);
      alive_.push_back(1);
      for (int32_t v : t) vt_[v].push_back(id);
    }
    return true;
  }

  bool removeEdge(int32_t a, int32_t b) {
    const auto ring = tetsWith(a, b);
    const int n = int(ring.size());
    if (n < 3 || n > 7) return false;
    // Order the ring: each element holds a, b and two ring nodes; chain them into a closed cycle.
    std::vector<std::array<int32_t, 2>> pairs;
    for (int32_t t : ring) {
      std::array<int32_t, 2> o{};
      int k = 0;
      for (int32_t v : m_.tets[t])
        if (v != a && v != b) o[k++] = v;
      pairs.push_back(o);
    }
    std::vector<int32_t> cycle{pairs[0][0], pairs[0][1]};
    std::vector<char> used(n, 0);
    used[0] = 1;
    while (int(cycle.size()) < n) {
      bool found = false;
      for (int i = 0; i < n && !found; ++i)
        if (!used[i] && (pairs[i][0] == cycle.back() || pairs[i][1] == cycle.back())) {
          used[i] = 1;
          cycle.push_back(pairs[i][0] == cycle.back() ? pairs[i][1] : pairs[i][0]);
          found = true;
        }
      if (!found) return false;  // open ring: the edge is on the boundary
    }
    int last = -1;
    for (int i = 0; i < n; ++i)
      if (!used[i]) last = i;
    if (last < 0 || !((pairs[last][0] == cycle.back() && pairs[last][1] == cycle[0]) ||
                      (pairs[last][1] == cycle.back() && pairs[last][0] == cycle[0])))
      return false;
    // Each triangle of the ring gives the same two elements in every triangulation it is part of:
    // each is rated once (35 triangles for a ring of 7, against 42 triangulations of 5).
    double rated[7][7][7];
    auto rate = [&](const std::array<int, 3>& t) {
      double& q = rated[t[0]][t[1]][t[2]];
      if (std::isnan(q)) {
        double vol = 0;
        q = std::min(quality(oriented({a, cycle[t[0]], cycle[t[1]], cycle[t[2]]}, vol)),
                     quality(oriented({b, cycle[t[0]], cycle[t[1]], cycle[t[2]]}, vol)));
      }
      return q;
    };
    for (auto& plane : rated)
      for (auto& row : plane)
        for (double& q : row) q = std::numeric_limits<double>::quiet_NaN();  // not rated yet
    double bestQ = -3;
    const Triangulation* bestTri = nullptr;
    for (const auto& tri : triangulations(n)) {
      double q = std::numeric_limits<double>::infinity();
      for (const auto& t : tri)
        if ((q = std::min(q, rate(t))) <= bestQ) break;
      if (q > bestQ) {
        bestQ = q;
        bestTri = &tri;
      }
    }
    if (!bestTri) return false;
    std::vector<Tet> best;
    double bestVol = 0;
    for (const auto& t : *bestTri)
      for (int32_t apex : {a, b}) best.push_back(oriented({apex, cycle[t[0]], cycle[t[1]], cycle[t[2]]}, bestVol));
    return bestQ > -2 && replace(ring, best, bestVol);  // -2: an element inverts
  }

  // The last resort for an element still below the FE-ready bounds (a sliver on a crease or a fin of
  // the surface, its nodes all on the boundary and none free to slide): node u goes onto node v. The
  // elements around the edge go, the others around u take v instead; kept only if none inverts and
  // their worst beats the worst around u before. A boundary node goes only along an edge of the
  // surface (not across a thin wall), only while the surface stays manifold there (the two faces'
  // third nodes are the only ones next to both) and no face turns by more than three flat angles.
  bool collapse(int32_t u, int32_t v) {
    const bool onBoundary = !nodeFaces_[u].empty();
    if (onBoundary && nodeFaces_[v].empty()) return false;  // v onto u keeps the surface
    auto holds = [](const auto& nodes, int32_t w) { return std::find(nodes.begin(), nodes.end(), w) != nodes.end(); };
    std::vector<Face> gone, moved;  // boundary faces at u: with v (they vanish), without (they follow u)
    for (const auto& f : nodeFaces_[u]) (holds(f, v) ? gone : moved).push_back(f);
    if (onBoundary) {
      if (gone.size() != 2) return false;
      std::vector<int32_t> nextToU, common;
      for (const auto& f : nodeFaces_[u])
        for (int32_t w : f)
          if (w != u && w != v) nextToU.push_back(w);
      for (const auto& f : nodeFaces_[v])
        for (int32_t w : f)
          if (w != v && w != u && holds(nextToU, w) && !holds(common, w)) common.push_back(w);
      if (common.size() != 2) return false;
      const double c = std::cos(3 * p_.flatAngle * std::numbers::pi / 180);
      for (const auto& f : moved) {
        Face g = f;
        std::replace(g.begin(), g.end(), u, v);
        const V after = faceNormal(g);
        if (norm(after) <= 0 || dot(unit(faceNormal(f)), unit(after)) < c) return false;
      }
    }
    const std::vector<int32_t> star = vt_[u];
    double before = std::numeric_limits<double>::infinity(), after = before;
    for (int32_t t : star) {
      before = std::min(before, quality(t));
      if (m_.region[t] != m_.region[star[0]]) return false;
      if (holds(m_.tets[t], v)) continue;
      Tet x = m_.tets[t];
      std::replace(x.begin(), x.end(), u, v);
      after = std::min(after, qualityAt(x, -1, {}));
    }
    if (after <= -2 || after <= before + 1e-9) return false;
    for (int32_t t : star) {
      for (int32_t w : m_.tets[t]) std::erase(vt_[w], t);
      if (holds(m_.tets[t], v)) {
        alive_[t] = 0;
        continue;
      }
      std::replace(m_.tets[t].begin(), m_.tets[t].end(), u, v);
      for (int32_t w : m_.tets[t]) vt_[w].push_back(t);
      touched_.push_back(t);
    }
    for (const auto& f : nodeFaces_[u])
      for (int32_t w : f)
        if (w != u) std::erase_if(nodeFaces_[w], [&](const Face& g) { return sortedFace(g) == sortedFace(f); });
    for (Face f : moved) {
      std::replace(f.begin(), f.end(), u, v);
      for (int32_t w : f) nodeFaces_[w].push_back(f);
    }
    nodeFaces_[u].clear();
    nearHull_[v].insert(nearHull_[v].end(), nearHull_[u].begin(), nearHull_[u].end());
    return true;
  }

  bool flip23(int32_t t, int f) {
    const Face face = outwardFace(t, f);
    const int32_t p = m_.tets[t][f];
    const int32_t other = across(t, face);
    if (other < 0) return false;  // a boundary face
    int32_t q = -1;
    for (int32_t v : m_.tets[other])
      if (v != face[0] && v != face[1] && v != face[2]) q = v;
    double vol = 0;
    const std::vector<Tet> fresh{oriented({p, q, face[0], face[1]}, vol), oriented({p, q, face[1], face[2]}, vol),
                                 oriented({p, q, face[2], face[0]}, vol)};
    return replace({t, other}, fresh, vol);
  }

  // An element with two boundary faces on a flat part of the surface: removed, its other two faces
  // become boundary.
  bool exude(int32_t t) {
    const Tet& x = m_.tets[t];
    std::vector<int> onBoundary;
    for (int f = 0; f < 4; ++f) {
      const Face sf = sortedFace(outwardFace(t, f));
      for (const auto& g : nodeFaces_[sf[0]])
        if (sortedFace(g) == sf) {
          onBoundary.push_back(f);
          break;
        }
    }
    if (onBoundary.size() != 2) return false;
    const Face b0 = outwardFace(t, onBoundary[0]), b1 = outwardFace(t, onBoundary[1]);
    const V n0 = unit(faceNormal(b0)), n1 = unit(faceNormal(b1));
    // The faces that become boundary, facing out of the rest of the mesh (reversed). The surface
    // moves by about the element's thickness, volume / area: allowed while it is a small part of
    // the element's longest edge and no face turns by more than a right angle.
    std::vector<Face> fresh;
    double freshArea = 0;
    for (int f = 0; f < 4; ++f)
      if (f != onBoundary[0] && f != onBoundary[1]) {
        Face g = outwardFace(t, f);
        std::swap(g[1], g[2]);
        const V n = unit(faceNormal(g));
        if (dot(n, n0) <= 0 || dot(n, n1) <= 0) return false;
        freshArea += 0.5 * norm(faceNormal(g));
        fresh.push_back(g);
      }
    double longest = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) longest = std::max(longest, norm(sub(m_.points[x[a]], m_.points[x[b]])));
    const double depth = 3 * std::abs(tetVolume(m_, m_.tets[t])) / std::max(freshArea, 1e-300);
    if (depth > std::tan(p_.flatAngle * std::numbers::pi / 180) * longest) return false;
    // Their common edge (the two nodes opposite the old boundary faces) must not be a boundary edge
    // already, or the surface would become non-manifold there.
    const int32_t c0 = x[onBoundary[0]], c1 = x[onBoundary[1]];
    for (const auto& g : nodeFaces_[c0])
      if (std::find(g.begin(), g.end(), c1) != g.end()) return false;
    for (const Face& old : {b0, b1})
      for (int32_t v : old) std::erase_if(nodeFaces_[v], [&](const Face& g) { return sortedFace(g) == sortedFace(old); });
    for (const auto& g : fresh)
      for (int32_t v : g) nodeFaces_[v].push_back(g);
    alive_[t] = 0;
    for (int32_t v : x) std::erase(vt_[v], t);
    return true;
  }

  TetMesh& m_;
  const ImproveParams& p_;
  const double dihedralScale_, rhoScale_, rhoFloor_;  // the criteria's goals, and rho's floor
  std::vector<char> alive_;
  std::vector<int32_t> touched_;
  std::vector<std::vector<int32_t>> vt_;
  std::vector<std::vector<Face>> nodeFaces_;  // boundary faces (outward) at each node
  // The boundary as TetGen made it, for projection, and its faces near each boundary node.
  std::vector<V> hullPoints_;
  std::vector<Face> hull_;
  std::vector<std::vector<int32_t>> nearHull_;
};

}  // namespace

nlohmann::json toJson(const ImproveReport& r) {
  return {{"before", toJson(r.before)},   {"after", toJson(r.after)},         {"node_moves", r.nodeMoves},
          {"boundary_moves", r.boundaryMoves}, {"flips_2_3", r.flips23}, {"edge_removals", r.edgeRemovals},
          {"exuded", r.exuded},             {"collapsed", r.collapsed},       {"rounds", r.rounds},
          {"seconds", r.seconds}};
}

Status improveMesh(TetMesh& m, const ImproveParams& p, const TaskContext& ctx, ImproveReport& r) {
  if (auto s = osteo::validate(p); !s) return s.error();
  const auto t0 = std::chrono::steady_clock::now();
  r = {};
  const auto before = meshQuality(m);
  r.before = summarize(m, before);
  if (!p.enabled || m.empty()) {
    r.after = r.before;
    return ok();
  }
  if (m.region.size() != m.tets.size()) m.region.assign(m.tets.size(), 0);
  Improver im(m, p);
  // Only the elements a round changed can turn bad: each round looks at those and at the ones
  // still bad, not at the whole mesh again.
  std::vector<int32_t> look;
  for (int32_t t = 0; t < int32_t(before.size()); ++t)
    if (im.bad(before[t])) look.push_back(t);
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  for (int round = 0; round < p.rounds && elapsed() < p.maxSeconds; ++round) {
    if (ctx.cancelled()) return cancelledError();
    ctx.progress(double(round) / p.rounds, "removing slivers");
    std::vector<std::pair<double, int32_t>> bad;
    for (int32_t t : look)
      if (im.alive(t) && im.bad(t)) bad.emplace_back(im.quality(t), t);
    if (bad.empty()) break;
    std::sort(bad.begin(), bad.end());
    int64_t changed = 0, done = 0;
    for (auto [q, t] : bad) {
      if (++done % 256 == 0 && (ctx.cancelled() || elapsed() >= p.maxSeconds)) break;
      if (im.work(t, r)) ++changed;
    }
    r.rounds = round + 1;
    if (changed == 0) break;
    look = im.takeTouched();
    for (auto [q, t] : bad) look.push_back(t);
    std::sort(look.begin(), look.end());
    look.erase(std::unique(look.begin(), look.end()), look.end());
  }
  im.compact();
  r.after = summarize(m, meshQuality(m));
  r.seconds = elapsed();
  return ok();
}

}  // namespace osteo::volmesh
