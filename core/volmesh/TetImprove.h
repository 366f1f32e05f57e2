#pragma once
// Sliver removal after TetGen: TetGen's q bounds the radius-edge ratio, not the dihedral angles,
// so slivers (four nearly coplanar nodes) survive it. This pass raises the worst elements'
// quality Q = min(min dihedral / its goal, rho / its goal), the two FE-ready criteria on one scale, by
//   - moving nodes: interior nodes anywhere, boundary nodes only along a smooth part of the surface
//     and projected back onto it (so boundary faces stay on the surface), each move kept only if
//     the worst element around the node gets better and none inverts;
//   - flips that change no boundary face: 2-3 (a face into an edge), and edge removal, which
//     replaces the 3..7 elements around an interior edge by the best triangulation of their ring
//     (3-2 and 4-4 flips are its smallest cases), kept only if the worst element gets better;
//   - exudation at the boundary: a flat element with two boundary faces is removed, so the surface
//     moves by its thickness, allowed up to tan(flat_angle) x its longest edge;
//   - for an element still below the FE-ready bounds after all that, an edge collapse: one of its
//     nodes onto another, the surface kept manifold and turned by at most three flat angles.
// Until every element passes the goal or a round improves nothing, or the time cap is reached.
#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "base/Params.h"
#include "volmesh/Quality.h"
#include "volmesh/TetMesh.h"

namespace osteo::volmesh {

struct ImproveParams {
  static constexpr const char* kStage = "improve";
  static constexpr int kVersion = 1;
  bool enabled = true;
  double goalDihedral = 15;   // degrees: elements below are worked on (FE-ready needs 10)
  double goalRho = 0.45;      // elements below are worked on (FE-ready needs 0.15; TetGen q1.2 gives ~0.4)
  double flatAngle = 10;      // degrees: how far a boundary move may turn a face; exudation depth
  int rounds = 12;
  double maxSeconds = 60;     // time cap
  template <class V>
  void visit(V& v) {
    v("improve", enabled, kAny, "Sliver removal after TetGen");
    v("improve_dihedral", goalDihedral, Range{0, 60}, "Minimum dihedral angle aimed at, degrees");
    v("improve_rho", goalRho, Range{0, 1}, "Minimum rho (min edge / max edge) aimed at");
    v("improve_flat_angle", flatAngle, Range{0, 45},
      "Largest turn of a boundary face by a node move (three times it by an edge collapse), and exudation depth as an "
      "angle, degrees");
    v("improve_rounds", rounds, Range{0, 1000}, "Rounds over the bad elements");
    v("improve_max_seconds", maxSeconds, Range{0.1, 1e5}, "Time cap in seconds");
  }
};

struct ImproveReport {
  QualitySummary before, after;
  int64_t nodeMoves = 0, boundaryMoves = 0, flips23 = 0, edgeRemovals = 0, exuded = 0, collapsed = 0;
  int rounds = 0;
  double seconds = 0;
};
nlohmann::json toJson(const ImproveReport& r);

// Works on m in place; every element keeps its region. Cancel is honoured between rounds.
Status improveMesh(TetMesh& m, const ImproveParams& p, const TaskContext& ctx, ImproveReport& report);

}  // namespace osteo::volmesh
