// Our exact self-intersection test against the referee, `tetgen -d`: crossing, touching, folded
// and disjoint triangles, a sphere dented through itself, and clean recipe surfaces.
#include <gtest/gtest.h>

#include "TempDir.h"
#include "TetgenReferee.h"
#include "surface/SurfaceRecipe.h"
#include "surface/Validation.h"

using namespace osteo;
using namespace osteo::surface;

namespace {

Surface pair(const std::vector<Vec3>& p, std::vector<Triangle> t) { return {p, std::move(t)}; }

Surface sphere() {
  Geometry g;
  g.spacing = {0.5, 0.5, 0.5};
  g.dims = {40, 40, 40};
  image::LabelVolume l(g);
  for (int64_t k = 0; k < 40; ++k)
    for (int64_t j = 0; j < 40; ++j)
      for (int64_t i = 0; i < 40; ++i)
        l.at(i, j, k) = (i - 19.5) * (i - 19.5) + (j - 19.5) * (j - 19.5) + (k - 19.5) * (k - 19.5) < 15 * 15 ? 6 : 0;
  SurfaceParams p;
  p.recipe = SurfaceRecipeKind::Smooth;
  return runSurfaceRecipe(l, p, TaskContext{}, 2.0)->final;
}

}  // namespace

TEST(SelfIntersection, AgreesWithTetgenOnSmallCases) {
  test::TempDir dir;
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  struct Case {
    const char* name;
    Surface s;
    int64_t expected;
  };
  const std::vector<Case> cases{
      {"crossing", pair({a, b, c, {0.2, 0.2, -1}, {0.3, 0.3, 1}, {0.2, 0.4, 1}}, {{0, 1, 2}, {3, 4, 5}}), 1},
      {"disjoint", pair({a, b, c, {5, 5, 5}, {5, 6, 5}, {6, 5, 5}}, {{0, 1, 2}, {3, 4, 5}}), 0},
      {"vertex on face", pair({a, b, c, {0.2, 0.2, 0}, {0.3, 0.3, 1}, {0.2, 0.4, 1}}, {{0, 1, 2}, {3, 4, 5}}), 1},
      {"coplanar overlap", pair({a, b, c, {0.2, 0.2, 0}, {1.2, 0.2, 0}, {0.2, 1.2, 0}}, {{0, 1, 2}, {3, 4, 5}}), 1},
      {"common node, apart", pair({a, b, c, {-1, 0, 0.5}, {0, -1, 0.5}}, {{0, 1, 2}, {0, 3, 4}}), 0},
      {"common node, through", pair({a, b, c, {0.3, 0.3, -1}, {0.3, 0.3, 1}}, {{0, 1, 2}, {0, 3, 4}}), 1},
      {"common edge, folded flat", pair({a, b, c, {0.5, 0.6, 0}}, {{0, 1, 2}, {1, 0, 3}}), 1},
      {"common edge, open", pair({a, b, c, {0.5, -0.6, 0.1}}, {{0, 1, 2}, {1, 0, 3}}), 0},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.name);
    EXPECT_EQ(int64_t(intersectingTriangles(k.s).size()), k.expected);
    EXPECT_EQ(test::tetgenIntersections(k.s, dir), k.expected);
  }
}

TEST(SelfIntersection, AgreesWithTetgenOnADentedSphere) {
  test::TempDir dir;
  Surface s = sphere();
  ASSERT_EQ(intersectingTriangles(s).size(), 0u);
  EXPECT_EQ(test::tetgenIntersections(s, dir, "clean"), 0);
  // Push one node through to the far side: its triangles cross the opposite wall.
  Vec3 centre{0, 0, 0};
  for (const auto& p : s.points)
    for (int a = 0; a < 3; ++a) centre[a] += p[a] / double(s.points.size());
  Vec3& p = s.points[0];
  for (int a = 0; a < 3; ++a) p[a] = centre[a] - 1.2 * (p[a] - centre[a]);
  const auto ours = intersectingTriangles(s).size();
  EXPECT_GT(ours, 0u);
  EXPECT_GT(test::tetgenIntersections(s, dir, "dented"), 0);
}
