#pragma once
// Element quality (reference eq. 8.1 and the usual FE measures), histograms and selection.
//   rho = min edge / max edge (1 = regular tetrahedron, ~0 = sliver)
//   minimum dihedral angle (degrees, 70.53 for a regular tetrahedron)
//   radius-edge ratio = circumradius / shortest edge (0.612 for a regular tetrahedron)
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "volmesh/TetMesh.h"

namespace osteo::volmesh {

// FE-ready: every element at least this good (and none inverted).
inline constexpr double kFeReadyDihedral = 10.0;  // degrees
inline constexpr double kFeReadyRho = 0.15;

struct ElementQuality {
  double rho = 0, minDihedralDeg = 0, radiusEdge = 0, volume = 0;
};

ElementQuality elementQuality(const TetMesh& m, const Tet& t);
ElementQuality elementQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
inline bool feReady(const ElementQuality& q) {
  return q.volume > 0 && q.minDihedralDeg >= kFeReadyDihedral && q.rho >= kFeReadyRho;
}
std::vector<ElementQuality> meshQuality(const TetMesh& m);

enum class QualityMeasure { Rho, MinDihedral, RadiusEdge, Volume };
double measureOf(const ElementQuality& q, QualityMeasure m);

struct Histogram {
  double lo = 0, hi = 1;
  std::vector<int64_t> counts;
};
Histogram histogram(const std::vector<ElementQuality>& q, QualityMeasure m, int bins, double lo, double hi);

struct QualitySummary {
  int64_t elements = 0, nodes = 0;
  double minRho = 0, meanRho = 0, minDihedral = 0, meanDihedral = 0, maxRadiusEdge = 0, totalVolume = 0;
  int64_t rhoBelow01 = 0, rhoBelow02 = 0, rhoBelow03 = 0;  // counts below thresholds
  int64_t belowFeReady = 0;  // elements below the FE-ready bounds or inverted
  Histogram rhoHistogram;                                  // 20 bins over [0, 1]
  Histogram dihedralHistogram;                             // 20 bins over [0, 75] degrees
};
QualitySummary summarize(const TetMesh& m, const std::vector<ElementQuality>& q);
inline bool feReady(const QualitySummary& s) { return s.belowFeReady == 0; }
// Adds the summary of another (separate) mesh: counts and histograms add, extremes and means combine.
void combine(QualitySummary& into, const QualitySummary& other);
nlohmann::json toJson(const QualitySummary& s);

// Indices of the elements whose measure lies in [lo, hi].
std::vector<int32_t> selectByQuality(const std::vector<ElementQuality>& q, QualityMeasure m, double lo, double hi);

// A clipping plane A x + B y + C z + D = 0 (mm). Whole elements are kept: those whose centroid has
// A x + B y + C z + D >= 0, for every plane given.
struct Plane {
  double a = 1, b = 0, c = 0, d = 0;
};
std::vector<int32_t> clipElements(const TetMesh& m, const std::vector<Plane>& planes);

// The sub-mesh of the given elements, with its own compact node numbering.
TetMesh subMesh(const TetMesh& m, const std::vector<int32_t>& elements);

}  // namespace osteo::volmesh
