#pragma once
// A linear tetrahedral mesh in world millimetres; `region` tags each element (its label value).
#include <array>
#include <cstdint>
#include <vector>

#include "base/Geometry.h"

namespace osteo::volmesh {

using Tet = std::array<int32_t, 4>;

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

}  // namespace osteo::volmesh
