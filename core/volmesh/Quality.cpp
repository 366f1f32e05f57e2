#include "volmesh/Quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "base/Parallel.h"
#include "base/VecMath.h"

namespace osteo::volmesh {
using V = Vec3;

ElementQuality elementQuality(const TetMesh& m, const Tet& t) {
  return elementQuality(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
}

ElementQuality elementQuality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  const V p[4] = {p0, p1, p2, p3};
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  double lo = std::numeric_limits<double>::max(), hi = 0;
  for (const auto& e : kEdges) {
    const double l = norm(sub(p[e[1]], p[e[0]]));
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  ElementQuality q;
  q.rho = hi > 0 ? lo / hi : 0;
  q.volume = tetVolume(p0, p1, p2, p3);
  // Dihedral angle along edge (i, j): the angle between the normals of the two faces sharing it.
  V n[4];
  for (int f = 0; f < 4; ++f) {
    n[f] = cross(sub(p[kTetFaces[f][1]], p[kTetFaces[f][0]]), sub(p[kTetFaces[f][2]], p[kTetFaces[f][0]]));
    const double l = norm(n[f]);
    if (l > 0)
      for (double& x : n[f]) x /= l;
  }
  double minAngle = 180;
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) {
      // faces a and b share the edge between the two nodes other than a and b
      const double c = std::clamp(-dot(n[a], n[b]), -1.0, 1.0);
      minAngle = std::min(minAngle, std::acos(c) * 180.0 / std::numbers::pi);
    }
  q.minDihedralDeg = minAngle;
  // Circumradius: |a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b) over 12 V, with a, b, c from node 0.
  const V a = sub(p[1], p[0]), b = sub(p[2], p[0]), c = sub(p[3], p[0]);
  const V bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  const double det = dot(a, bc);
  if (std::abs(det) > 0 && lo > 0) {
    V num;
    for (int k = 0; k < 3; ++k) num[k] = dot(a, a) * bc[k] + dot(b, b) * ca[k] + dot(c, c) * ab[k];
    q.radiusEdge = norm(num) / (2 * std::abs(det)) / lo;
  } else {
    q.radiusEdge = std::numeric_limits<double>::infinity();
  }
  return q;
}

std::vector<ElementQuality> meshQuality(const TetMesh& m) {
  std::vector<ElementQuality> q(m.tets.size());
  parallelFor(0, int64_t(m.tets.size()), [&](int64_t i) { q[i] = elementQuality(m, m.tets[i]); });
  return q;
}

double measureOf(const ElementQuality& q, QualityMeasure m) {
  switch (m) {
    case QualityMeasure::Rho: return q.rho;
    case QualityMeasure::MinDihedral: return q.minDihedralDeg;
    case QualityMeasure::RadiusEdge: return q.radiusEdge;
    case QualityMeasure::Volume: return q.volume;
  }
  return 0;
}

Histogram histogram(const std::vector<ElementQuality>& q, QualityMeasure m, int bins, double lo, double hi) {
  Histogram h{lo, hi, std::vector<int64_t>(size_t(std::max(bins, 1)), 0)};
  for (const auto& e : q) {
    const double v = measureOf(e, m);
    const int b = int(std::floor((v - lo) / (hi - lo) * bins));
    ++h.counts[size_t(std::clamp(b, 0, bins - 1))];
  }
  return h;
}

QualitySummary summarize(const TetMesh& m, const std::vector<ElementQuality>& q) {
  QualitySummary s;
  s.elements = int64_t(m.tets.size());
  s.nodes = int64_t(m.points.size());
  if (q.empty()) return s;
  s.minRho = s.minDihedral = std::numeric_limits<double>::max();
  for (const auto& e : q) {
    s.minRho = std::min(s.minRho, e.rho);
    s.meanRho += e.rho / double(q.size());
    s.minDihedral = std::min(s.minDihedral, e.minDihedralDeg);
    s.meanDihedral += e.minDihedralDeg / double(q.size());
    s.maxRadiusEdge = std::max(s.maxRadiusEdge, e.radiusEdge);
    s.totalVolume += e.volume;
    s.rhoBelow01 += e.rho < 0.1;
    s.rhoBelow02 += e.rho < 0.2;
    s.rhoBelow03 += e.rho < 0.3;
    s.belowFeReady += !feReady(e);
  }
  s.rhoHistogram = histogram(q, QualityMeasure::Rho, 20, 0, 1);
  s.dihedralHistogram = histogram(q, QualityMeasure::MinDihedral, 20, 0, 75);
  return s;
}

void combine(QualitySummary& a, const QualitySummary& b) {
  if (b.elements == 0) return;
  if (a.elements == 0) {
    a = b;
    return;
  }
  const double wa = double(a.elements), wb = double(b.elements);
  a.meanRho = (a.meanRho * wa + b.meanRho * wb) / (wa + wb);
  a.meanDihedral = (a.meanDihedral * wa + b.meanDihedral * wb) / (wa + wb);
  a.minRho = std::min(a.minRho, b.minRho);
  a.minDihedral = std::min(a.minDihedral, b.minDihedral);
  a.maxRadiusEdge = std::max(a.maxRadiusEdge, b.maxRadiusEdge);
  a.totalVolume += b.totalVolume;
  a.elements += b.elements;
  a.nodes += b.nodes;
  a.rhoBelow01 += b.rhoBelow01;
  a.rhoBelow02 += b.rhoBelow02;
  a.rhoBelow03 += b.rhoBelow03;
  a.belowFeReady += b.belowFeReady;
  for (auto [into, other] : {std::pair{&a.rhoHistogram, &b.rhoHistogram}, {&a.dihedralHistogram, &b.dihedralHistogram}})
    for (size_t i = 0; i < into->counts.size() && i < other->counts.size(); ++i) into->counts[i] += other->counts[i];
}

nlohmann::json toJson(const QualitySummary& s) {
  return {{"elements", s.elements},         {"nodes", s.nodes},
          {"min_rho", s.minRho},            {"mean_rho", s.meanRho},
          {"min_dihedral_deg", s.minDihedral}, {"mean_min_dihedral_deg", s.meanDihedral},
          {"max_radius_edge", s.maxRadiusEdge}, {"volume_mm3", s.totalVolume},
          {"rho_below_0_1", s.rhoBelow01},  {"rho_below_0_2", s.rhoBelow02},
          {"rho_below_0_3", s.rhoBelow03},  {"below_fe_ready", s.belowFeReady},
          {"fe_ready", feReady(s)},         {"rho_histogram_0_1_20_bins", s.rhoHistogram.counts},
          {"min_dihedral_histogram_0_75_20_bins", s.dihedralHistogram.counts}};
}

std::vector<int32_t> selectByQuality(const std::vector<ElementQuality>& q, QualityMeasure m, double lo, double hi) {
  std::vector<int32_t> out;
  for (int32_t i = 0; i < int32_t(q.size()); ++i) {
    const double v = measureOf(q[i], m);
    if (v >= lo && v <= hi) out.push_back(i);
  }
  return out;
}

std::vector<int32_t> clipElements(const TetMesh& m, const std::vector<Plane>& planes) {
  std::vector<int32_t> out;
  for (int32_t i = 0; i < int32_t(m.tets.size()); ++i) {
    V c{0, 0, 0};
    for (int32_t v : m.tets[i])
      for (int a = 0; a < 3; ++a) c[a] += m.points[v][a] / 4;
    bool keep = true;
    for (const auto& p : planes) keep &= p.a * c[0] + p.b * c[1] + p.c * c[2] + p.d >= 0;
    if (keep) out.push_back(i);
  }
  return out;
}

TetMesh subMesh(const TetMesh& m, const std::vector<int32_t>& elements) {
  TetMesh out;
  std::vector<int32_t> remap(m.points.size(), -1);
  for (int32_t e : elements) {
    Tet t = m.tets[e];
    for (auto& v : t) {
      if (remap[v] < 0) {
        remap[v] = int32_t(out.points.size());
        out.points.push_back(m.points[v]);
      }
      v = remap[v];
    }
    out.tets.push_back(t);
    out.region.push_back(m.region[e]);
  }
  return out;
}

}  // namespace osteo::volmesh
