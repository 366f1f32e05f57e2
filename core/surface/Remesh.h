#pragma once
// Isotropic remeshing before TetGen (Botsch & Kobbelt 2004) on OpenMesh's half-edge mesh: split
// edges longer than 4/3 of the target, collapse those shorter than 4/5 of it, flip edges towards
// valence 6, relax the nodes tangentially, and project them back onto the input surface. The target
// edge is the tet size L, finer where the bone is curved (chord error below `approximation`) or
// thin (no longer than the wall thickness, measured along the inward normal), never below
// min_edge; it grades by at most `gradation` mm per mm. TetGen (switch Y) keeps these triangles as
// the boundary of its tetrahedra, so their shape bounds the tetrahedra's. Last, walls and gaps
// thinner than min_gap are opened to it (surface/Separation.h).
#include "base/Result.h"
#include "base/TaskContext.h"
#include "base/Params.h"
#include "surface/Surface.h"

namespace osteo::surface {

struct RemeshParams {
  static constexpr const char* kStage = "remesh";
  static constexpr int kVersion = 1;
  bool enabled = true;
  double edgeMm = 0;           // target edge; 0 = the TetGen size L when known, else 3 voxels
  double minEdge = 1.0;        // voxels: the finest edge near thin walls and sharp bends
  double approximation = 0.1;  // voxels: largest chord distance to the input on curved parts
  double gradation = 0.5;      // how fast the edge length may grow, mm per mm
  double minGap = 0.4;         // voxels: thinnest wall and narrowest gap left for TetGen (0 = as they are)
  int iterations = 6;
  template <class V>
  void visit(V& v) {
    v("remesh", enabled, kAny, "Isotropic remeshing before TetGen");
    v("remesh_edge_mm", edgeMm, Range{0, 1000}, "Target edge in mm (0 = the TetGen size)");
    v("remesh_min_edge", minEdge, Range{0.05, 100}, "Finest edge on thin or curved parts, in voxels");
    v("remesh_approximation", approximation, Range{0.001, 10}, "Largest chord error, in voxels");
    v("remesh_gradation", gradation, Range{0.05, 10}, "Edge length growth, mm per mm");
    v("remesh_min_gap", minGap, Range{0, 2}, "Thinnest wall or gap kept, in voxels (0 = off)");
    v("remesh_iterations", iterations, Range{1, 100}, "Split/collapse/flip/relax rounds");
  }
};

struct RemeshReport {
  double targetMm = 0, minTargetMm = 0;  // the largest and smallest target edge used
  double minEdgeMm = 0, meanEdgeMm = 0, maxEdgeMm = 0;
  double minAngleDeg = 0;                // smallest triangle angle of the result
  bool fellBack = false;                 // the remeshed surface crossed itself: the input was kept
  int64_t crossingPairs = 0;             // the remeshed surface's crossing triangle pairs (fellBack when any)
  int64_t separatedNodes = 0;            // nodes moved apart where walls or gaps were thinner than min_gap
};

// voxelMm: the label map's smallest spacing; edgeMm: the target when p.edgeMm is 0 (the tet size).
Result<Surface> remesh(const Surface& in, const RemeshParams& p, double voxelMm, double edgeMm, const TaskContext& ctx,
                       RemeshReport* report = nullptr);

}  // namespace osteo::surface
