#include "surface/HalfEdgeMesh.h"

namespace osteo::surface {

bool toHalfEdge(const Surface& s, HalfEdgeMesh& m) {
  m.clear();
  std::vector<HalfEdgeMesh::VertexHandle> v;
  v.reserve(s.points.size());
  for (const auto& p : s.points) v.push_back(m.add_vertex({p[0], p[1], p[2]}));
  for (const auto& t : s.triangles)
    if (!m.add_face(v[t[0]], v[t[1]], v[t[2]]).is_valid()) return false;
  return true;
}

Surface fromHalfEdge(HalfEdgeMesh& m) {
  m.garbage_collection();
  Surface s;
  s.points.reserve(m.n_vertices());
  for (auto vh : m.vertices()) {
    const auto& p = m.point(vh);
    s.points.push_back({p[0], p[1], p[2]});
  }
  s.triangles.reserve(m.n_faces());
  for (auto fh : m.faces()) {
    Triangle t{};
    int i = 0;
    for (auto vh : m.fv_range(fh)) t[i++] = vh.idx();
    s.triangles.push_back(t);
  }
  return s;
}

}  // namespace osteo::surface
