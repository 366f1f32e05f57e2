#pragma once
// Automatic surface repair before TetGen: weld duplicate nodes, drop degenerate and duplicate
// triangles, drop the triangles of non-manifold edges and split bow-tie vertices, orient every
// component consistently and facing outwards, keep the largest component (and pieces as large as
// asked), fill the holes (a fan around each hole's centroid), and relax self-intersections by local
// Laplacian smoothing. No node of the result may lie further than maxDisplacement x the
// bounding-box diagonal from the input surface (0: no bound); past that the repair fails and says why.
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "base/Params.h"
#include "surface/Surface.h"
#include "surface/Validation.h"

namespace osteo::surface {

struct RepairParams {
  static constexpr const char* kStage = "repair";
  static constexpr int kVersion = 1;
  double maxDisplacement = 0.01;  // fraction of the bounding-box diagonal
  int maxHoleEdges = 2000;        // larger holes are not filled (the surface is not closable)
  template <class V>
  void visit(V& v) {
    v("max_displacement", maxDisplacement, Range{0, 1}, "Largest node move, fraction of the diagonal (0 = unbounded)");
    v("max_hole_edges", maxHoleEdges, Range{3, 1e7}, "Largest hole filled, in boundary edges");
  }
};

struct RepairReport {
  ValidationReport before, after;
  // flippedTriangles: the input's triangles the result holds the other way round (not how often the
  // repair turned one: orienting a piece and facing it out may turn a triangle twice).
  int64_t weldedNodes = 0, removedDegenerate = 0, removedDuplicate = 0, removedNonManifold = 0, splitVertices = 0,
          flippedTriangles = 0, removedComponentTriangles = 0, filledHoles = 0, smoothedNodes = 0;
  double maxDisplacementMm = 0, diagonalMm = 0;  // distance of the result's nodes to the input (capped at 2x the bound)
};
nlohmann::json toJson(const RepairReport& r);

// Returns the watertight surface, or a BadInput error saying what could not be repaired. Of its
// components the largest is kept, and every other enclosing at least minPieceMm3.
Result<Surface> repairSurface(const Surface& in, const RepairParams& p, RepairReport& report,
                              double minPieceMm3 = std::numeric_limits<double>::infinity());

}  // namespace osteo::surface
