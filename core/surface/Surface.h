#pragma once
// A triangle surface in world millimetres: shared nodes and triangles indexing them.
#include <array>
#include <cstdint>
#include <vector>

#include "base/Geometry.h"

namespace osteo::surface {

using Triangle = std::array<int32_t, 3>;

struct Surface {
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  bool empty() const { return triangles.empty(); }
};

// The figures of reference Table 9.8: elements, nodes and the memory of the mesh as VTK holds it
// (float32 x, y, z per node and a 4-id cell record per triangle: 12 bytes a node + 16 a triangle).
struct SurfaceStats {
  int64_t elements = 0, nodes = 0;
  double memoryMb = 0;
};
SurfaceStats statsOf(const Surface& s);

double signedVolume(const Surface& s);  // mm^3; positive when the triangles face outwards
double area(const Surface& s);
double boundingDiagonal(const Surface& s);
Vec3 triangleNormal(const Surface& s, const Triangle& t);  // not normalised: length = 2 x area
std::vector<Vec3> nodeNormals(const Surface& s);           // unit, area-weighted over each node's triangles

}  // namespace osteo::surface
