// Surfaces from phantom labels: volumes against the analytic values, watertightness, the recipes'
// stage table, and repair of deliberately broken surfaces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "phantom/LimbPhantom.h"
#include "surface/IsoSurface.h"
#include "surface/Repair.h"
#include "surface/Separation.h"
#include "surface/SurfaceDistance.h"
#include "surface/SurfaceRecipe.h"
#include "surface/Validation.h"

using namespace osteo;
using namespace osteo::surface;

namespace {

// A label map of an ellipsoid (semi-axes in mm) or a z-aligned cylinder, 0.5 mm voxels.
image::LabelVolume shapeLabels(bool cylinder, double rx, double ry, double rz) {
  Geometry g;
  g.spacing = {0.5, 0.5, 0.5};
  g.dims = {int64_t(2 * rx / 0.5) + 12, int64_t(2 * ry / 0.5) + 12, int64_t(2 * rz / 0.5) + 12};
  g.origin = {-10, 5, 20};
  image::LabelVolume l(g);
  const Vec3 c = g.toWorld({(g.dims[0] - 1) / 2.0, (g.dims[1] - 1) / 2.0, (g.dims[2] - 1) / 2.0});
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const Vec3 p = g.toWorld({double(i), double(j), double(k)});
        const double x = (p[0] - c[0]) / rx, y = (p[1] - c[1]) / ry, z = (p[2] - c[2]) / rz;
        const bool in = cylinder ? (x * x + y * y <= 1 && std::abs(z) <= 1) : (x * x + y * y + z * z <= 1);
        l.at(i, j, k) = in ? 6 : 0;
      }
  return l;
}

SurfaceParams smoothRecipe() {
  SurfaceParams p;
  p.recipe = SurfaceRecipeKind::Smooth;
  return p;
}

// Fine triangles, as the iso-surface has them: the repairs below are bounded relative to them.
Surface sphereSurface() {
  auto p = smoothRecipe();
  p.remesh.enabled = false;
  auto r = runSurfaceRecipe(shapeLabels(false, 8, 8, 8), p, TaskContext{});
  return r->final;
}

}  // namespace

TEST(Surface, EllipsoidVolumeWithinTwoPercentAfterSmoothAndWatertight) {
  const double rx = 12, ry = 9, rz = 15;
  auto r = runSurfaceRecipe(shapeLabels(false, rx, ry, rz), smoothRecipe(), TaskContext{});
  ASSERT_TRUE(r) << r.error().message;
  const double analytic = 4.0 / 3.0 * std::numbers::pi * rx * ry * rz;
  EXPECT_NEAR(signedVolume(r->final), analytic, 0.02 * analytic);
  const auto v = validateSurface(r->final);
  EXPECT_TRUE(v.watertight()) << v.problems();
}

TEST(Surface, CylinderVolumeWithinTwoPercentAfterSmoothAndWatertight) {
  const double radius = 10, half = 15;
  auto r = runSurfaceRecipe(shapeLabels(true, radius, radius, half), smoothRecipe(), TaskContext{});
  ASSERT_TRUE(r) << r.error().message;
  const double analytic = std::numbers::pi * radius * radius * 2 * half;
  EXPECT_NEAR(signedVolume(r->final), analytic, 0.02 * analytic);
  EXPECT_TRUE(validateSurface(r->final).watertight()) << validateSurface(r->final).problems();
}

TEST(Surface, SdsAndSqcsReduceAndEndWatertightWithAStageTable) {
  const auto labels = shapeLabels(false, 12, 9, 15);
  for (auto kind : {SurfaceRecipeKind::Sds, SurfaceRecipeKind::Sqcs}) {
    SurfaceParams p;
    p.recipe = kind;
    p.cluster.divisions = {20, 20, 20};
    auto r = runSurfaceRecipe(labels, p, TaskContext{});
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_GE(r->stages.size(), 5u);
    EXPECT_EQ(r->stages[0].name, "isosurface");
    EXPECT_EQ(r->stages[2].name, kind == SurfaceRecipeKind::Sds ? "decimate" : "quadric_clustering");
    EXPECT_EQ(r->stages[3].name, "smooth2");
    EXPECT_EQ(r->stages[4].name, "remesh");
    EXPECT_EQ(r->stages.size(), r->repaired ? 6u : 5u);
    EXPECT_LT(r->stages[2].stats.elements, r->stages[0].stats.elements / 2);
    EXPECT_NEAR(r->stages[0].stats.memoryMb, (12.0 * r->stages[0].stats.nodes + 16.0 * r->stages[0].stats.elements) / 1e6, 1e-9);
    EXPECT_TRUE(r->repair.after.watertight()) << r->repair.after.problems();
    const double analytic = 4.0 / 3.0 * std::numbers::pi * 12 * 9 * 15;
    EXPECT_NEAR(signedVolume(r->final), analytic, 0.05 * analytic);
  }
}

