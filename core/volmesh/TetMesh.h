#pragma once
// A linear tetrahedral mesh in world millimetres; `region` tags each element (its label value).
#include <array>
#include <cstdint>
#include <vector>

#include "base/Geometry.h"

namespace osteo::volmesh {

using Tet = std::array<int32_t, 4>;

// The faces of a positive tetrahedron, facing outwards: face f is opposite node f.
inline constexpr int kTetFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct TetMesh {
  std::vector<Vec3> points;
  std::vector<Tet> tets;
  std::vector<int32_t> region;  // per tet
  bool empty() const { return tets.empty(); }
};

// Faces of elements that no other element shares: the outer surface. face = local face number
// 0..3 opposite to local node `face` (Abaqus numbering is applied by the exporter).
struct BoundaryFace {
  int32_t tet = 0;
  int face = 0;
};
// Of the given elements only (a selection, a clipped part) when `elements` is set.
std::vector<BoundaryFace> boundaryFaces(const TetMesh& m, const std::vector<int32_t>* elements = nullptr);

double tetVolume(const TetMesh& m, const Tet& t);  // signed, positive for TetGen's orientation
double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace osteo::volmesh
