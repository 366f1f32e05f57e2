#pragma once
// The reference's surface recipes (Table 7.1) from a label map, with their parameters as defaults
// (Tables 9.6, 9.7): SMOOTH for visualisation; SDS = smooth -> decimate -> smooth and
// SQCS = smooth -> quadric clustering -> smooth for volume meshing. Every recipe then remeshes
// isotropically to the tet size (Remesh.h) and is validated, and repaired where it fails, so TetGen
// gets a watertight surface that does not intersect itself. Smoothing and decimation are bounded
// in voxels (Smoothing.h, Simplification.h), so thin walls survive the reference's 500 iterations.
// Every stage records elements, nodes and memory (Table 9.8) and its time; the result states its
// volume against the label's voxel volume and its distance to the iso-surface.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/EnumJson.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "base/Params.h"
#include "surface/LabelTopology.h"
#include "surface/Remesh.h"
#include "surface/Repair.h"
#include "surface/Simplification.h"
#include "surface/Smoothing.h"

namespace osteo::surface {

enum class SurfaceRecipeKind { Smooth, Sds, Sqcs };
inline constexpr std::array<std::pair<SurfaceRecipeKind, const char*>, 3> kRecipeNames{
    {{SurfaceRecipeKind::Smooth, "smooth"}, {SurfaceRecipeKind::Sds, "sds"}, {SurfaceRecipeKind::Sqcs, "sqcs"}}};
inline void to_json(nlohmann::json& j, SurfaceRecipeKind k) { enumToJson(j, k, kRecipeNames); }
inline void from_json(const nlohmann::json& j, SurfaceRecipeKind& k) { enumFromJson(j, k, kRecipeNames); }

struct SurfaceParams {
  static constexpr const char* kStage = "surface";
  static constexpr int kVersion = 3;
  static constexpr double kLargestPieceOnly = 1e12;  // mm^3: what versions 1 and 2 did
  int label = 6;            // label value meshed
  std::vector<int> labels;  // several bones, each its own body (empty: `label` alone)
  SurfaceRecipeKind recipe = SurfaceRecipeKind::Sds;
  double minPieceMm3 = 500;      // a bone cut in pieces (by the scan's edge) keeps pieces this large
  TopologyParams topology;       // the label's voxels made fit for marching cubes
  SmoothParams smooth;           // the first smoothing (Tables 9.6, 9.7); the second as well, but
  int smooth2Iterations = 500;   // with this many iterations (SDS, SQCS)
  DecimateParams decimate;       // SDS (Table 9.6)
  ClusterParams cluster;         // SQCS (Table 9.7)
  RepairParams repair;
  RemeshParams remesh;
  template <class V>
  void visit(V& v) {
    // The stages' own declarations, under the recipe's names.
    static constexpr std::array<FieldName, 2> kSmooth{{{"method", "smooth_method"}, {"iterations", "smooth_iterations"}}};
    static constexpr std::array<FieldName, 2> kRepair{
        {{"max_displacement", "max_repair_displacement"}, {"max_hole_edges", "max_repair_hole_edges"}}};
    v("label", label, Range{1, 255}, "Label value to mesh");
    v("labels", labels, kAny, "Several label values, each meshed as its own body (empty = label)");
    v("recipe", recipe, kAny, "smooth, sds (smooth-decimate-smooth) or sqcs (smooth-cluster-smooth)");
    v("min_piece_mm3", minPieceMm3, Range{0, kLargestPieceOnly},
      "Pieces of the label apart from its largest (a bone the scan's edge cut in two) are meshed too when they "
      "enclose at least this much, mm^3; smaller fragments are left out");
    topology.visit(v);
    visitRenamed(smooth, v, kSmooth);
    v("smooth2_iterations", smooth2Iterations, Range{0, 10000}, "Iterations of the second smoothing (SDS, SQCS)");
    decimate.visit(v);
    cluster.visit(v);
    visitRenamed(repair, v, kRepair);
    remesh.visit(v);
  }
  // Version 1 made the iso-surface of the label's voxels as they were, versions 1 and 2 meshed the
  // label's largest piece alone: their recipes replay as they ran.
  void upgradeFrom(int version) {
    if (version < 2) topology = {false, 0};
    if (version < 3) minPieceMm3 = kLargestPieceOnly;
  }
};

// How far the final surface is from the label: volume against the voxel count (of the part kept:
// fragments smaller than min_piece_mm3 are left out, keptPercent says how much remains),
// and the distance of the final surface's nodes to the iso-surface (and back), in voxels of the
// smallest spacing.
struct ShapeFigures {
  double labelVolumeMm3 = 0, volumeMm3 = 0, volumeErrorPercent = 0;
  double p95DistanceVoxels = 0, maxDistanceVoxels = 0;
  double keptPercent = 100;
};

struct SurfaceStage {
  std::string name;  // isosurface, smooth, decimate, quadric_clustering, smooth2, repair
  SurfaceStats stats;
  double seconds = 0;
  double volumeMm3 = 0;
};

struct SurfaceResult {
  Surface iso;       // the iso-surface, for side-by-side views
  Surface smoothed;  // after the first smoothing
  Surface final;     // the recipe's result (repaired unless SMOOTH)
  std::vector<SurfaceStage> stages;
  RepairReport repair;
  bool repaired = false;
  TopologyReport topology;
  RemeshReport remesh;
  ShapeFigures shape;
  int64_t droppedTriangles = 0;  // iso-surface triangles of the fragments left out
  int pieces = 1;                // the label's pieces meshed
  // A recipe that failed: the stage that failed (isosurface ... repair; "bodies" where two bodies
  // cross), its error, `final` the surface that stage was given, and the triangles of it that fail
  // validation (or cross the other body), for the workstation to show where it failed.
  std::string failedStage, failure;
  std::vector<int32_t> offending;
  bool failed() const { return !failedStage.empty(); }
};

// tetSizeMm: the TetGen size L that follows, the remeshing target when remesh_edge_mm is 0. When it
// fails (other than cancelled), `failed` (if given) gets the result as far as it got.
Result<SurfaceResult> runSurfaceRecipe(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx,
                                       double tetSizeMm = 0, SurfaceResult* failed = nullptr);
nlohmann::json toJson(const SurfaceResult& r);

// Several bones in one run: one closed body per label of p.labels (or p.label alone). Where two of
// them touch or nearly touch, each one's voxels within a voxel of the other (two for SQCS, whose
// clustering moves nodes further) are left out of its surface, so smoothing cannot make them overlap; the final surfaces are then checked against each
// other exactly, and a crossing is an error naming the two labels. When it fails, `failed` (if given)
// gets the bodies made, the one that failed last (or, for a crossing, every body, the crossing
// triangles its offending ones).
using LabelSurfaces = std::vector<std::pair<int, SurfaceResult>>;
struct BodiesReport {
  int64_t contactVoxels = 0;  // voxels left out where bodies touch
  int64_t crossings = 0;      // triangle pairs of different bodies that meet (0 when returned)
};
Result<LabelSurfaces> runSurfaceRecipes(const image::LabelVolume& labels, const SurfaceParams& p, const TaskContext& ctx,
                                        double tetSizeMm = 0, BodiesReport* report = nullptr,
                                        LabelSurfaces* failed = nullptr);
nlohmann::json toJson(const LabelSurfaces& r, const BodiesReport& report);

// All bodies as one surface (for STL, PLY, OBJ): the triangles of each, nodes renumbered.
Surface mergedSurface(const LabelSurfaces& r);

}  // namespace osteo::surface
