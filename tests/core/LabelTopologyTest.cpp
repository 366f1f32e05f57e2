// The label's voxels made fit for marching cubes: a tunnel a voxel wide through a plate is plugged
// while a foramen and a blind dent stay; voxels touching only along an edge or at a corner are
// bridged, or cut apart where the bridge would take another label's room; the surface recipe
// meshes the result and a version 1 recipe replays without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <set>

#include "pipeline/Recipe.h"
#include "surface/IsoSurface.h"
#include "surface/LabelTopology.h"
#include "surface/SurfaceRecipe.h"
#include "surface/Validation.h"

using namespace osteo;
using namespace osteo::surface;

namespace {

image::LabelVolume grid(Index3 dims) {
  Geometry g;
  g.dims = dims;
  g.spacing = {1, 1, 1};
  g.origin = {-3, 4, 10};
  return image::LabelVolume(g);
}

void box(image::LabelVolume& l, Index3 lo, Index3 hi, uint8_t v) {
  for (int64_t k = lo[2]; k <= hi[2]; ++k)
    for (int64_t j = lo[1]; j <= hi[1]; ++j)
      for (int64_t i = lo[0]; i <= hi[0]; ++i) l.at(i, j, k) = v;
}

// The number of connected pieces of a triangle surface and its total genus, from V - E + F.
std::pair<int, int> piecesAndGenus(const Surface& s) {
  std::vector<int32_t> up(s.points.size());
  std::iota(up.begin(), up.end(), 0);
  auto find = [&](int32_t a) {
    while (up[size_t(a)] != a) a = up[size_t(a)] = up[size_t(up[size_t(a)])];
    return a;
  };
  std::set<std::pair<int32_t, int32_t>> edges;
  std::set<int32_t> used;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) {
      const int32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      edges.insert({std::min(a, b), std::max(a, b)});
      used.insert(a);
      up[size_t(find(a))] = find(b);
    }
  std::set<int32_t> roots;
  for (int32_t v : used) roots.insert(find(v));
  const int64_t chi = int64_t(used.size()) - int64_t(edges.size()) + int64_t(s.triangles.size());
  const int pieces = int(roots.size());
  return {pieces, int((2 * pieces - chi) / 2)};
}

// Where the cropped mask's first voxel lies in the label map (unit spacing, no rotation).
Index3 offsetIn(const image::LabelVolume& mask, const image::LabelVolume& l) {
  Index3 o;
  for (int a = 0; a < 3; ++a) o[a] = std::lround(mask.geom.origin[a] - l.geom.origin[a]);
  return o;
}

std::pair<int, int> ofMask(const image::LabelVolume& l, int label) {
  auto iso = isoSurface(l, {label}, TaskContext{});
  EXPECT_TRUE(iso) << iso.error().message;
  return iso ? piecesAndGenus(*iso) : std::pair{0, 0};
}

// A plate 6 voxels thick with a tunnel one voxel wide through it, a foramen of 5 x 5 voxels and a
// blind hole one voxel wide, 3 deep.
image::LabelVolume plate() {
  auto l = grid({40, 40, 20});
  box(l, {5, 5, 7}, {34, 34, 12}, 6);
  box(l, {12, 12, 7}, {12, 12, 12}, 0);   // the tunnel
  box(l, {24, 24, 7}, {28, 28, 12}, 0);   // the foramen
  box(l, {12, 25, 10}, {12, 25, 12}, 0);  // the blind hole
  return l;
}

}  // namespace

TEST(LabelTopology, PlugsATunnelAVoxelWideAndKeepsAForamenAndADent) {
  const auto l = plate();
  EXPECT_EQ(ofMask(l, 6), (std::pair{1, 2}));
  TopologyReport rep;
  auto m = labelForSurface(l, 6, 1, {}, TaskContext{}, &rep);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(ofMask(*m, 6), (std::pair{1, 1}));  // the foramen's handle alone
  EXPECT_EQ(rep.pluggedTunnels, 1);
  // The tunnel's inner voxels; its two end voxels stay, dents on either face, as do the blind hole
  // and the foramen's corners, which the closing would also have filled.
  EXPECT_EQ(rep.pluggedVoxels, 4);
  EXPECT_EQ(rep.bridgedVoxels, 0);
  EXPECT_EQ(rep.cutVoxels, 0);
  // The label's box and the five voxels around it that room is kept for, within the image.
  const Index3 o = offsetIn(*m, l);
  EXPECT_EQ(o, (Index3{0, 0, 2}));
  EXPECT_EQ(m->geom.dims, (Index3{40, 40, 16}));
  auto at = [&](int64_t i, int64_t j, int64_t k) { return m->at(i - o[0], j - o[1], k - o[2]); };
  for (int64_t k = 8; k <= 11; ++k) EXPECT_EQ(at(12, 12, k), 6) << k;
  EXPECT_EQ(at(12, 12, 7), 0);
  EXPECT_EQ(at(12, 12, 12), 0);
  for (int64_t k = 10; k <= 12; ++k) EXPECT_EQ(at(12, 25, k), 0) << k;
  EXPECT_EQ(at(24, 24, 9), 0);
  // Off: the label as it is.
  auto off = labelForSurface(l, 6, 1, {false, 0}, TaskContext{}, &rep);
  ASSERT_TRUE(off);
  EXPECT_EQ(ofMask(*off, 6), (std::pair{1, 2}));
  EXPECT_EQ(rep.pluggedVoxels + rep.bridgedVoxels, 0);
}

