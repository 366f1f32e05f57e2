#include "volmesh/TetMesh.h"

#include <algorithm>

#include "base/VecMath.h"

namespace osteo::volmesh {

std::vector<BoundaryFace> boundaryFaces(const TetMesh& m, const std::vector<int32_t>* elements) {
  // Every face keyed by its sorted nodes; after a sort, a face met once is on the boundary. A sort
  // rather than a map: a 200k-element selection takes tens of milliseconds, not hundreds.
  struct Face {
    std::array<int32_t, 3> key;
    int32_t tet;
    int face;
  };
  std::vector<Face> all;
  const size_t n = elements ? elements->size() : m.tets.size();
  all.reserve(4 * n);
  for (size_t e = 0; e < n; ++e) {
    const int32_t t = elements ? (*elements)[e] : int32_t(e);
    for (int f = 0; f < 4; ++f) {
      std::array<int32_t, 3> key;
      int k = 0;
      for (int v = 0; v < 4; ++v)
        if (v != f) key[k++] = m.tets[size_t(t)][size_t(v)];
      std::sort(key.begin(), key.end());
      all.push_back({key, t, f});
    }
  }
  std::sort(all.begin(), all.end(), [](const Face& a, const Face& b) { return a.key < b.key; });
  std::vector<BoundaryFace> out;
  for (size_t i = 0; i < all.size();) {
    size_t j = i + 1;
    while (j < all.size() && all[j].key == all[i].key) ++j;
    if (j - i == 1) out.push_back({all[i].tet, all[i].face});
    i = j;
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.tet != b.tet ? a.tet < b.tet : a.face < b.face; });
  return out;
}

double tetVolume(const TetMesh& m, const Tet& t) {
  return tetVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
}

double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(sub(b, a), cross(sub(c, a), sub(d, a))) / 6.0;
}

}  // namespace osteo::volmesh
