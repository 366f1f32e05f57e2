#include "surface/Remesh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/VecMath.h"
#include "base/ParamsJson.h"
#include "surface/HalfEdgeMesh.h"
#include "surface/MeshTopology.h"
#include "surface/Separation.h"
#include "surface/Smoothing.h"
#include "surface/Untangle.h"
#include "surface/Validation.h"
#include "surface/SurfaceDistance.h"

namespace osteo::surface {
namespace {

using P = HalfEdgeMesh::Point;
using VH = HalfEdgeMesh::VertexHandle;

Vec3 toVec(const P& p) { return {p[0], p[1], p[2]}; }
P toPoint(const Vec3& v) { return {v[0], v[1], v[2]}; }

// No target may exceed a neighbour's by more than gradation x their distance.
void grade(const Surface& s, const std::vector<std::vector<int32_t>>& nbr, double gradation, std::vector<double>& h) {
  for (int pass = 0; pass < 100; ++pass) {
    bool changed = false;
    for (size_t v = 0; v < s.points.size(); ++v)
      for (int32_t u : nbr[v]) {
        const double lim = h[u] + gradation * norm(sub(s.points[u], s.points[v]));
        if (lim < h[v] - 1e-12) {
          h[v] = lim;
          changed = true;
        }
      }
    if (!changed) break;
  }
}

// Target edge per input node: the tet size, shortened by curvature, by the wall's thickness (a ray
// inwards) and by the gap to the next wall outside (a ray outwards), then graded.
std::vector<double> sizing(const Surface& s, const SurfaceDistance& dist, const std::vector<std::vector<int32_t>>& nbr,
                           const RemeshParams& p, double voxelMm, double target) {
  const auto normals = nodeNormals(s);
  const double hMin = std::min(target, p.minEdge * voxelMm), eps = p.approximation * voxelMm;
  std::vector<double> h(s.points.size(), target);
  for (size_t v = 0; v < s.points.size(); ++v) {
    double kappa = 0;
    for (int32_t u : nbr[v]) {
      const double len = norm(sub(s.points[u], s.points[v]));
      const double c = std::clamp(dot(normals[v], normals[u]), -1.0, 1.0);
      if (len > 0) kappa = std::max(kappa, std::acos(c) / len);
    }
    double hv = kappa > 0 ? std::sqrt(8 * eps / kappa) : target;
    const Vec3 in{-normals[v][0], -normals[v][1], -normals[v][2]};
    hv = std::min(hv, rayDistance(s, dist.grid(), s.points[v], in, target, int32_t(v)));
    hv = std::min(hv, rayDistance(s, dist.grid(), s.points[v], normals[v], target, int32_t(v)));
    h[v] = std::clamp(hv, hMin, target);
  }
  grade(s, nbr, p.gradation, h);
  return h;
}

class Remesher {
 public:
  Remesher(const Surface& ref, const std::vector<double>& refSize, HalfEdgeMesh& m)
      : ref_(ref), dist_(ref), refSize_(refSize), m_(m) {
    m_.add_property(size_);
    for (auto v : m_.vertices()) {
      m_.property(size_, v) = std::numeric_limits<double>::infinity();
      project(v);
    }
  }
  ~Remesher() { m_.remove_property(size_); }

  void splitLong() {
    for (int pass = 0; pass < 10; ++pass) {
      bool any = false;
      const int ne = int(m_.n_edges());  // the edges a split makes wait for the next pass
      for (int i = 0; i < ne; ++i) {
        const auto e = m_.edge_handle(i);
        const auto h = m_.halfedge_handle(e, 0);
        const VH a = m_.from_vertex_handle(h), b = m_.to_vertex_handle(h);
        const double hab = target(a, b);
        if (m_.calc_edge_length(e) <= 4.0 / 3.0 * hab) continue;
        const VH v = m_.split(e, 0.5 * (m_.point(a) + m_.point(b)));
        m_.property(size_, v) = hab;  // until the projection finds its own
        project(v);
        any = true;
      }
      if (!any) break;
    }
  }

  void collapseShort() {
    for (auto e : m_.edges()) {
      if (m_.status(e).deleted()) continue;
      auto h = m_.halfedge_handle(e, 0);
      const VH a = m_.from_vertex_handle(h), b = m_.to_vertex_handle(h);
      const double hab = target(a, b);
      if (m_.calc_edge_length(e) >= 0.8 * hab) continue;
      const P mid = 0.5 * (m_.point(a) + m_.point(b));
      if (!m_.is_collapse_ok(h)) {
        h = m_.opposite_halfedge_handle(h);
        if (!m_.is_collapse_ok(h)) continue;
      }
      if (!collapseKeepsShape(a, b, mid, hab)) continue;
      const VH kept = m_.to_vertex_handle(h);
      m_.set_point(kept, mid);
      m_.collapse(h);
      project(kept);
    }
    m_.garbage_collection();
  }

