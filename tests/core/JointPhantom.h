#pragma once
// Two vertebra-like blocks at 1.5 mm touching across a partial-volume joint space, for the joint
// gaps' tests: a 700 HU cortical shell one voxel thick around 300 HU cancellous bone, in 40 HU soft
// tissue, side by side along i, with one column of 260 HU between them (above the bone threshold,
// as a disc's rim at this spacing); and a lone thin plate (two voxels of 700 HU) above them.
#include <cstdint>

#include "ScanOf.h"
#include "image/Volume.h"

namespace osteo::test {

inline constexpr int64_t kJointColumn = 23;  // the joint space's voxels: i = 23, inside the blocks' j, k

inline bool inJointBlock(int64_t j, int64_t k) { return j >= 6 && j <= 25 && k >= 6 && k <= 25; }

// Cancellous voxels beside two walls of a block's shell: an inner right-angled edge is a V-shaped
// valley between two bright walls, and may open (solidify fills the bone's inside again).
inline bool innerEdge(int64_t i, int64_t j, int64_t k) {
  const int walls = (i == 5 || i == 21 || i == 25 || i == 41) + (j == 7 || j == 24) + (k == 7 || k == 24);
  return walls >= 2 && inJointBlock(j, k);
}

inline image::FloatVolume twoBlocksAcrossAJoint() {
  Geometry g;
  g.dims = {48, 32, 40};
  g.spacing = {1.5, 1.5, 1.5};
  image::FloatVolume v(g);
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        float hu = 40;
        if (inJointBlock(j, k)) {
          const bool a = i >= 4 && i <= 22, b = i >= 24 && i <= 42;
          const int64_t lo = a ? 4 : 24, hi = a ? 22 : 42;
          if (a || b) hu = (i == lo || i == hi || j == 6 || j == 25 || k == 6 || k == 25) ? 700 : 300;
          if (i == kJointColumn) hu = 260;
        }
        if (k >= 35 && k <= 36 && j >= 6 && j <= 25 && i >= 4 && i <= 42) hu = 700;
        v.at(i, j, k) = hu;
      }
  return v;
}

inline io::Scan jointScan() { return scanOf(twoBlocksAcrossAJoint()); }

}  // namespace osteo::test
