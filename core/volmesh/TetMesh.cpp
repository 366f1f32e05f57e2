#include "volmesh/TetMesh.h"

#include <algorithm>
#include <map>

#include "base/VecMath.h"

namespace osteo::volmesh {

std::vector<BoundaryFace> boundaryFaces(const TetMesh& m) {
  std::map<std::array<int32_t, 3>, std::pair<int, BoundaryFace>> faces;
  for (int32_t t = 0; t < int32_t(m.tets.size()); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<int32_t, 3> key;
      int n = 0;
      for (int v = 0; v < 4; ++v)
        if (v != f) key[n++] = m.tets[t][v];
      std::sort(key.begin(), key.end());
      auto [it, added] = faces.try_emplace(key, 0, BoundaryFace{t, f});
      ++it->second.first;
    }
  std::vector<BoundaryFace> out;
  for (const auto& [key, use] : faces)
    if (use.first == 1) out.push_back(use.second);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.tet != b.tet ? a.tet < b.tet : a.face < b.face; });
  return out;
}

double tetVolume(const TetMesh& m, const Tet& t) {
  const Vec3& a = m.points[t[0]];
  return dot(sub(m.points[t[1]], a), cross(sub(m.points[t[2]], a), sub(m.points[t[3]], a))) / 6.0;
}

}  // namespace osteo::volmesh