// A label in two pieces (a bone the scan's edge cut) with a speck beside them and a closed cavity
// inside the larger: every recipe meshes both pieces, each closed and facing out, leaves the speck
// out and the cavity filled (its surface faces into it); with the pieces' minimum above the smaller
// piece, the largest alone, as versions 1 and 2 of the stage did.
TEST(Surface, BothPiecesOfACutBoneAreMeshedTheSpeckAndTheCavityAreNot) {
  auto labels = shapeLabels(true, 8, 8, 14);
  const Index3 n = labels.geom.dims;
  for (int64_t j = 0; j < n[1]; ++j)  // the cut: two slices through the cylinder
    for (int64_t i = 0; i < n[0]; ++i) labels.at(i, j, n[2] / 3) = labels.at(i, j, n[2] / 3 + 1) = 0;
  for (int64_t k = 2 * n[2] / 3 - 9; k <= 2 * n[2] / 3 + 9; ++k)  // a cavity, a 9.5 mm cube, in the larger
    for (int64_t j = n[1] / 2 - 9; j <= n[1] / 2 + 9; ++j)
      for (int64_t i = n[0] / 2 - 9; i <= n[0] / 2 + 9; ++i) labels.at(i, j, k) = 0;
  labels.at(1, 1, 1) = labels.at(2, 1, 1) = 6;  // a speck
  const double whole = std::numbers::pi * 8 * 8 * 28;
  for (auto kind : {SurfaceRecipeKind::Smooth, SurfaceRecipeKind::Sds, SurfaceRecipeKind::Sqcs}) {
    SCOPED_TRACE(int(kind));
    SurfaceParams p;
    p.recipe = kind;
    p.cluster.divisions = {30, 30, 40};
    auto r = runSurfaceRecipe(labels, p, TaskContext{});
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->pieces, 2);
    const auto v = validateSurface(r->final, 2);
    EXPECT_TRUE(v.watertight()) << v.problems();
    EXPECT_FALSE(validateSurface(r->final).watertight());  // one piece expected: two is a problem
    EXPECT_NEAR(signedVolume(r->final), whole, 0.06 * whole);  // less the cut's 1 mm, the cavity filled
    EXPECT_LT(r->shape.keptPercent, 100);
    EXPECT_GT(r->shape.keptPercent, 99);
    p.minPieceMm3 = SurfaceParams::kLargestPieceOnly;
    auto largest = runSurfaceRecipe(labels, p, TaskContext{});
    ASSERT_TRUE(largest) << largest.error().message;
    EXPECT_EQ(largest->pieces, 1);
    EXPECT_TRUE(validateSurface(largest->final).watertight());
    EXPECT_NEAR(signedVolume(largest->final), whole * 2 / 3, 0.06 * whole);
  }
}

TEST(Surface, EmptyOrAbsentLabelIsAClearError) {
  auto labels = shapeLabels(false, 5, 5, 5);
  SurfaceParams p = smoothRecipe();
  p.label = 9;
  auto r = runSurfaceRecipe(labels, p, TaskContext{});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("label 9"), std::string::npos);
}

TEST(Repair, FillsHolesAndFixesFlippedFaces) {
  Surface s = sphereSurface();
  ASSERT_TRUE(validateSurface(s).watertight());
  s.triangles.erase(s.triangles.begin() + 100);
  s.triangles.erase(s.triangles.begin() + 500, s.triangles.begin() + 503);
  for (int i = 0; i < 40; i += 4) std::swap(s.triangles[i][1], s.triangles[i][2]);
  const auto before = validateSurface(s);
  EXPECT_GT(before.boundaryEdges, 0);
  EXPECT_GT(before.inconsistentEdges, 0);
  RepairReport r;
  auto fixed = repairSurface(s, {}, r);
  ASSERT_TRUE(fixed) << fixed.error().message;
  EXPECT_TRUE(r.after.watertight()) << r.after.problems();
  EXPECT_GE(r.filledHoles, 2);
  EXPECT_EQ(r.flippedTriangles, 10);  // the ten turned, and no other
  EXPECT_LE(r.maxDisplacementMm, 0.01 * r.diagonalMm);
}

