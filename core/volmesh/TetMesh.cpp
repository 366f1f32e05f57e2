#include "volmesh/TetMesh.h"

#include <algorithm>
#include <map>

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
  const Vec3 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]], &d = m.points[t[3]];
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]},
      w{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])) / 6.0;
}

}  // namespace osteo::volmesh
