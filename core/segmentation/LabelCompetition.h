#pragma once
// Several bones in one snake run: the bubbles are grouped by the label they carry and each label
// evolves its own region-competition front over the same probability map (one 16-bit copy of it, a
// SpeedField all fronts read). The labels compete: a voxel another label holds (one owner byte per
// voxel) is a barrier (speed -1) to every other front, so one bone cannot grow
// into its neighbour across a joint. With more than one label the fronts evolve side by side, one
// thread each, and meet every kRound iterations, where the barriers are renewed (deterministic: each
// front sees the others only as they were at the last meeting). A voxel two fronts still both claim
// goes to the one it lies deeper inside.
// With one label it is exactly one RegionCompetition.
#include <functional>
#include <memory>
#include <vector>

#include "segmentation/OwnerMap.h"
#include "segmentation/RegionCompetition.h"
#include "segmentation/SpeedField.h"

namespace osteo::segmentation {

class LabelCompetition {
 public:
  // `label`: the value of bubbles that carry none (0). The map (or a scan region: the map on its box,
  // `shift` its first voxel) and shift as RegionCompetition's.
  static Result<std::unique_ptr<LabelCompetition>> create(SpeedSource speed, const SnakeParams& p,
                                                          const Index3& shift, uint8_t label);
  static constexpr int kRound = 10;

  // The labels on a box around every front's inside (to a few voxels) and the box's first voxel on
  // the caller's grid: what a live view needs, without a map of the whole grid each time.
  struct Around {
    image::LabelVolume map;
    Index3 first{0, 0, 0};
  };
  // Called after every iteration (one label) or every meeting (several) with the status so far and a
  // way to make the current labels around the bones; false pauses the run as RegionCompetition's
  // hook does.
  using Hook = std::function<bool(const SnakeStatus& running, const std::function<Around()>& labels)>;
  Result<SnakeStatus> run(int iterations, TaskContext& ctx, const Hook& hook = {});
  void rewind();
  SnakeStatus status() const;
  // Label values where bone, 0 elsewhere, on the caller's grid; or only around the bones.
  image::LabelVolume labels() const;
  Around labelsAround() const;
  const std::vector<uint8_t>& values() const { return values_; }  // the competing labels, ascending
  int64_t contested() const { return contested_; }  // voxels two fronts claimed at the last labels()
  // The bubbles (indices into the parameters' bubbles) with no voxel of bone in them: the map is at
  // or below 0 throughout the sphere, so the front shrinks away at once and its label grows nothing
  // from there. A user who clicked the marrow or a gap beside the bone is told which.
  const std::vector<size_t>& bubblesOffBone() const { return offBone_; }

 private:
  LabelCompetition() = default;
  // The owner map from where the fronts are now, and each live front told where it changed.
  void renewBarriers(const std::vector<char>& alive);
  std::vector<uint8_t> values_;
  std::vector<std::unique_ptr<RegionCompetition>> fronts_;  // one per value
  // With several fronts, who holds each voxel (at the last meeting). Every front reads it; a voxel
  // another holds is a barrier to it.
  std::unique_ptr<OwnerMap> owners_;
  image::LabelVolume labelsOn(const image::Box& box) const;
  bool barriersValid_ = false;  // renewed once since the start or the last rewind: later renewals may be local
  mutable int64_t contested_ = 0;
  std::vector<size_t> offBone_;
};

// The labels a bubble on bone seeded (bubbles carrying none: `defaultLabel`) that `grown`, the run's
// labels, lacks: each contour shrank away (bubbles wider than the cortex they sit on, or a cortex
// thinner than the curvature weight lets a contour hold). Bubbles on no bone (`offBone`) are
// reported as such, not here.
std::vector<uint8_t> labelsGrownNothing(const image::LabelVolume& grown, const std::vector<Bubble>& bubbles,
                                        const std::vector<size_t>& offBone, uint8_t defaultLabel);

}  // namespace osteo::segmentation