// An open piece's volume depends on where the origin is: a sphere 1 km along x with its +x cap cut
// off encloses a negative volume until the hole is filled. Facing out, it is faced out twice (by its
// open volume and back once closed) and none of its triangles is flipped; inside out, all of them are.
TEST(Repair, AnOpenPieceIsCountedFlippedOnlyWhereItsTrianglesEndTheOtherWayRound) {
  Surface s = sphereSurface();
  Vec3 c{0, 0, 0};
  for (auto& p : s.points) {
    p[0] += 1000;
    for (int a = 0; a < 3; ++a) c[a] += p[a] / double(s.points.size());
  }
  std::vector<Triangle> open;
  for (const auto& t : s.triangles)
    if ((s.points[t[0]][0] + s.points[t[1]][0] + s.points[t[2]][0]) / 3 < c[0] + 5) open.push_back(t);
  const size_t kept = open.size();
  ASSERT_LT(kept, s.triangles.size());
  s.triangles = open;
  ASSERT_LT(signedVolume(s), 0);  // open: the origin's side of the cut decides
  RepairParams unbounded;
  unbounded.maxDisplacement = 0;  // the cap's patch is a flat fan millimetres from the removed cap
  for (const bool inside : {false, true}) {
    Surface given = s;
    if (inside)
      for (auto& t : given.triangles) std::swap(t[1], t[2]);
    RepairReport r;
    auto fixed = repairSurface(given, unbounded, r);
    ASSERT_TRUE(fixed) << fixed.error().message;
    EXPECT_TRUE(r.after.watertight()) << r.after.problems();
    EXPECT_GT(signedVolume(*fixed), 0);
    EXPECT_EQ(r.flippedTriangles, inside ? int64_t(kept) : 0) << (inside ? "inside out" : "facing out");
  }
}

TEST(Repair, WeldsDuplicateVerticesAndDropsDuplicateAndDegenerateTriangles) {
  Surface s = sphereSurface();
  // Unweld: every triangle gets its own three nodes (a triangle soup, as from STL).
  Surface soup;
  for (const auto& t : s.triangles) {
    const int32_t b = int32_t(soup.points.size());
    for (int v = 0; v < 3; ++v) soup.points.push_back(s.points[t[v]]);
    soup.triangles.push_back({b, b + 1, b + 2});
  }
  soup.triangles.push_back(soup.triangles[7]);
  soup.triangles.push_back({0, 0, 1});
  EXPECT_FALSE(validateSurface(soup).watertight());
  RepairReport r;
  auto fixed = repairSurface(soup, {}, r);
  ASSERT_TRUE(fixed) << fixed.error().message;
  EXPECT_TRUE(r.after.watertight()) << r.after.problems();
  EXPECT_GT(r.weldedNodes, 0);
  EXPECT_EQ(fixed->points.size(), s.points.size());
  EXPECT_GE(r.removedDuplicate, 1);
  EXPECT_GE(r.removedDegenerate, 1);
}

TEST(Repair, ResolvesANonManifoldEdge) {
  Surface s = sphereSurface();
  // A fin: a third triangle on an existing edge, reaching out of the surface.
  const auto t = s.triangles[10];
  const Vec3 n = triangleNormal(s, t);
  Vec3 tip = s.points[t[0]];
  for (int a = 0; a < 3; ++a) tip[a] += 2 * n[a] / std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  s.points.push_back(tip);
  s.triangles.push_back({t[0], t[1], int32_t(s.points.size() - 1)});
  EXPECT_EQ(validateSurface(s).nonManifoldEdges, 1);
  RepairReport r;
  auto fixed = repairSurface(s, {}, r);
  ASSERT_TRUE(fixed) << fixed.error().message;
  EXPECT_TRUE(r.after.watertight()) << r.after.problems();
  EXPECT_GT(r.removedNonManifold, 0);
}

TEST(Repair, RefusesToCloseAHugeHole) {
  Surface s = sphereSurface();
  // Remove every triangle above the equator: closing it would move the surface far.
  const double zc = [&] {
    double z = 0;
    for (const auto& p : s.points) z += p[2] / double(s.points.size());
    return z;
  }();
  std::vector<Triangle> kept;
  for (const auto& t : s.triangles)
    if (s.points[t[0]][2] < zc) kept.push_back(t);
  s.triangles = kept;
  RepairReport r;
  auto fixed = repairSurface(s, {}, r);
  ASSERT_FALSE(fixed);
  EXPECT_NE(fixed.error().message.find("diagonal"), std::string::npos) << fixed.error().message;
}

namespace {

// The sphere of radius 8 mm moved to the origin and flattened to `thickness` there, raised by dz.
Surface pancake(double thickness, double dz) {
  Surface s = sphereSurface();
  Vec3 c{0, 0, 0};
  for (const auto& p : s.points)
    for (int a = 0; a < 3; ++a) c[a] += p[a] / double(s.points.size());
  for (auto& p : s.points) p = {p[0] - c[0], p[1] - c[1], (p[2] - c[2]) * thickness / 16 + dz};
  return s;
}

// The least wall thickness (inwards) or gap (outwards) over the nodes within 4 mm of the axis.
double thinnest(const Surface& s, bool outwards) {
  const TriangleGrid grid(s);
  const auto normals = nodeNormals(s);
  double least = 10;
  for (size_t v = 0; v < s.points.size(); ++v) {
    if (std::hypot(s.points[v][0], s.points[v][1]) > 4) continue;
    const double sign = outwards ? 1 : -1;
    const Vec3 d{sign * normals[v][0], sign * normals[v][1], sign * normals[v][2]};
    least = std::min(least, rayDistance(s, grid, s.points[v], d, 10, int32_t(v)));
  }
  return least;
}

}  // namespace