TEST(LabelTopology, BridgesVoxelsThatTouchOnlyAlongAnEdgeOrAtACorner) {
  auto l = grid({24, 24, 24});
  box(l, {5, 5, 5}, {8, 8, 8}, 6);
  box(l, {9, 9, 5}, {12, 12, 8}, 6);   // along the edge i = 8|9, j = 8|9
  box(l, {9, 1, 9}, {12, 4, 12}, 6);   // at the corner (8, 5, 8)|(9, 4, 9)
  TopologyReport rep;
  auto m = labelForSurface(l, 6, 1, {true, 0}, TaskContext{}, &rep);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(ofMask(*m, 6), (std::pair{1, 0}));  // one closed piece, no handle
  auto iso = isoSurface(*m, {6}, TaskContext{});
  ASSERT_TRUE(iso);
  EXPECT_TRUE(validateSurface(*iso).watertight()) << validateSurface(*iso).problems();
  // One voxel a slice along the edge; the corner needs a voxel and then one more for the edge
  // the first leaves.
  EXPECT_EQ(rep.bridgedVoxels, 4 + 2);
  EXPECT_EQ(rep.cutVoxels, 0);
}

TEST(LabelTopology, NeverTakesAnotherLabelsRoomAndCutsWhereItCannotBridge) {
  auto l = grid({24, 24, 14});
  box(l, {5, 5, 5}, {8, 8, 8}, 6);
  box(l, {9, 9, 5}, {12, 12, 8}, 6);
  box(l, {9, 8, 5}, {9, 8, 8}, 7);  // another bone in one of the two bridges' places
  box(l, {8, 9, 5}, {8, 9, 8}, 7);  // and in the other
  box(l, {15, 5, 5}, {18, 8, 8}, 6);
  box(l, {19, 9, 5}, {22, 12, 8}, 6);
  box(l, {20, 8, 10}, {20, 8, 10}, 7);  // near the second pair's bridges: two voxels away from (19, 8, 8)
  TopologyReport rep;
  auto m = labelForSurface(l, 6, 1, {}, TaskContext{}, &rep);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(rep.cutVoxels, 4);      // the first pair: one voxel of each slice's diagonal taken off
  EXPECT_EQ(rep.bridgedVoxels, 4);  // the second pair, bridged beside the far voxel of label 7
  const Index3 o = offsetIn(*m, l);
  for (int64_t k = 0; k < m->geom.dims[2]; ++k)
    for (int64_t j = 0; j < m->geom.dims[1]; ++j)
      for (int64_t i = 0; i < m->geom.dims[0]; ++i) {
        const uint8_t was = l.at(i + o[0], j + o[1], k + o[2]);
        const uint8_t now = m->at(i, j, k);
        ASSERT_TRUE(now == 0 || now == 6);
        if (was == 7) ASSERT_EQ(now, 0) << i << " " << j << " " << k;
        if (now == 6 && was == 0) {  // a bridge: never beside label 7
          for (int64_t c = -1; c <= 1; ++c)
            for (int64_t b = -1; b <= 1; ++b)
              for (int64_t a = -1; a <= 1; ++a) ASSERT_NE(l.at(i + o[0] + a, j + o[1] + b, k + o[2] + c), 7);
        }
      }
  EXPECT_EQ(ofMask(*m, 6).second, 0);
}

