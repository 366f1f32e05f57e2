#pragma once
// Mesh simplification (reference ch. 7):
//  - decimate: vertex removal to a reduction target with a feature angle (vtkDecimatePro, ParaView's
//    Decimate), topology preserved so a closed surface stays closed;
//  - quadric clustering: one vertex per cell of a divisions^3 grid, placed by the quadric error
//    (vtkQuadricClustering); its output is not always manifold, so SQCS repairs it afterwards.
#include <array>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "pipeline/Params.h"
#include "surface/Surface.h"

namespace osteo::surface {

struct DecimateParams {
  static constexpr const char* kStage = "decimate";
  static constexpr int kVersion = 1;
  double reduction = 0.75;    // fraction of triangles to remove, reference Table 9.6
  double featureAngle = 15;   // degrees
  template <class V>
  void visit(V& v) {
    v("reduction", reduction, pipeline::Range{0, 0.99}, "Target reduction (fraction of triangles removed)");
    v("feature_angle", featureAngle, pipeline::Range{0, 180}, "Feature angle in degrees");
  }
};

struct ClusterParams {
  static constexpr const char* kStage = "quadric_clustering";
  static constexpr int kVersion = 1;
  std::array<int, 3> divisions{250, 250, 250};  // reference Table 9.7
  template <class V>
  void visit(V& v) {
    v("divisions", divisions, pipeline::kAny, "Grid divisions along x, y, z");
  }
};

Result<Surface> decimate(const Surface& in, const DecimateParams& p, const TaskContext& ctx);
Result<Surface> quadricCluster(const Surface& in, const ClusterParams& p, const TaskContext& ctx);

}  // namespace osteo::surface
