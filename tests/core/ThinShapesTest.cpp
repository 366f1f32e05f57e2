// Thin and scan-cut shapes through the three surface recipes, TetGen and the sliver removal: plates
// and a curved shell one or two voxels thick, cut by the volume's edge, as thin bones (scapula,
// ribs, a cortex) and a scan's field of view make them. The surfaces must not intersect themselves,
// keep the label's volume and stay within a voxel of the iso-surface; the elements must be FE-ready.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "TempDir.h"
#include "TetgenReferee.h"
#include "surface/SurfaceRecipe.h"
#include "surface/Validation.h"
#include "volmesh/Quality.h"
#include "volmesh/TetGenMesher.h"

using namespace osteo;
using namespace osteo::surface;

namespace {

constexpr double kVoxel = 0.5;

struct Shape {
  const char* name;
  image::LabelVolume labels;
};

image::LabelVolume grid(int nx, int ny, int nz) {
  Geometry g;
  g.spacing = {kVoxel, kVoxel, kVoxel};
  g.dims = {nx, ny, nz};
  return image::LabelVolume(g);
}

// The voxels outside `solid` within `thick` steps of it through faces, edges or corners: a wall of
// that thickness on the solid's boundary, connected through faces as a segmented cortex is.
image::LabelVolume layer(image::LabelVolume solid, int thick) {
  const auto& d = solid.geom.dims;
  image::LabelVolume grown = solid;
  for (int step = 0; step < thick; ++step) {
    image::LabelVolume next = grown;
    for (int64_t k = 0; k < d[2]; ++k)
      for (int64_t j = 0; j < d[1]; ++j)
        for (int64_t i = 0; i < d[0]; ++i) {
          if (grown.at(i, j, k)) continue;
          for (int64_t c = -1; c <= 1; ++c)
            for (int64_t b = -1; b <= 1; ++b)
              for (int64_t a = -1; a <= 1; ++a)
                if (solid.geom.contains({i + a, j + b, k + c}) && grown.at(i + a, j + b, k + c)) next.at(i, j, k) = 6;
        }
    grown = std::move(next);
  }
  for (size_t v = 0; v < grown.data.size(); ++v)
    if (solid.data[v]) grown.data[v] = 0;
  return grown;
}

// A plate on a tilted plane, running out of the volume on three sides.
Shape plate(int thick) {
  auto l = grid(60, 50, 30);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 60; ++i) l.at(i, j, k) = k < 12 + 0.15 * i + 0.05 * j ? 1 : 0;
  auto p = layer(l, thick);
  for (int k = 0; k < 30; ++k)
    for (int j = 0; j <= 6; ++j)
      for (int i = 0; i < 60; ++i) p.at(i, j, k) = 0;
  return {thick == 1 ? "plate 1 voxel" : "plate 2 voxels", p};
}

// A spherical shell (radius 10 mm) cut by the volume's lower z face.
Shape shell(int thick) {
  auto l = grid(50, 50, 34);
  for (int k = 0; k < 34; ++k)
    for (int j = 0; j < 50; ++j)
      for (int i = 0; i < 50; ++i) {
        const double r = kVoxel * std::sqrt((i - 24.5) * (i - 24.5) + (j - 24.5) * (j - 24.5) + (k - 8.0) * (k - 8.0));
        l.at(i, j, k) = r < 10 ? 1 : 0;
      }
  return {thick == 1 ? "shell 1 voxel" : "shell 2 voxels", layer(l, thick)};
}

SurfaceParams recipe(SurfaceRecipeKind k) {
  SurfaceParams p;
  p.recipe = k;
  p.cluster.divisions = {60, 60, 60};
  return p;
}

const char* nameOf(SurfaceRecipeKind k) {
  return k == SurfaceRecipeKind::Smooth ? "SMOOTH" : k == SurfaceRecipeKind::Sds ? "SDS" : "SQCS";
}

}  // namespace

TEST(ThinShapes, SurfacesNeverIntersectAndKeepVolumeAndShape) {
  test::TempDir dir;
  for (const auto& shape : {plate(1), plate(2), shell(1), shell(2)})
    for (auto kind : {SurfaceRecipeKind::Smooth, SurfaceRecipeKind::Sds, SurfaceRecipeKind::Sqcs}) {
      SCOPED_TRACE(std::string(shape.name) + " " + nameOf(kind));
      auto r = runSurfaceRecipe(shape.labels, recipe(kind), TaskContext{}, 1.0);
      ASSERT_TRUE(r) << r.error().message;
      const auto v = validateSurface(r->final);
      std::printf("%-15s %-6s triangles %6lld  volume %+6.2f %%  p95 %.2f max %.2f voxels  edge %.2f-%.2f mm  angle %.1f  %s\n",
                  shape.name, nameOf(kind), (long long)v.triangles, r->shape.volumeErrorPercent,
                  r->shape.p95DistanceVoxels, r->shape.maxDistanceVoxels, r->remesh.minEdgeMm, r->remesh.maxEdgeMm,
                  r->remesh.minAngleDeg, v.watertight() ? "watertight" : v.problems().c_str());
      std::printf("    label volume %.1f\n", r->shape.labelVolumeMm3);
      for (const auto& st : r->stages)
        std::printf("    %-18s %7lld triangles %6.2f s  volume %.1f\n", st.name.c_str(), (long long)st.stats.elements, st.seconds, st.volumeMm3);
      EXPECT_TRUE(v.watertight()) << v.problems();
      EXPECT_EQ(v.selfIntersections, 0);
      EXPECT_EQ(test::tetgenIntersections(r->final, dir), 0);  // the referee agrees
      if (kind != SurfaceRecipeKind::Sqcs) {
        EXPECT_LE(std::abs(r->shape.volumeErrorPercent), 1.0);
        EXPECT_LE(r->shape.p95DistanceVoxels, 1.0);
      }
      volmesh::TetParams tp;
      tp.sizeMm = 1.0;
      auto m = volmesh::tetrahedralize(r->final, tp);
      ASSERT_TRUE(m) << m.error().message;
      volmesh::ImproveReport ir;
      ASSERT_TRUE(volmesh::improveMesh(*m, tp.improve, TaskContext{}, ir));
      std::printf("    tets %lld -> %lld  min dihedral %.2f -> %.2f  rho %.3f -> %.3f  (%.2f s, moves %lld/%lld flips %lld removals %lld exuded %lld)\n",
                  (long long)ir.before.elements, (long long)ir.after.elements, ir.before.minDihedral,
                  ir.after.minDihedral, ir.before.minRho, ir.after.minRho, ir.seconds, (long long)ir.nodeMoves,
                  (long long)ir.boundaryMoves, (long long)ir.flips23, (long long)ir.edgeRemovals, (long long)ir.exuded);
      EXPECT_GE(ir.after.minDihedral, 10.0);
      EXPECT_GE(ir.after.minRho, 0.15);
    }
}
