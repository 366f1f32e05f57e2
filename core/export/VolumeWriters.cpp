#include "export/VolumeWriters.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>

#include "base/AtomicFile.h"

namespace osteo::exporter {
namespace {

std::string labelName(const segmentation::LabelTable& labels, int32_t region) {
  auto l = labels.find(uint8_t(region));
  return l ? l->name : "region" + std::to_string(region);
}

// Gmsh skips sections it does not know, so the provenance goes in a $Comments section.
void writeComments(std::ofstream& out, const Provenance& p) {
  out << "$Comments\n" << provenanceComment(p, "") << "$EndComments\n";
}

std::map<int32_t, std::vector<int64_t>> elementsByRegion(const volmesh::TetMesh& m) {
  std::map<int32_t, std::vector<int64_t>> by;
  for (size_t t = 0; t < m.tets.size(); ++t) by[std::max(m.region[t], 1)].push_back(int64_t(t));
  return by;
}

}  // namespace

Status writeMsh(const volmesh::TetMesh& m, const segmentation::LabelTable& labels, const std::string& path,
                bool version41, const Provenance& p) {
  if (m.empty()) return badInput("the volume mesh is empty");
  const auto regions = elementsByRegion(m);
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out.precision(12);
    out << "$MeshFormat\n" << (version41 ? "4.1" : "2.2") << " 0 8\n$EndMeshFormat\n";
    writeComments(out, p);
    out << "$PhysicalNames\n" << regions.size() << "\n";
    for (const auto& [r, e] : regions) out << "3 " << r << " \"" << labelName(labels, r) << "\"\n";
    out << "$EndPhysicalNames\n";
    const size_t nn = m.points.size(), ne = m.tets.size();
    if (!version41) {
      out << "$Nodes\n" << nn << "\n";
      for (size_t i = 0; i < nn; ++i) out << i + 1 << ' ' << m.points[i][0] << ' ' << m.points[i][1] << ' ' << m.points[i][2] << "\n";
      out << "$EndNodes\n$Elements\n" << ne << "\n";
      int64_t id = 1;
      for (const auto& [r, elems] : regions)
        for (int64_t t : elems) {
          const auto& n = m.tets[t];
          out << id++ << " 4 2 " << r << ' ' << r << ' ' << n[0] + 1 << ' ' << n[1] + 1 << ' ' << n[2] + 1 << ' ' << n[3] + 1 << "\n";
        }
      out << "$EndElements\n";
      return out.flush() ? ok() : ioError("cannot write " + path);
    }
    // 4.1: one volume entity per region, all nodes in a block on the first entity.
    out << "$Entities\n0 0 0 " << regions.size() << "\n";
    for (const auto& [r, elems] : regions) {
      Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
      Vec3 hi{-lo[0], -lo[1], -lo[2]};
      for (int64_t t : elems)
        for (int32_t v : m.tets[t])
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], m.points[v][a]);
            hi[a] = std::max(hi[a], m.points[v][a]);
          }
      out << r << ' ' << lo[0] << ' ' << lo[1] << ' ' << lo[2] << ' ' << hi[0] << ' ' << hi[1] << ' ' << hi[2] << " 1 " << r << " 0\n";
    }
    out << "$EndEntities\n$Nodes\n1 " << nn << " 1 " << nn << "\n3 " << regions.begin()->first << " 0 " << nn << "\n";
    for (size_t i = 0; i < nn; ++i) out << i + 1 << "\n";
    for (size_t i = 0; i < nn; ++i) out << m.points[i][0] << ' ' << m.points[i][1] << ' ' << m.points[i][2] << "\n";
    out << "$EndNodes\n$Elements\n" << regions.size() << ' ' << ne << " 1 " << ne << "\n";
    int64_t id = 1;
    for (const auto& [r, elems] : regions) {
      out << "3 " << r << " 4 " << elems.size() << "\n";
      for (int64_t t : elems) {
        const auto& n = m.tets[t];
        out << id++ << ' ' << n[0] + 1 << ' ' << n[1] + 1 << ' ' << n[2] + 1 << ' ' << n[3] + 1 << "\n";
      }
    }
    out << "$EndElements\n";
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
}

Status writeVtu(const volmesh::TetMesh& m, const std::vector<double>& rho, const std::vector<int32_t>& material,
                const std::string& path, const Provenance& p) {
  if (m.empty()) return badInput("the volume mesh is empty");
  if (rho.size() != m.tets.size() || material.size() != m.tets.size())
    return Error{ErrorKind::Internal, "writeVtu: one rho and one material per element are needed"};
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out.precision(12);
    std::string comment = provenanceComment(p, "  ");
    // "--" may not appear inside an XML comment.
    for (size_t i = comment.find("--"); i != std::string::npos; i = comment.find("--")) comment.replace(i, 2, "- -");
    out << "<?xml version=\"1.0\"?>\n<!--\n" << comment << "-->\n";
    out << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
    out << "<Piece NumberOfPoints=\"" << m.points.size() << "\" NumberOfCells=\"" << m.tets.size() << "\">\n";
    out << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& v : m.points) out << v[0] << ' ' << v[1] << ' ' << v[2] << "\n";
    out << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : m.tets) out << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << t[3] << "\n";
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (size_t t = 0; t < m.tets.size(); ++t) out << 4 * (t + 1) << "\n";
    out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (size_t t = 0; t < m.tets.size(); ++t) out << "10\n";  // VTK_TETRA
    out << "</DataArray>\n</Cells>\n<CellData Scalars=\"rho\">\n<DataArray type=\"Float64\" Name=\"rho\" format=\"ascii\">\n";
    for (double r : rho) out << r << "\n";
    out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
    for (int32_t k : material) out << k + 1 << "\n";
    out << "</DataArray>\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
    for (int32_t r : m.region) out << r << "\n";
    out << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
}

}  // namespace osteo::exporter
