#include "export/InpWriter.h"

#include <algorithm>
#include <fstream>
#include <limits>
#include <map>
#include <numeric>
#include <set>

#include "base/AtomicFile.h"
#include "base/UnionFind.h"

namespace osteo::exporter {
namespace {

double planeValue(const std::array<double, 4>& p, const Vec3& x) { return p[0] * x[0] + p[1] * x[1] + p[2] * x[2] + p[3]; }
bool unset(const std::array<double, 4>& p) { return p[0] == 0 && p[1] == 0 && p[2] == 0; }

// Abaqus C3D4 face numbers by the local node opposite the face: S1 = 1-2-3, S2 = 1-4-2, S3 = 2-4-3, S4 = 3-4-1.
constexpr int kFaceOpposite[4] = {3, 4, 2, 1};

void writeIdList(std::ofstream& out, const std::vector<int64_t>& ids) {
  for (size_t i = 0; i < ids.size(); ++i) out << ids[i] << ((i % 16 == 15 || i + 1 == ids.size()) ? "\n" : ", ");
}

std::string setName(const segmentation::LabelTable& labels, int32_t region) {
  auto l = labels.find(uint8_t(region));
  std::string n = l ? l->name : "region" + std::to_string(region);
  for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? char(std::toupper(c)) : '_';
  return n;
}

}  // namespace

Result<InpSummary> writeInp(const volmesh::TetMesh& m, const segmentation::LabelTable& labels,
                            const MaterialAssignment& materials, const LoadParams& load, const std::string& path,
                            const Provenance& prov) {
  if (m.empty()) return badInput("the volume mesh is empty");
  std::array<double, 4> fixed = load.fixedPlane, loaded = load.loadPlane;
  // Automatic planes are per connected part (a body; each piece of a bone the scan's edge cut in
  // two): each is fixed at its own lowest 5% along z and loaded at its highest 5%, so that no part
  // of the deck floats free.
  std::vector<int32_t> part(m.points.size());
  std::iota(part.begin(), part.end(), 0);
  auto root = [&](int32_t a) { return findRoot(part, a); };
  for (const auto& t : m.tets)
    for (int c = 1; c < 4; ++c) part[size_t(root(t[c]))] = root(t[0]);
  std::map<int32_t, std::pair<double, double>> zRange;
  for (size_t i = 0; i < m.points.size(); ++i) {
    auto [it, added] = zRange.try_emplace(root(int32_t(i)), m.points[i][2], m.points[i][2]);
    it->second.first = std::min(it->second.first, m.points[i][2]);
    it->second.second = std::max(it->second.second, m.points[i][2]);
  }
  std::vector<int64_t> fixedNodes, loadedNodes;
  for (size_t i = 0; i < m.points.size(); ++i) {
    const auto [zmin, zmax] = zRange[root(int32_t(i))];
    const double band = 0.05 * (zmax - zmin), z = m.points[i][2];
    const bool isFixed = unset(fixed) ? z <= zmin + band : planeValue(fixed, m.points[i]) <= 0;
    const bool isLoaded = unset(loaded) ? z >= zmax - band : planeValue(loaded, m.points[i]) >= 0;
    if (isFixed) fixedNodes.push_back(int64_t(i) + 1);
    else if (isLoaded) loadedNodes.push_back(int64_t(i) + 1);
  }
  if (fixedNodes.empty()) return badInput("no mesh node lies on the fixed side of the fixed plane");
  if (loadedNodes.empty()) return badInput("no mesh node lies beyond the load plane");

  // Midside nodes for C3D10, numbered after the corner nodes, shared between elements.
  std::vector<Vec3> points = m.points;
  std::map<std::pair<int32_t, int32_t>, int64_t> midside;
  auto mid = [&](int32_t a, int32_t b) {
    const auto key = std::minmax(a, b);
    auto [it, added] = midside.try_emplace(key, int64_t(points.size()) + 1);
    if (added)
      points.push_back({(m.points[a][0] + m.points[b][0]) / 2, (m.points[a][1] + m.points[b][1]) / 2,
                        (m.points[a][2] + m.points[b][2]) / 2});
    return it->second;
  };
  std::vector<std::vector<int64_t>> conn(m.tets.size());
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& n = m.tets[t];
    conn[t] = {n[0] + 1, n[1] + 1, n[2] + 1, n[3] + 1};
    if (load.quadratic)  // Abaqus C3D10 order: 1-2, 2-3, 3-1, 1-4, 2-4, 3-4
      for (auto [a, b] : {std::pair{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}) conn[t].push_back(mid(n[a], n[b]));
  }
  InpSummary sum;
  sum.fixedNodes = int64_t(fixedNodes.size());
  sum.loadedNodes = int64_t(loadedNodes.size());
  sum.materials = int64_t(materials.youngMpa.size());
  sum.elements = int64_t(m.tets.size());
  sum.nodes = int64_t(points.size());
  const auto faces = volmesh::boundaryFaces(m);
  Status st = writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out.precision(10);
    out << "*HEADING\nOsteoMesh finite element model (units mm, N, MPa)\n" << provenanceComment(prov, "** ");
    out << "*NODE, NSET=NALL\n";
    for (size_t i = 0; i < points.size(); ++i)
      out << i + 1 << ", " << points[i][0] << ", " << points[i][1] << ", " << points[i][2] << "\n";
    out << "*ELEMENT, TYPE=" << (load.quadratic ? "C3D10" : "C3D4") << ", ELSET=EALL\n";
    for (size_t t = 0; t < conn.size(); ++t) {
      out << t + 1;
      for (int64_t n : conn[t]) out << ", " << n;
      out << "\n";
    }
    // Element and node sets per bone (region).
    std::map<int32_t, std::vector<int64_t>> byRegion;
    std::map<int32_t, std::set<int64_t>> nodesByRegion;
    for (size_t t = 0; t < m.tets.size(); ++t) {
      byRegion[m.region[t]].push_back(int64_t(t) + 1);
      for (int64_t n : conn[t]) nodesByRegion[m.region[t]].insert(n);
    }
    for (const auto& [region, elems] : byRegion) {
      out << "*ELSET, ELSET=" << setName(labels, region) << "\n";
      writeIdList(out, elems);
      out << "*NSET, NSET=N" << setName(labels, region) << "\n";
      writeIdList(out, std::vector<int64_t>(nodesByRegion[region].begin(), nodesByRegion[region].end()));
    }
    // The outer surface: element sets per face number, then the element-based surface.
    std::map<int, std::vector<int64_t>> byFace;
    for (const auto& f : faces) byFace[kFaceOpposite[f.face]].push_back(int64_t(f.tet) + 1);
    for (const auto& [face, elems] : byFace) {
      out << "*ELSET, ELSET=OUTER_S" << face << "\n";
      writeIdList(out, elems);
    }
    out << "*SURFACE, NAME=OUTER, TYPE=ELEMENT\n";
    for (const auto& [face, elems] : byFace) out << "OUTER_S" << face << ", S" << face << "\n";
    // Materials and sections.
    std::vector<std::vector<int64_t>> byMaterial(materials.youngMpa.size());
    for (size_t t = 0; t < m.tets.size(); ++t) byMaterial[materials.material[t]].push_back(int64_t(t) + 1);
    for (size_t k = 0; k < materials.youngMpa.size(); ++k) {
      out << "*ELSET, ELSET=MAT" << k + 1 << "\n";
      writeIdList(out, byMaterial[k]);
      out << "*MATERIAL, NAME=BONE" << k + 1 << "\n*ELASTIC\n" << materials.youngMpa[k] << ", " << materials.poisson << "\n";
      out << "*SOLID SECTION, ELSET=MAT" << k + 1 << ", MATERIAL=BONE" << k + 1 << "\n\n";
    }
    out << "*NSET, NSET=NFIXED\n";
    writeIdList(out, fixedNodes);
    out << "*NSET, NSET=NLOAD\n";
    writeIdList(out, loadedNodes);
    auto plane = [](const std::array<double, 4>& p) {
      return unset(p) ? std::string("automatic (5% of each connected part along z)")
                      : std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ", " +
                            std::to_string(p[3]);
    };
    out << "** A static test step: fixed plane " << plane(fixed) << "; load plane " << plane(loaded) << "\n";
    out << "*STEP\n*STATIC\n*BOUNDARY\nNFIXED, 1, 3, 0.\n*CLOAD\n";
    const double share = 1.0 / double(loadedNodes.size());
    for (int dof = 0; dof < 3; ++dof)
      if (load.forceN[dof] != 0) out << "NLOAD, " << dof + 1 << ", " << load.forceN[dof] * share << "\n";
    out << "*NODE FILE\nU\n*EL FILE\nS\n*NODE PRINT, NSET=NLOAD\nU\n*END STEP\n";
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
  if (!st) return st.error();
  return sum;
}

}  // namespace osteo::exporter
