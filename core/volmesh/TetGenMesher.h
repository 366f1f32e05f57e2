#pragma once
// Constrained Delaunay tetrahedralisation of a closed surface with TetGen (libtet), keeping the
// boundary triangles (switch Y), with a size and a quality bound:
//   tetgen -pYq<radiusEdge>/<minDihedral>a<V>,  V = L^3 / (6 sqrt 2), the volume of a regular
//   tetrahedron of edge L (the characteristic length).
// TetGen has no progress or cancel hooks and may run long: tetrahedralizeInChild runs it in a child
// process (osteomesh-tetgen) so that cancel is a kill, with a time cap, and refuses a
// size that would make more elements than the cap before it starts. Input and output pass through
// anonymous memory files (memfd), so nothing is left on disk whatever happens to either process,
// and the child dies with its parent.
#include <string>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "base/Params.h"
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
  double maxSeconds = 600;    // TetGen is killed after this long
  double maxElements = 2e7;   // a size whose volume bound alone gives more elements is refused
  ImproveParams improve;      // sliver removal after TetGen (in this process)
  template <class V>
  void visit(V& v) {
    v("size_mm", sizeMm, Range{0, 1000}, "Characteristic element edge length L in mm (0 = none)");
    v("radius_edge", radiusEdge, Range{1.0, 10}, "Radius-edge ratio bound");
    v("min_dihedral", minDihedral, Range{0, 30}, "Minimum dihedral angle bound in degrees");
    v("max_seconds", maxSeconds, Range{0.1, 1e6}, "TetGen is stopped after this many seconds");
    v("max_elements", maxElements, Range{1, 1e10}, "Largest number of elements a size may ask for");
    improve.visit(v);
  }
};

std::string tetgenSwitches(const TetParams& p);

// Refuses a size whose volume bound alone gives more than max_elements elements for this volume,
// before any work: a size typed a thousand times too small must not run for hours.
Status checkElementCount(const TetParams& p, double volumeMm3);

// In this process. TetGen's failures (it throws int) become errors.
Result<TetMesh> tetrahedralize(const surface::Surface& s, const TetParams& p);

// The worker program osteomesh-tetgen in the folder of `program` (the CLI or the workstation, which
// are installed beside it), or on the PATH when `program` names no folder.
std::string tetgenWorkerBeside(const std::string& program);

// In a child process running `osteomesh-tetgen IN OUT PARENT_PID` (tetgenWorkerBeside(program));
// polls ctx and kills the child on cancel or past the time cap.
Result<TetMesh> tetrahedralizeInChild(const surface::Surface& s, const TetParams& p, const std::string& program,
                                      const TaskContext& ctx);

// The worker's side: reads IN (surface + params), writes OUT (a tag, then the mesh or the error);
// returns the exit status. With parentPid > 0 it dies when that process does.
int tetgenWorkerMain(const std::string& in, const std::string& out, long parentPid = 0);

}  // namespace osteo::volmesh
