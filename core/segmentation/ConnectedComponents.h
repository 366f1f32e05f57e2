#pragma once
// Connected components (6-connectivity) of one label: keep the largest, or drop the islands under a
// size. Removed voxels become background (0).
#include <cstdint>
#include <vector>

#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::segmentation {

struct ComponentsParams {
  static constexpr const char* kStage = "components";
  static constexpr int kVersion = 1;
  bool keepLargest = true;   // keep only the largest component
  int64_t minVoxels = 0;     // otherwise: remove components smaller than this
  template <class V>
  void visit(V& v) {
    v("keep_largest", keepLargest, kAny, "Keep only the largest connected component");
    v("min_voxels", minVoxels, Range{0, 1e12}, "Remove components with fewer voxels (if not keep_largest)");
  }
};

// Component sizes of `label` in voxels, largest first, and the per-voxel component id (0 = none).
struct Components {
  std::vector<int64_t> sizes;  // sizes[id - 1]
  std::vector<int32_t> ids;
};
Components labelComponents(const image::LabelVolume& labels, uint8_t label);

// Returns the number of voxels removed.
int64_t cleanComponents(image::LabelVolume& labels, uint8_t label, const ComponentsParams& p);

}  // namespace osteo::segmentation
