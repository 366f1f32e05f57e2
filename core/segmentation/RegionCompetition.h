#pragma once
// Region-competition snake (reference ch. 6, eq. 6.1; ITK-SNAP's region competition mode):
//   d phi / dt = -(alpha * P(x) - beta * kappa) |grad phi|  (+ gamma * grad P . grad phi)
// P = the bone probability map in [-1, 1], kappa = mean curvature, NOT scaled by P (ITK's shape
// detection filter scales it, which anti-smooths where P < 0). Solved by our narrow band (the default)
// or ITK's sparse-field level set.
// A session is resumable: run N iterations, look, run more, or rewind to the bubbles.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/EnumJson.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Crop.h"
#include "image/Volume.h"
#include "base/Params.h"
#include "segmentation/Bubble.h"

namespace osteo::segmentation {

// Our narrow band (segmentation/NarrowBand: every core, the default), or ITK's sparse field (one
// thread, for comparison). ITK's parallel sparse field is not offered: Debian's build crashes in it
// and it was not faster.
enum class LevelSetSolver { SparseField, NarrowBand };
inline constexpr std::array<std::pair<LevelSetSolver, const char*>, 2> kSolverNames{
    {{LevelSetSolver::SparseField, "sparse_field"}, {LevelSetSolver::NarrowBand, "narrow_band"}}};
inline void to_json(nlohmann::json& j, LevelSetSolver s) { enumToJson(j, s, kSolverNames); }
inline void from_json(const nlohmann::json& j, LevelSetSolver& s) { enumFromJson(j, s, kSolverNames); }

struct SnakeParams {
  static constexpr const char* kStage = "region_competition";
  static constexpr int kVersion = 1;
  std::vector<Bubble> bubbles;  // seeds, voxel indices of the full scan
  // And seeds in world millimetres {x, y, z, radius}, which transfer to another scan of the same
  // patient position: placed at the nearest voxel of the scan the recipe runs on.
  std::vector<BubbleMm> bubblesMm;
  double propagation = 1.0;     // alpha, balloon weight (reference Table 9.7: 1; femur, patella: 3)
  double curvature = 0.2;       // beta, smoothing weight (Table 9.7)
  double advection = 0.0;       // gamma, pull along grad P (Table 9.7: 0)
  // ITK-SNAP's advanced mode: each force weighted by |P|^n (defaults: plain region competition)
  double propagationExponent = 1, curvatureExponent = 0, advectionExponent = 1;
  int iterations = 300;         // maximum iterations
  double convergence = 0.0;     // stop once fewer voxels than this cross the contour per iteration (0 = never)
  LevelSetSolver solver = LevelSetSolver::NarrowBand;
  template <class V>
  void visit(V& v) {
    v("bubbles", bubbles, kAny, "Spherical seeds: centre voxel index, radius (mm) and optionally the label they grow");
    v("bubbles_mm", bubblesMm, kAny, "Spherical seeds in world mm: x, y, z, radius and optionally the label");
    v("propagation", propagation, Range{-100, 100}, "Propagation (balloon) weight alpha");
    v("curvature", curvature, Range{0, 100}, "Curvature (smoothing) weight beta");
    v("advection", advection, Range{0, 100}, "Advection weight gamma");
    v("propagation_exponent", propagationExponent, Range{0, 10}, "Exponent n of |P|^n weighting the propagation");
    v("curvature_exponent", curvatureExponent, Range{0, 10}, "Exponent n of |P|^n weighting the curvature (0 = unweighted)");
    v("advection_exponent", advectionExponent, Range{0, 10}, "Exponent n of |P|^n in the advected field");
    v("iterations", iterations, Range{0, 100000}, "Maximum number of iterations");
    v("convergence", convergence, Range{0, 1e9},
      "Voxels crossing the contour per iteration below which evolution stops (0 = never)");
    v("solver", solver, kAny, "Level-set solver: narrow_band (ours, every core) or sparse_field (ITK's, one thread)");
  }
};

struct SnakeStatus {
  int iterations = 0;      // total since the bubbles
  double rmsChange = 0;    // ITK's RMS change of phi over the active layer, last iteration
  double movedVoxels = 0;  // voxels that crossed the contour per iteration, over the last chunk
  bool converged = false;
};

class NarrowBand;
class OwnerMap;
class SpeedField;

class RegionCompetition {
 public:
  // speed: the probability map on the working grid; `shift` = the grid's first voxel in scan indices.
  static Result<std::unique_ptr<RegionCompetition>> create(image::FloatVolume speed, const SnakeParams& p,
                                                           const Index3& shift);
  // The same over forces several fronts share (LabelCompetition), made from p's weights.
  static Result<std::unique_ptr<RegionCompetition>> create(std::shared_ptr<const SpeedField> speed, const SnakeParams& p,
                                                           const Index3& shift);
  ~RegionCompetition();
  static constexpr int kConvergenceChunk = 10;  // iterations between convergence tests

