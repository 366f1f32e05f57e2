// TetGen on phantom surfaces, element quality measures, selection and clipping.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <numbers>

#include "surface/SurfaceRecipe.h"
#include "volmesh/Quality.h"
#include "volmesh/TetGenMesher.h"

using namespace osteo;
using namespace osteo::volmesh;

namespace {

surface::Surface ellipsoidSurface() {
  Geometry g;
  g.spacing = {0.5, 0.5, 0.5};
  g.dims = {60, 50, 70};
  image::LabelVolume l(g);
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const double x = (i - 29.5) / 24.0, y = (j - 24.5) / 18.0, z = (k - 34.5) / 30.0;
        l.at(i, j, k) = x * x + y * y + z * z <= 1 ? 6 : 0;
      }
  surface::SurfaceParams p;
  p.recipe = surface::SurfaceRecipeKind::Sds;
  return surface::runSurfaceRecipe(l, p, TaskContext{})->final;
}

TetMesh regularTet() {
  TetMesh m;
  m.points = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.region = {1};
  return m;
}

}  // namespace

TEST(Quality, RegularTetrahedronMeasures) {
  const auto m = regularTet();
  const auto q = elementQuality(m, m.tets[0]);
  EXPECT_NEAR(q.rho, 1.0, 1e-12);
  EXPECT_NEAR(q.minDihedralDeg, std::acos(1.0 / 3.0) * 180 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(q.radiusEdge, std::sqrt(6.0) / 4.0, 1e-9);
  EXPECT_NEAR(std::abs(q.volume), 8.0 / 3.0, 1e-9);
}

TEST(Quality, SliverHasLowRhoAndDihedral) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0.01}};
  m.tets = {{0, 1, 2, 3}};
  const auto q = elementQuality(m, m.tets[0]);
  EXPECT_LT(q.minDihedralDeg, 5);
  EXPECT_LT(q.rho, 0.8);
}

TEST(Quality, TheSummaryCountsWhatIsNotFeReady) {
  TetMesh m;
  // A regular element, a sliver (dihedral below 10 degrees), a needle (rho below 0.15) and the regular
  // one inverted.
  m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.866, 0}, {0.5, 0.289, 0.816}, {0.5, 0.5, 0.01}, {0.05, 0.05, 8}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}, {0, 1, 2, 5}, {1, 0, 2, 3}};
  auto sum = summarize(m, meshQuality(m));
  EXPECT_EQ(sum.belowFeReady, 3);
  EXPECT_FALSE(feReady(sum));
  const auto json = toJson(sum);
  EXPECT_EQ(json["below_fe_ready"], 3);
  EXPECT_EQ(json["fe_ready"], false);
  m.tets.resize(1);
  sum = summarize(m, meshQuality(m));
  EXPECT_EQ(sum.belowFeReady, 0);
  EXPECT_TRUE(feReady(sum));
  TetMesh sliver = m;
  sliver.tets = {{0, 1, 2, 4}};
  combine(sum, summarize(sliver, meshQuality(sliver)));
  EXPECT_EQ(sum.belowFeReady, 1);
}

TEST(TetGen, MeshesAClosedSurfaceWithGoodQualityAndKeepsIt) {
  const auto s = ellipsoidSurface();
  TetParams p;
  p.sizeMm = 2;
  auto m = tetrahedralize(s, p);
  ASSERT_TRUE(m) << m.error().message;
  const auto q = meshQuality(*m);
  const auto sum = summarize(*m, q);
  EXPECT_GT(sum.elements, 1000);
  EXPECT_GT(sum.meanRho, 0.5);
  EXPECT_GT(sum.minRho, 0.05);
  for (const auto& e : q) ASSERT_GT(e.volume, 0);  // positive orientation for the exporters
  EXPECT_NEAR(sum.totalVolume, surface::signedVolume(s), 1e-6 * sum.totalVolume);  // Y keeps the surface
  EXPECT_EQ(boundaryFaces(*m).size(), s.triangles.size());
  // A clipped half: its boundary closes (each edge of its boundary faces is shared by two of them).
  const auto half = clipElements(*m, {{0, 0, 1, 0}});
  ASSERT_GT(half.size(), 100u);
  const auto faces = boundaryFaces(*m, &half);
  std::map<std::pair<int32_t, int32_t>, int> edges;
  for (const auto& f : faces) {
    std::vector<int32_t> n;
    for (int v = 0; v < 4; ++v)
      if (v != f.face) n.push_back(m->tets[size_t(f.tet)][size_t(v)]);
    for (int e = 0; e < 3; ++e) ++edges[std::minmax(n[e], n[(e + 1) % 3])];
  }
  for (const auto& [edge, uses] : edges) ASSERT_EQ(uses, 2);
  int64_t total = 0;
  for (auto c : sum.rhoHistogram.counts) total += c;
  EXPECT_EQ(total, sum.elements);
}

TEST(TetGen, ChildProcessGivesTheSameMesh) {
  const auto s = ellipsoidSurface();
  TetParams p;
  p.sizeMm = 3;
  auto inProcess = tetrahedralize(s, p);
  auto child = tetrahedralizeInChild(s, p, OSTEO_CLI, TaskContext{});
  ASSERT_TRUE(inProcess);
  ASSERT_TRUE(child) << child.error().message;
  EXPECT_EQ(child->tets.size(), inProcess->tets.size());
  EXPECT_EQ(child->points.size(), inProcess->points.size());
}