TEST(LabelTopology, TheSurfaceRecipeMeshesTheMaskAndAVersionOneRecipeDoesNot) {
  auto l = grid({44, 44, 20});
  box(l, {5, 5, 7}, {38, 38, 10}, 6);
  for (int64_t at : {10, 16, 22, 28, 34}) box(l, {at, at, 7}, {at, at, 10}, 0);  // five pinholes
  SurfaceParams p;
  p.label = 6;
  auto r = runSurfaceRecipe(l, p, TaskContext{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->topology.pluggedTunnels, 5);
  EXPECT_FALSE(r->remesh.fellBack);
  EXPECT_EQ(piecesAndGenus(r->final), (std::pair{1, 0}));
  EXPECT_TRUE(validateSurface(r->final).watertight());
  EXPECT_EQ(toJson(*r).at("topology").at("plugged_tunnels"), 5);
  auto stage = [](int version) {
    return pipeline::stageFromJson({{"stage", "surface"}, {"version", version}, {"params", nlohmann::json::object()}});
  };
  auto v1 = stage(1), v2 = stage(2), v3 = stage(3);
  ASSERT_TRUE(v1);
  ASSERT_TRUE(v2);
  ASSERT_TRUE(v3);
  const auto& old = std::get<SurfaceParams>(*v1).topology;
  EXPECT_FALSE(old.bridge);
  EXPECT_EQ(old.plugVoxels, 0);
  EXPECT_TRUE(std::get<SurfaceParams>(*v2).topology.bridge);
  EXPECT_EQ(std::get<SurfaceParams>(*v2).topology.plugVoxels, 1);
  // Versions 1 and 2 meshed the label's largest piece alone, version 3 every piece of 500 mm^3.
  EXPECT_EQ(std::get<SurfaceParams>(*v1).minPieceMm3, SurfaceParams::kLargestPieceOnly);
  EXPECT_EQ(std::get<SurfaceParams>(*v2).minPieceMm3, SurfaceParams::kLargestPieceOnly);
  EXPECT_EQ(std::get<SurfaceParams>(*v3).minPieceMm3, 500);
  auto q = p;
  q.topology = old;
  auto asItRan = runSurfaceRecipe(l, q, TaskContext{});
  ASSERT_TRUE(asItRan) << asItRan.error().message;
  EXPECT_EQ(asItRan->topology.pluggedTunnels, 0);
  EXPECT_EQ(piecesAndGenus(asItRan->iso), (std::pair{1, 5}));
}

// Noise: a third of the voxels in the label, some of another; every mend makes or breaks the
// configurations beside it, so the passes that look only where something changed are put to work.
// The mask must come out well-composed everywhere, never holding a voxel of label 7.
TEST(LabelTopology, NoiseComesOutWellComposedEverywhere) {
  auto l = grid({26, 22, 18});
  uint32_t seed = 12345;
  auto next = [&] {
    seed = seed * 1664525u + 1013904223u;
    return (seed >> 8) % 100;
  };
  for (int64_t k = 3; k < 15; ++k)
    for (int64_t j = 3; j < 19; ++j)
      for (int64_t i = 3; i < 23; ++i) {
        const uint32_t r = next();
        l.at(i, j, k) = r < 35 ? 6 : r < 40 ? 7 : 0;
      }
  TopologyReport rep;
  auto m = labelForSurface(l, 6, 0, {true, 0}, TaskContext{}, &rep);
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_GT(rep.bridgedVoxels, 100);
  EXPECT_GT(rep.cutVoxels, 0);
  const Index3 o = offsetIn(*m, l), n = m->geom.dims;
  auto in = [&](int64_t i, int64_t j, int64_t k) { return m->at(i, j, k) == 6; };
  int64_t squares = 0, cubes = 0;
  for (int64_t k = 0; k + 1 < n[2]; ++k)
    for (int64_t j = 0; j + 1 < n[1]; ++j)
      for (int64_t i = 0; i + 1 < n[0]; ++i) {
        ASSERT_NE(l.at(i + o[0], j + o[1], k + o[2]) == 7 && in(i, j, k), true);
        const bool c[8] = {in(i, j, k),         in(i + 1, j, k),     in(i, j + 1, k),     in(i + 1, j + 1, k),
                           in(i, j, k + 1),     in(i + 1, j, k + 1), in(i, j + 1, k + 1), in(i + 1, j + 1, k + 1)};
        // The three squares through the cube's first corner (the others are some other cube's).
        for (const auto& [a, b, d] : {std::array{1, 2, 3}, std::array{1, 4, 5}, std::array{2, 4, 6}})
          squares += c[0] == c[d] && c[a] == c[b] && c[0] != c[a];
        const int count = int(std::count(c, c + 8, true));
        for (int x = 0; x < 4; ++x)
          cubes += (count == 2 || count == 6) && c[x] == (count == 2) && c[7 - x] == (count == 2);
      }
  EXPECT_EQ(squares, 0);
  EXPECT_EQ(cubes, 0);
}
