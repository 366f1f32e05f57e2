#pragma once
// Volume-mesh files: Gmsh .msh (ASCII 4.1 or 2.2, one physical volume per bone) and VTK .vtu (ASCII,
// with rho and the material id as cell data). Both carry the provenance as comments.
#include <string>
#include <vector>

#include "base/Result.h"
#include "export/Provenance.h"
#include "segmentation/LabelTable.h"
#include "volmesh/TetMesh.h"

namespace osteo::exporter {

Status writeMsh(const volmesh::TetMesh& m, const segmentation::LabelTable& labels, const std::string& path,
                bool version41, const Provenance& p);

Status writeVtu(const volmesh::TetMesh& m, const std::vector<double>& rho, const std::vector<int32_t>& material,
                const std::string& path, const Provenance& p);

}  // namespace osteo::exporter
