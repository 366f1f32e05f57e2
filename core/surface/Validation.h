#pragma once
// Checks a surface must pass before TetGen: closed, 2-manifold, consistently oriented outwards, no
// self-intersections, no degenerate or duplicate triangles, one component.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "surface/Surface.h"

namespace osteo::surface {

struct ValidationReport {
  int64_t triangles = 0, nodes = 0;
  int64_t boundaryEdges = 0;         // used by one triangle: holes
  int64_t nonManifoldEdges = 0;      // used by more than two
  int64_t nonManifoldVertices = 0;   // more than one fan of triangles
  int64_t inconsistentEdges = 0;     // two triangles traversing the edge the same way
  int64_t degenerateTriangles = 0;   // repeated node or zero area
  int64_t duplicateTriangles = 0;
  int64_t selfIntersections = 0;     // pairs of triangles that meet beyond their common nodes (exact, as tetgen -d)
  int components = 0;
  int pieces = 1;                    // the components it should have (a bone the scan's edge cut in two: 2)
  double volumeMm3 = 0;              // signed: positive = facing outwards

  bool closed() const { return boundaryEdges == 0; }
  bool manifold() const { return nonManifoldEdges == 0 && nonManifoldVertices == 0; }
  bool oriented() const { return inconsistentEdges == 0 && volumeMm3 > 0; }
  bool watertight() const {
    return closed() && manifold() && oriented() && degenerateTriangles == 0 && duplicateTriangles == 0 &&
           selfIntersections == 0 && components == pieces;
  }
  std::string problems() const;  // "" when watertight
};

ValidationReport validateSurface(const Surface& s, int pieces = 1);
nlohmann::json toJson(const ValidationReport& r);

// The triangles that make a surface fail validation, sorted, each once: on a hole's edge, a
// non-manifold edge or vertex, an inconsistently oriented edge; degenerate, duplicate and
// self-intersecting ones; and those of every component but the largest. What the workstation
// highlights on a surface that failed.
std::vector<int32_t> offendingTriangles(const Surface& s);

// Pairs of triangles that meet other than at their common nodes or edge (exact predicates; see
// TriangleIntersection.h), found through a uniform grid.
std::vector<std::pair<int32_t, int32_t>> intersectingTriangles(const Surface& s);

}  // namespace osteo::surface
