#pragma once
// Mesh simplification (reference ch. 7):
//  - decimate: quadric-error edge collapses to a reduction target on OpenMesh's half-edge mesh
//    (topology preserved), refusing collapses that turn a triangle's normal by more than the feature
//    angle, make a triangle longer than max_aspect times its height (needles), or leave any removed
//    node further than max_distance voxels from the result (OpenMesh's normal-flip, aspect-ratio and
//    Hausdorff modules). The target is a goal: it stops early rather than break one of these;
//  - quadric clustering: one vertex per cell of a divisions^3 grid, placed by the quadric error
//    (vtkQuadricClustering); its output is not always manifold, so SQCS repairs it afterwards. The
//    grid spans the surface's bounding box and its cells are kept at least 0.2 voxel wide: finer
//    cells merge nothing, and vtkQuadricClustering stores every cell (250^3 of them cost 1.4 GB and
//    6 s on a 1,000-triangle patella).
#include <array>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "base/Params.h"
#include "surface/Surface.h"

namespace osteo::surface {

struct DecimateParams {
  static constexpr const char* kStage = "decimate";
  static constexpr int kVersion = 1;
  double reduction = 0.75;    // fraction of triangles to remove, reference Table 9.6
  double featureAngle = 15;   // degrees: the largest normal change one collapse may cause
  double maxAspect = 5;       // longest edge / height of any triangle a collapse makes
  double maxDistance = 0.5;   // voxels: Hausdorff bound of the removed nodes to the result
  template <class V>
  void visit(V& v) {
    v("reduction", reduction, Range{0, 0.99}, "Target reduction (fraction of triangles removed)");
    v("feature_angle", featureAngle, Range{1, 180}, "Largest triangle normal change per collapse, degrees");
    v("max_aspect", maxAspect, Range{1.5, 1000}, "Largest triangle aspect ratio (edge / height) made");
    v("max_distance", maxDistance, Range{0.01, 100}, "Largest distance of a removed node, in voxels");
  }
};

struct ClusterParams {
  static constexpr const char* kStage = "quadric_clustering";
  static constexpr int kVersion = 1;
  std::array<int, 3> divisions{250, 250, 250};  // reference Table 9.7
  template <class V>
  void visit(V& v) {
    v("divisions", divisions, kAny, "Grid divisions along x, y, z");
  }
};

// voxelMm: the label map's smallest spacing, the unit of maxDistance.
Result<Surface> decimate(const Surface& in, const DecimateParams& p, const TaskContext& ctx, double voxelMm = 1.0);
Result<Surface> quadricCluster(const Surface& in, const ClusterParams& p, const TaskContext& ctx, double voxelMm);

}  // namespace osteo::surface
