#pragma once
// Constrained Delaunay tetrahedralisation of a closed surface with TetGen (libtet), keeping the
// boundary triangles (switch Y), with a size and a quality bound:
//   tetgen -pYq<radiusEdge>/<minDihedral>a<V>,  V = L^3 / (6 sqrt 2), the volume of a regular
//   tetrahedron of edge L (the characteristic length).
// TetGen has no progress or cancel hooks and may run long: tetrahedralizeInChild runs it in a child
// process (osteomesh-cli tetgen-worker) so that cancel is a kill.
#include <string>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "pipeline/Params.h"
#include "surface/Surface.h"
#include "volmesh/TetImprove.h"
#include "volmesh/TetMesh.h"

namespace osteo::volmesh {

struct TetParams {
  static constexpr const char* kStage = "tetgen";
  static constexpr int kVersion = 1;
  double sizeMm = 3.0;        // characteristic length L (0 = no size bound)
  double radiusEdge = 1.4;    // radius-edge ratio bound (TetGen q)
  double minDihedral = 10.0;  // minimum dihedral angle bound, degrees
  ImproveParams improve;      // sliver removal after TetGen (in this process)
  template <class V>
  void visit(V& v) {
    v("size_mm", sizeMm, pipeline::Range{0, 1000}, "Characteristic element edge length L in mm (0 = none)");
    v("radius_edge", radiusEdge, pipeline::Range{1.0, 10}, "Radius-edge ratio bound");
    v("min_dihedral", minDihedral, pipeline::Range{0, 30}, "Minimum dihedral angle bound in degrees");
    improve.visit(v);
  }
};

std::string tetgenSwitches(const TetParams& p);

// In this process. TetGen's failures (it throws int) become errors.
Result<TetMesh> tetrahedralize(const surface::Surface& s, const TetParams& p);

// In a child process running `workerExe tetgen-worker IN OUT`; polls ctx and kills the child on cancel.
Result<TetMesh> tetrahedralizeInChild(const surface::Surface& s, const TetParams& p, const std::string& workerExe,
                                      const TaskContext& ctx);

// The child's side: reads IN (surface + params), writes OUT (mesh) or OUT.err; returns the exit status.
int tetgenWorkerMain(const std::string& in, const std::string& out);

}  // namespace osteo::volmesh