TEST(Separation, OpensAWallSqueezedThinnerThanTheMinimum) {
  Surface s = pancake(0.1, 0);
  ASSERT_LT(thinnest(s, false), 0.15);
  const int64_t moved = separateSheets(s, 0.6, 0.45);
  EXPECT_GT(moved, 0);
  EXPECT_GE(thinnest(s, false), 0.5);
  EXPECT_TRUE(validateSurface(s).watertight());
}

TEST(Separation, OpensANarrowGapAndLeavesWideOnesAlone) {
  Surface a = pancake(4, 0), b = pancake(4, 4.1);
  const auto n = int32_t(a.points.size());
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (auto t : b.triangles) a.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  ASSERT_LT(thinnest(a, true), 0.15);
  Surface wide = pancake(4, 0);
  EXPECT_EQ(separateSheets(wide, 0.6, 0.45), 0);
  separateSheets(a, 0.6, 0.45);
  EXPECT_GE(thinnest(a, true), 0.5);
  EXPECT_TRUE(intersectingTriangles(a).empty());
}

TEST(Validation, OffendingTrianglesAreTheHolesRimsAndNoneOfAClosedSurface) {
  Surface s = sphereSurface();
  EXPECT_TRUE(offendingTriangles(s).empty());
  // Removing one triangle leaves a hole whose three rim edges each have one triangle left.
  const Triangle gone = s.triangles[100];
  s.triangles.erase(s.triangles.begin() + 100);
  const auto bad = offendingTriangles(s);
  ASSERT_EQ(bad.size(), 3u);
  for (int32_t t : bad) {
    int shared = 0;
    for (int32_t v : s.triangles[t]) shared += v == gone[0] || v == gone[1] || v == gone[2];
    EXPECT_EQ(shared, 2) << "triangle " << t << " is not on the hole's rim";
  }
}

// Clustering a tube (the phantom's tibia) on a 6 x 6 x 6 grid leaves what the repair may not move
// that far: the recipe fails, and what it made so far comes back with the triangles that failed.
TEST(Surface, AFailedRecipeReturnsItsStagesAndTheOffendingTriangles) {
  phantom::LimbPhantomParams pp;
  pp.nx = pp.ny = 64;
  pp.nz = 48;
  SurfaceParams p;
  p.label = phantom::kTibiaLabel;
  p.recipe = SurfaceRecipeKind::Sqcs;
  p.cluster.divisions = {6, 6, 6};
  SurfaceResult failed;
  auto r = runSurfaceRecipe(phantom::makeLimbPhantom(pp).truth, p, TaskContext{}, 0, &failed);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("SQCS"), std::string::npos) << r.error().message;
  EXPECT_TRUE(failed.failed());
  EXPECT_EQ(failed.failedStage, "repair");
  EXPECT_EQ(failed.failure, r.error().message);
  ASSERT_EQ(failed.stages.size(), 3u);
  EXPECT_EQ(failed.stages[2].name, "quadric_clustering");
  EXPECT_EQ(failed.final.triangles.size(), size_t(failed.stages[2].stats.elements));
  ASSERT_FALSE(failed.offending.empty());
  EXPECT_LT(failed.offending.size(), failed.final.triangles.size());
  EXPECT_EQ(failed.offending, offendingTriangles(failed.final));
  EXPECT_FALSE(failed.iso.empty());
  // Several labels: the bodies made before the failing one come back too, only it marked. The
  // fibula, relabelled 2 so that it is made first, passes on the same grid.
  auto labels = phantom::makeLimbPhantom(pp).truth;
  for (auto& v : labels.data)
    if (v == phantom::kFibulaLabel) v = 2;
  p.labels = {2, 6};
  LabelSurfaces bodies;
  auto rs = runSurfaceRecipes(labels, p, TaskContext{}, 0, nullptr, &bodies);
  ASSERT_FALSE(rs);
  ASSERT_EQ(bodies.size(), 2u) << rs.error().message;
  EXPECT_FALSE(bodies[0].second.failed());
  EXPECT_FALSE(bodies[0].second.final.empty());
  EXPECT_TRUE(bodies[1].second.failed());
  EXPECT_NE(rs.error().message.find("label 6"), std::string::npos) << rs.error().message;
}