  // Called after every iteration with the session's iteration count and that iteration's RMS
  // change; mask(), value() and extent() give the running contour meanwhile. Returning false ends
  // the run after that iteration with its state kept: a pause. The run then reports fewer iterations.
  using IterationHook = std::function<bool(int iterations, double rmsChange)>;
  Result<SnakeStatus> run(int iterations, TaskContext& ctx, const IterationHook& hook = {});
  void rewind();  // back to the bubbles, exactly
  // Other fronts: where a voxel's owner (on the caller's grid) is neither 0 nor `self`, another
  // label holds it and its speed becomes -1: it pushes this front back. The map is read while the
  // front runs; its owner writes it only between runs or at meetings and then calls ownersChanged
  // with the voxels it wrote (offsets; nullptr: any). nullptr owners lifts it.
  void setOwners(const OwnerMap* owners, uint8_t self);
  void ownersChanged(const std::vector<int64_t>* voxels);
  // From now on the voxels that cross the contour are kept (our narrow band only): takeFlips gives
  // those since its last call (offsets on the caller's grid, in a fixed order), or nothing where
  // the solver cannot say (ITK's, or rewound since the last call).
  void recordFlips();
  std::optional<std::vector<int64_t>> takeFlips();
  const SnakeStatus& status() const { return status_; }
  image::LabelVolume mask() const;  // 1 where phi <= 0, on the caller's grid
  // Every voxel of the caller's grid inside the contour and on `map` (a box of the grid whose first
  // voxel is `first`): there map becomes `code` where it was 0, and OwnerMap::kSeveral where
  // another code was (OwnerMap::claimed).
  void addClaims(image::LabelVolume& map, const Index3& first, uint8_t code) const;
  void addClaims(OwnerMap& map, uint8_t code) const;  // the same on an owner map of the grid
  // A box of the caller's grid that holds every voxel inside the contour (to a few voxels; hi < lo
  // when there is none).
  image::Box extent() const;
  float value(int64_t v) const;  // phi at voxel v of the caller's grid
  const Geometry& grid() const { return inner_; }
  static constexpr int64_t kPad = 2;
  // Level-set memory of our narrow band: the blocks its band holds (ITK's: its full volume).
  int64_t levelSetBytes() const;

 private:
  RegionCompetition() = default;
  template <class F>
  void forEachInside(F f) const;  // f(i, j, k) for every voxel of the caller's grid inside the contour
  Geometry inner_, padded_;  // the caller's grid, and it padded by kPad voxels
  Index3 padShift_{0, 0, 0};  // the padded grid's first voxel in scan indices (the bubbles' frame)
  std::shared_ptr<const SpeedField> speed_;
  bool recordFlips_ = false, rewound_ = false;
  SnakeParams params_;
  SnakeStatus status_;
  std::unique_ptr<NarrowBand> band_;  // ours, or
  struct Itk;                          // ITK's sparse field over a full level set
  std::unique_ptr<Itk> itk_;
  const OwnerMap* owners_ = nullptr;
  uint8_t self_ = 0;
  void buildItk();
  Result<SnakeStatus> runNarrowBand(int iterations, TaskContext& ctx, const IterationHook& hook);
};

}  // namespace osteo::segmentation