  // Collapses the shortest collapsible edge of each given face (indices as fromHalfEdge numbers
  // them: the mesh holds no garbage between rounds).
  void collapseShortestEdges(const std::vector<int32_t>& faces) {
    for (int32_t fi : faces) {
      const auto f = m_.face_handle(fi);
      if (!f.is_valid() || m_.status(f).deleted()) continue;
      HalfEdgeMesh::HalfedgeHandle best;
      double shortest = std::numeric_limits<double>::infinity();
      for (auto h : m_.fh_range(f)) {
        const double len = m_.calc_edge_length(h);
        if (len < shortest && (m_.is_collapse_ok(h) || m_.is_collapse_ok(m_.opposite_halfedge_handle(h)))) {
          shortest = len;
          best = m_.is_collapse_ok(h) ? h : m_.opposite_halfedge_handle(h);
        }
      }
      if (!best.is_valid()) continue;
      const VH kept = m_.to_vertex_handle(best);
      m_.set_point(kept, 0.5 * (m_.point(kept) + m_.point(m_.from_vertex_handle(best))));
      m_.collapse(best);
      project(kept);
    }
    m_.garbage_collection();
  }

  void flipToValence() {
    for (auto e : m_.edges()) {
      if (m_.is_boundary(e) || !m_.is_flip_ok(e)) continue;
      const auto h0 = m_.halfedge_handle(e, 0), h1 = m_.halfedge_handle(e, 1);
      const VH a = m_.to_vertex_handle(h0), b = m_.to_vertex_handle(h1);
      const VH c = m_.to_vertex_handle(m_.next_halfedge_handle(h0)), d = m_.to_vertex_handle(m_.next_halfedge_handle(h1));
      auto dev = [](int val) { return (val - 6) * (val - 6); };
      const int va = int(m_.valence(a)), vb = int(m_.valence(b)), vc = int(m_.valence(c)), vd = int(m_.valence(d));
      const int before = dev(va) + dev(vb) + dev(vc) + dev(vd);
      const int after = dev(va - 1) + dev(vb - 1) + dev(vc + 1) + dev(vd + 1);
      if (after >= before || va <= 3 || vb <= 3) continue;
      if (!flipKeepsShape(b, a, c, d)) continue;
      m_.flip(e);
    }
  }

  void relaxTangentially() {
    std::vector<P> moved(m_.n_vertices());
    for (auto v : m_.vertices()) {
      P q(0, 0, 0);
      double w = 0;
      for (auto u : m_.vv_range(v)) {
        q += m_.point(u);
        w += 1;
      }
      const P& x = m_.point(v);
      if (w == 0) {
        moved[v.idx()] = x;
        continue;
      }
      q /= w;
      const Vec3 n = normal(v), d = toVec(q - x);
      const double along = dot(n, d);
      moved[v.idx()] = x + P(d[0] - along * n[0], d[1] - along * n[1], d[2] - along * n[2]);
    }
    for (auto v : m_.vertices()) {
      const P before = m_.point(v);
      m_.set_point(v, moved[v.idx()]);
      project(v);
      if (!ringKeepsOrientation(v, before)) {
        m_.set_point(v, before);
        project(v);
      }
    }
  }

 private:
  double target(VH a, VH b) const { return std::min(m_.property(size_, a), m_.property(size_, b)); }

  // Onto the input's nearest triangle that faces the same way (never onto the other side of a thin
  // wall or across a narrow gap).
  void project(VH v) {
    const Vec3 x = toVec(m_.point(v)), n = normal(v);
    const bool oriented = norm(n) > 0;
    double limit = 2 * dist_.grid().cell();
    SurfaceDistance::Nearest hit;
    for (int tries = 0; tries < 3 && hit.triangle < 0; ++tries, limit *= 2)
      hit = dist_.nearest(x, limit, oriented ? &n : nullptr, 0.3);
    if (hit.triangle < 0) hit = dist_.nearest(x, limit);  // a fold: its normal is no guide
    if (hit.triangle < 0) return;
    if (hit.distance > m_.property(size_, v)) return;  // a jump, not a projection: stay
    m_.set_point(v, toPoint(hit.point));
    const auto& t = ref_.triangles[hit.triangle];
    m_.property(size_, v) = std::min({refSize_[t[0]], refSize_[t[1]], refSize_[t[2]]});
  }