TEST(Improve, RaisesTheWorstRhoAndTheWorstDihedralTogether) {
  // Each criterion counts over its goal: a pass that only chased the dihedral angle left rho where
  // TetGen put it (0.33 on the tibia, below the tetgen command line's 0.39).
  TetParams p;
  p.sizeMm = 2;
  auto m = tetrahedralize(ellipsoidSurface(), p);
  ASSERT_TRUE(m);
  ImproveReport r;
  ASSERT_TRUE(improveMesh(*m, p.improve, TaskContext{}, r));
  std::printf("rho %.3f -> %.3f, dihedral %.2f -> %.2f, %lld elements, %.3f s\n", r.before.minRho, r.after.minRho,
              r.before.minDihedral, r.after.minDihedral, (long long)r.after.elements, r.seconds);
  EXPECT_LT(r.before.minRho, p.improve.goalRho);
  EXPECT_GE(r.after.minRho, p.improve.goalRho - 1e-9);
  EXPECT_GE(r.after.minDihedral, p.improve.goalDihedral - 1e-9);
  EXPECT_EQ(boundaryFaces(*m).size(), ellipsoidSurface().triangles.size());
}

TEST(TetGen, CancelKillsTheChildQuickly) {
  const auto s = ellipsoidSurface();
  TetParams p;
  p.sizeMm = 0.3;  // millions of elements: long enough to cancel
  TaskContext ctx;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ctx.cancel();
  });
  const auto t0 = std::chrono::steady_clock::now();
  auto m = tetrahedralizeInChild(s, p, OSTEO_CLI, ctx);
  canceller.join();
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().kind, ErrorKind::Cancelled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
}

TEST(TetGen, AnAbsurdSizeIsRefusedBeforeTetGenStarts) {
  const auto s = ellipsoidSurface();
  TetParams p;
  p.sizeMm = 1e-3;
  const auto t0 = std::chrono::steady_clock::now();
  auto m = tetrahedralizeInChild(s, p, OSTEO_CLI, TaskContext{});
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().kind, ErrorKind::BadInput);
  EXPECT_NE(m.error().message.find("the cap of"), std::string::npos) << m.error().message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(TetGen, TheTimeCapStopsItAndSaysWhatWasTried) {
  const auto s = ellipsoidSurface();
  TetParams p;
  p.sizeMm = 0.3;
  p.maxSeconds = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  auto m = tetrahedralizeInChild(s, p, OSTEO_CLI, TaskContext{});
  ASSERT_FALSE(m);
  EXPECT_NE(m.error().message.find("ran longer than the cap"), std::string::npos) << m.error().message;
  EXPECT_NE(m.error().message.find(tetgenSwitches(p)), std::string::npos) << m.error().message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.5);
}

// Workers of the given parent still alive (their last argument is the parent's pid).
int workersOf(pid_t parent) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::ifstream in(e.path() / "cmdline");
    std::string cmd((std::istreambuf_iterator<char>(in)), {});
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find("osteomesh-tetgen /dev/fd/3 /dev/fd/4 " + std::to_string(parent) + " ") != std::string::npos) {
      std::ifstream st(e.path() / "stat");
      std::string stat((std::istreambuf_iterator<char>(st)), {});
      if (stat.find(") Z") == std::string::npos) ++n;  // a zombie is dead
    }
  }
  return n;
}

TEST(TetGen, TheWorkerDiesWithAKilledParent) {
  const auto s = ellipsoidSurface();
  const pid_t parent = fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    TetParams p;
    p.sizeMm = 0.3;
    (void)tetrahedralizeInChild(s, p, OSTEO_CLI, TaskContext{});
    _exit(0);
  }
  for (int i = 0; i < 100 && workersOf(parent) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(workersOf(parent), 1);
  kill(parent, SIGKILL);
  waitpid(parent, nullptr, 0);
  for (int i = 0; i < 50 && workersOf(parent) > 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(workersOf(parent), 0);
}

TEST(TetGen, SelfIntersectingSurfaceIsAClearError) {
  auto s = ellipsoidSurface();
  // A second copy shifted into the first: the union soup crosses itself.
  const int32_t n = int32_t(s.points.size());
  const size_t tris = s.triangles.size();
  for (int32_t i = 0; i < n; ++i) s.points.push_back({s.points[i][0] + 4, s.points[i][1], s.points[i][2]});
  for (size_t t = 0; t < tris; ++t) s.triangles.push_back({s.triangles[t][0] + n, s.triangles[t][1] + n, s.triangles[t][2] + n});
  auto m = tetrahedralizeInChild(s, TetParams{}, OSTEO_CLI, TaskContext{});
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().kind, ErrorKind::BadInput);
  EXPECT_NE(m.error().message.find("TetGen"), std::string::npos) << m.error().message;
}

TEST(Selection, ByQualityRangeAndByClippingPlanes) {
  const auto s = ellipsoidSurface();
  auto m = tetrahedralize(s, TetParams{});
  ASSERT_TRUE(m);
  const auto q = meshQuality(*m);
  const auto low = selectByQuality(q, QualityMeasure::Rho, 0, 0.4);
  const auto high = selectByQuality(q, QualityMeasure::Rho, 0.4000001, 1);
  EXPECT_EQ(low.size() + high.size(), m->tets.size());
  for (int32_t e : low) EXPECT_LE(q[e].rho, 0.4);
  // Keep x >= 15 (the centre is at x = 14.75): about half, whole elements only.
  const auto half = clipElements(*m, {{1, 0, 0, -15}});
  EXPECT_GT(half.size(), m->tets.size() / 3);
  EXPECT_LT(half.size(), 2 * m->tets.size() / 3);
  const auto sub = subMesh(*m, half);
  EXPECT_EQ(sub.tets.size(), half.size());
  const auto quarter = clipElements(*m, {{1, 0, 0, -15}, {0, 1, 0, -12.25}});
  EXPECT_LT(quarter.size(), half.size());
}
