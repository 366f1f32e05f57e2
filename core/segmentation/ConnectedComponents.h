#pragma once
// Connected components (6-connectivity) of one label: keep the largest (and those the user seeded),
// or drop the islands under a size. Removed voxels become background (0).
#include <cstdint>
#include <functional>
#include <vector>

#include "base/Params.h"
#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::segmentation {

struct ComponentsParams {
  static constexpr const char* kStage = "components";
  static constexpr int kVersion = 2;
  bool keepLargest = true;   // keep only the largest component
  // With keepLargest, also each component that holds a bubble of its label: a thin bone that the
  // partial volume cuts in two (a scapula's blade at 1.5 mm) is one bone the user seeded twice.
  bool keepSeeded = true;
  int64_t minVoxels = 0;     // otherwise: remove components smaller than this
  std::vector<int> labels;   // the labels cleaned; empty: every label
  template <class V>
  void visit(V& v) {
    v("keep_largest", keepLargest, kAny, "Keep only the largest connected component");
    v("keep_seeded", keepSeeded, kAny, "With keep_largest, also keep every component that holds a bubble of its label");
    v("min_voxels", minVoxels, Range{0, 1e12}, "Remove components with fewer voxels (if not keep_largest)");
    v("labels", labels, kAny, "The label values cleaned (empty: every label)");
  }
  // Version 1 kept the largest component only: its recipes replay as they ran.
  void upgradeFrom(int version) {
    if (version < 2) keepSeeded = false;
  }
};

// Component sizes of `label` in voxels, largest first, and the per-voxel component id (0 = none).
struct Components {
  std::vector<int64_t> sizes;  // sizes[id - 1]
  std::vector<int32_t> ids;
};
Components labelComponents(const image::LabelVolume& labels, uint8_t label);

// One component of a label, as keepComponents weighs it.
struct ComponentInfo {
  int64_t size = 0;        // voxels
  int64_t largest = 0;     // the largest component's size
  bool isLargest = false;  // this is the largest (the first found of that size)
  bool seeded = false;     // it holds one of the seeds
};
using KeepComponent = std::function<bool(const ComponentInfo&)>;
// The components of `label` that `keep` refuses become background, without a component id per
// voxel (a bit marks what was found). Returns the voxels removed. `seeds`: voxel offsets.
int64_t keepComponents(image::LabelVolume& labels, uint8_t label, const KeepComponent& keep, std::vector<int64_t> seeds = {});

// Returns the number of voxels removed. `seeds`: voxel offsets of the label's bubble centres, whose
// components are kept too when p.keepSeeded.
int64_t cleanComponents(image::LabelVolume& labels, uint8_t label, const ComponentsParams& p,
                        const std::vector<int64_t>& seeds = {});
// Each label p.labels names (every one if none), with the seeds seedsOf(label) gives; the voxels removed.
Result<int64_t> cleanLabels(image::LabelVolume& labels, const ComponentsParams& p,
                            const std::function<std::vector<int64_t>(uint8_t)>& seedsOf);

}  // namespace osteo::segmentation
