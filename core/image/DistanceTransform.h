#pragma once
// The exact Euclidean distance transform of a voxel mask, in millimetres on an anisotropic grid:
// for every voxel, the squared distance to the nearest voxel of the mask (separable lower envelopes of
// parabolas, one pass per axis, lines in parallel). Voxels with no mask voxel in the grid get
// infinity.
#include <cstdint>
#include <vector>

#include "base/Geometry.h"

namespace osteo::image {

// mask: dims[0] * dims[1] * dims[2] bytes, x fastest; non-zero = feature.
std::vector<float> squaredDistanceMm(const std::vector<uint8_t>& mask, const Index3& dims, const Vec3& spacing);

// Closes `mask` in place by a ball of radiusMm (> 0): dilation, then erosion, from exact distances.
void closeMm(std::vector<uint8_t>& mask, const Index3& dims, const Vec3& spacing, double radiusMm);

}  // namespace osteo::image
