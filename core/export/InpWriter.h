#pragma once
// Abaqus / CalculiX input deck: nodes, C3D4 (or C3D10) elements, element and node sets per bone, the
// outer surface, materials and sections, and a static step: nodes on one side of a plane fixed, a
// force spread over the nodes beyond another plane. Units: mm, N, MPa.
#include <string>
#include <vector>

#include "base/Result.h"
#include "export/Materials.h"
#include "export/Provenance.h"
#include "base/Params.h"
#include "segmentation/LabelTable.h"
#include "volmesh/TetMesh.h"

namespace osteo::exporter {

struct LoadParams {
  static constexpr const char* kStage = "load";
  static constexpr int kVersion = 1;
  // Planes A x + B y + C z + D = 0 (mm). Fixed: nodes with value <= 0; loaded: nodes with value >= 0.
  // All zero = automatic: fixed the lowest 5% of the length along z, loaded the highest 5%.
  std::array<double, 4> fixedPlane{0, 0, 0, 0};
  std::array<double, 4> loadPlane{0, 0, 0, 0};
  std::array<double, 3> forceN{0, 0, -1000};  // total force, shared equally by the loaded nodes
  bool quadratic = false;                     // C3D10 instead of C3D4
  template <class V>
  void visit(V& v) {
    v("fixed_plane", fixedPlane, kAny, "A,B,C,D: nodes with Ax+By+Cz+D <= 0 are fixed (0,0,0,0 = auto)");
    v("load_plane", loadPlane, kAny, "A,B,C,D: nodes with Ax+By+Cz+D >= 0 carry the force (0,0,0,0 = auto)");
    v("force_n", forceN, kAny, "Total force vector in N");
    v("quadratic", quadratic, kAny, "Write C3D10 elements (midside nodes) instead of C3D4");
  }
};

struct InpSummary {
  int64_t fixedNodes = 0, loadedNodes = 0, materials = 0, elements = 0, nodes = 0;
};

Result<InpSummary> writeInp(const volmesh::TetMesh& m, const segmentation::LabelTable& labels,
                            const MaterialAssignment& materials, const LoadParams& load, const std::string& path,
                            const Provenance& prov);

}  // namespace osteo::exporter
