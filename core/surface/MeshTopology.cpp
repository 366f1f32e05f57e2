#include "surface/MeshTopology.h"

#include <algorithm>
#include <numeric>

#include "base/UnionFind.h"
#include "base/VecMath.h"

namespace osteo::surface {

std::unordered_map<uint64_t, EdgeUse> edgeUses(const Surface& s) {
  std::unordered_map<uint64_t, EdgeUse> edges;
  edges.reserve(s.triangles.size() * 2);
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t) {
    const Triangle& tr = s.triangles[t];
    for (int e = 0; e < 3; ++e) {
      const int32_t a = tr[e], b = tr[(e + 1) % 3];
      EdgeUse& u = edges[edgeKey(a, b)];
      ++u.count;
      u.balance += a < b ? 1 : -1;
      if (u.first < 0) u.first = t;
      else if (u.second < 0) u.second = t;
    }
  }
  return edges;
}

std::vector<std::vector<int32_t>> vertexTriangles(const Surface& s) {
  std::vector<std::vector<int32_t>> vt(s.points.size());
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t)
    for (int32_t v : s.triangles[t]) vt[v].push_back(t);
  return vt;
}

int connectedTriangleComponents(const Surface& s, const std::unordered_map<uint64_t, EdgeUse>& edges,
                                std::vector<int32_t>& component) {
  std::vector<int32_t> parent(s.triangles.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [key, use] : edges)
    if (use.count == 2) parent[findRoot(parent, use.first)] = findRoot(parent, use.second);
  component.assign(s.triangles.size(), -1);
  std::unordered_map<int32_t, int32_t> ids;
  for (int32_t t = 0; t < int32_t(s.triangles.size()); ++t) {
    const int32_t r = findRoot(parent, t);
    auto it = ids.try_emplace(r, int32_t(ids.size())).first;
    component[t] = it->second;
  }
  return int(ids.size());
}

std::vector<std::pair<int32_t, std::vector<std::vector<int32_t>>>> nonManifoldVertices(const Surface& s) {
  std::vector<std::pair<int32_t, std::vector<std::vector<int32_t>>>> out;
  const auto vt = vertexTriangles(s);
  for (int32_t v = 0; v < int32_t(vt.size()); ++v) {
    const auto& tris = vt[v];
    if (tris.size() < 2) continue;
    // Union the triangles around v that share an edge through v.
    std::vector<int32_t> parent(tris.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto otherVertices = [&](int32_t t) {
      std::array<int32_t, 2> o{};
      int n = 0;
      for (int32_t x : s.triangles[t])
        if (x != v && n < 2) o[n++] = x;
      return o;
    };
    for (size_t a = 0; a < tris.size(); ++a)
      for (size_t b = a + 1; b < tris.size(); ++b) {
        const auto oa = otherVertices(tris[a]), ob = otherVertices(tris[b]);
        if (oa[0] == ob[0] || oa[0] == ob[1] || oa[1] == ob[0] || oa[1] == ob[1])
          parent[findRoot(parent, int32_t(a))] = findRoot(parent, int32_t(b));
      }
    std::unordered_map<int32_t, std::vector<int32_t>> fans;
    for (size_t a = 0; a < tris.size(); ++a) fans[findRoot(parent, int32_t(a))].push_back(tris[a]);
    if (fans.size() > 1) {
      std::vector<std::vector<int32_t>> list;
      for (auto& [r, f] : fans) list.push_back(std::move(f));
      out.emplace_back(v, std::move(list));
    }
  }
  return out;
}

std::vector<double> componentVolumes6(const Surface& s, const std::vector<int32_t>& component, int components) {
  std::vector<double> volume(size_t(components), 0);
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& x = s.triangles[t];
    volume[size_t(component[t])] += dot(s.points[size_t(x[0])], cross(s.points[size_t(x[1])], s.points[size_t(x[2])]));
  }
  return volume;
}

namespace {

// Which components keepPieces keeps, and its figures.
struct PieceChoice {
  std::vector<int32_t> component;  // per triangle
  std::vector<uint8_t> keep;       // per component
  int components = 0;
  KeptPieces kept;
};

PieceChoice choosePieces(const Surface& s, double minVolume) {
  PieceChoice c;
  c.components = connectedTriangleComponents(s, edgeUses(s), c.component);
  const int n = c.components;
  std::vector<int64_t> size(size_t(n), 0);
  for (int32_t t : c.component) ++size[size_t(t)];
  const std::vector<double> volume = componentVolumes6(s, c.component, n);
  const auto best = int32_t(std::max_element(size.begin(), size.end()) - size.begin());
  c.keep.assign(size_t(n), 0);
  KeptPieces& k = c.kept;
  for (int p = 0; p < n; ++p) {
    c.keep[size_t(p)] = p == best || volume[size_t(p)] / 6 >= minVolume;
    k.pieces += c.keep[size_t(p)];
    if (c.keep[size_t(p)]) k.keptVolume += volume[size_t(p)] / 6;
    else k.removedTriangles += size[size_t(p)];
    if (p == best || volume[size_t(p)] >= 0) k.piecesVolume += volume[size_t(p)] / 6;
  }
  return c;
}

}  // namespace

KeptPieces countPieces(const Surface& s, double minVolume) { return choosePieces(s, minVolume).kept; }

Surface keepPieces(const Surface& s, double minVolume, KeptPieces* kept) {
  const PieceChoice c = choosePieces(s, minVolume);
  if (kept) *kept = c.kept;
  if (c.components <= 1) return s;
  Surface out;
  std::vector<int32_t> remap(s.points.size(), -1);
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    if (!c.keep[size_t(c.component[t])]) continue;
    Triangle x = s.triangles[t];
    for (auto& v : x) {
      if (remap[size_t(v)] < 0) {
        remap[size_t(v)] = int32_t(out.points.size());
        out.points.push_back(s.points[size_t(v)]);
      }
      v = remap[size_t(v)];
    }
    out.triangles.push_back(x);
  }
  return out;
}

std::vector<std::vector<int32_t>> nodeNeighbours(const Surface& s) {
  std::vector<std::vector<int32_t>> n(s.points.size());
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) {
      n[size_t(t[e])].push_back(t[(e + 1) % 3]);
      n[size_t(t[(e + 1) % 3])].push_back(t[e]);
    }
  for (auto& l : n) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  return n;
}

}  // namespace osteo::surface