  Vec3 normal(VH v) const {
    Vec3 n{0, 0, 0};
    for (auto f : m_.vf_range(v)) {
      const Vec3 fn = faceNormal(f);
      for (int a = 0; a < 3; ++a) n[a] += fn[a];
    }
    return unit(n);
  }
  Vec3 faceNormal(HalfEdgeMesh::FaceHandle f) const {
    auto it = m_.cfv_iter(f);
    const Vec3 a = toVec(m_.point(*it)), b = toVec(m_.point(*++it)), c = toVec(m_.point(*++it));
    return cross(sub(b, a), sub(c, a));
  }

  // After moving v from `before`: no triangle of its ring turned by more than 60 degrees.
  bool ringKeepsOrientation(VH v, const P& before) {
    const P now = m_.point(v);
    std::vector<Vec3> after;
    for (auto f : m_.vf_range(v)) after.push_back(faceNormal(f));
    m_.set_point(v, before);
    size_t i = 0;
    bool okay = true;
    for (auto f : m_.vf_range(v)) {
      const Vec3 n0 = unit(faceNormal(f)), n1 = unit(after[i++]);
      okay &= dot(n0, n1) > 0.5 && norm(after[i - 1]) > 1e-12;
    }
    m_.set_point(v, now);
    return okay;
  }

  // Moving a and b to mid: no edge longer than 4/3 target, no triangle turned by more than 45 degrees
  // or left with an angle under 10 degrees. An edge under a quarter of its target (a needle TetGen
  // must keep, since switch Y keeps the surface) goes as long as no triangle ends worse than the
  // worst around it now.
  bool collapseKeepsShape(VH a, VH b, const P& mid, double hab) {
    const double ab = (m_.point(a) - m_.point(b)).norm();
    const bool needle = ab < 0.25 * hab;
    for (VH x : {a, b})
      for (auto u : m_.vv_range(x))
        if (u != a && u != b && (m_.point(u) - mid).norm() > 4.0 / 3.0 * hab + (needle ? ab : 0.0)) return false;
    double worstNow = 180, worstAfter = 180;
    for (VH x : {a, b})
      for (auto f : m_.vf_range(x)) {
        Vec3 p[3], q[3];
        int i = 0, touches = 0;
        for (auto w : m_.fv_range(f)) {
          touches += w == a || w == b;
          q[i] = toVec(m_.point(w));
          p[i++] = toVec(w == a || w == b ? mid : m_.point(w));
        }
        if (needle) worstNow = std::min(worstNow, minAngle(q[0], q[1], q[2]));
        if (touches == 2) continue;  // removed by the collapse
        const Vec3 n0 = unit(faceNormal(f)), n1 = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        const double len = norm(n1);
        if (len < 1e-12 || dot(n0, n1) / len < std::cos(M_PI / 4)) return false;
        worstAfter = std::min(worstAfter, minAngle(p[0], p[1], p[2]));
        if (!needle && worstAfter < 10.0) return false;  // only a needle is measured against what it leaves
      }
    return worstAfter >= (needle ? std::min(10.0, worstNow) : 10.0);
  }

  // Flipping the edge of triangles (a, b, c) and (b, a, d) to c-d: it must not fold the pair, turn
  // either new triangle away from the old pair, or make the smallest angle worse.
  bool flipKeepsShape(VH a, VH b, VH c, VH d) const {
    const Vec3 A = toVec(m_.point(a)), B = toVec(m_.point(b)), C = toVec(m_.point(c)), D = toVec(m_.point(d));
    const Vec3 n1 = unit(cross(sub(B, A), sub(C, A))), n2 = unit(cross(sub(A, B), sub(D, B)));
    const Vec3 n3 = cross(sub(A, C), sub(D, C)), n4 = cross(sub(B, D), sub(C, D));
    if (norm(n3) < 1e-12 || norm(n4) < 1e-12) return false;
    const double oldDot = dot(n1, n2), newDot = dot(unit(n3), unit(n4));
    if (newDot < std::min(oldDot, std::cos(M_PI / 9))) return false;
    // Both new triangles must face the way the old pair did.
    const Vec3 avg = unit({n1[0] + n2[0], n1[1] + n2[1], n1[2] + n2[2]});
    if (dot(unit(n3), avg) < 0.5 || dot(unit(n4), avg) < 0.5) return false;
    return std::min(minAngle(C, A, D), minAngle(D, B, C)) >= std::min(minAngle(A, B, C), minAngle(B, A, D));
  }

 public:
  static double minAngle(const Vec3& a, const Vec3& b, const Vec3& c) {
    auto ang = [](const Vec3& p, const Vec3& q, const Vec3& r) {
      const Vec3 u = unit(sub(q, p)), v = unit(sub(r, p));
      return std::acos(std::clamp(dot(u, v), -1.0, 1.0)) * 180 / M_PI;
    };
    return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
  }

 private:
  const Surface& ref_;
  SurfaceDistance dist_;
  const std::vector<double>& refSize_;
  HalfEdgeMesh& m_;
  OpenMesh::VPropHandleT<double> size_;
};

}  // namespace

Result<Surface> remesh(const Surface& in, const RemeshParams& p, double voxelMm, double edgeMm, const TaskContext& ctx,
                       RemeshReport* report) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (in.empty()) return badInput("remesh: the surface is empty");
  if (!p.enabled) return in;
  // Never finer than min_edge: a tiny tet size must not split the surface without end.
  const double target = std::max(p.edgeMm > 0 ? p.edgeMm : edgeMm > 0 ? edgeMm : 3 * voxelMm, p.minEdge * voxelMm);
  const SurfaceDistance refDist(in);
  const auto nbr = nodeNeighbours(in);
  auto refSize = sizing(in, refDist, nbr, p, voxelMm, target);
  HalfEdgeMesh m;
  if (!toHalfEdge(in, m)) return badInput("remesh: the surface is not an oriented 2-manifold");
  {
    Remesher r(in, refSize, m);
    for (int it = 0; it < p.iterations; ++it) {
      if (ctx.cancelled()) return cancelledError();
      ctx.progress(double(it) / p.iterations, "remeshing");
      r.splitLong();
      r.collapseShort();
      r.flipToValence();
      r.relaxTangentially();
    }
    // A fold where the surface turns back on itself within an edge (the tip of a thin spike): the
    // crossing triangles' shortest edges are collapsed until none crosses.
    size_t last = std::numeric_limits<size_t>::max();
    for (int round = 0; round < 4; ++round) {
      const Surface now = fromHalfEdge(m);
      const auto pairs = intersectingTriangles(now);
      if (pairs.empty() || pairs.size() >= last) break;
      last = pairs.size();
      std::vector<int32_t> faces;
      for (auto [a, b] : pairs) faces.insert(faces.end(), {a, b});
      r.collapseShortestEdges(faces);
    }
  }
  Surface out = fromHalfEdge(m);
  // The volume offset can push nodes across a narrow gap the remeshing left (8 crossing pairs in a
  // million triangles on a long bone): those nodes go back towards where the remeshing put them.
  const Surface remeshed = out;
  restoreVolume(out, signedVolume(in), p.approximation * voxelMm);
  int64_t crossing = int64_t(intersectingTriangles(out).size());
  if (crossing > 0) {
    untangle(out, remeshed);
    crossing = int64_t(intersectingTriangles(out).size());
  }
  bool fellBack = false;
  if (crossing > 0) {  // the input does not cross itself: keep it instead
    out = in;
    fellBack = true;
  }
  const int64_t separated = p.minGap > 0 ? separateSheets(out, p.minGap * voxelMm, 0.75 * p.minGap * voxelMm) : 0;
  if (report) {
    *report = {};
    report->targetMm = target;
    report->fellBack = fellBack;
    report->crossingPairs = crossing;
    report->separatedNodes = separated;
    report->minTargetMm = refSize.empty() ? target : *std::min_element(refSize.begin(), refSize.end());
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = 0, ang = 180;
    int64_t n = 0;
    for (const auto& t : out.triangles) {
      for (int e = 0; e < 3; ++e) {
        const double len = norm(sub(out.points[t[(e + 1) % 3]], out.points[t[e]]));
        lo = std::min(lo, len);
        hi = std::max(hi, len);
        sum += len;
        ++n;
      }
      ang = std::min(ang, Remesher::minAngle(out.points[t[0]], out.points[t[1]], out.points[t[2]]));
    }
    report->minEdgeMm = n ? lo : 0;
    report->maxEdgeMm = hi;
    report->meanEdgeMm = n ? sum / double(n) : 0;
    report->minAngleDeg = ang;
  }
  return out;
}

}  // namespace osteo::surface
