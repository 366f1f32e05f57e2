#pragma once
// Before a stage runs, the memory it will hold at its peak, estimated from its working grid, is
// checked against what the machine has free, so that a whole scan that cannot fit stops at once
// with a message instead of swapping or being killed halfway. Bytes per voxel of the working grid,
// measured with segment_bench on vhf-knee (peak resident memory over the grid's voxels):
//   filters, contrast stretch and intensity region 4 (in place: the float image; a 3D Wiener filter
//   12, one block), classifier 24 (its features), region competition 4 with our narrow band (the
//   map becoming 16-bit forces, then those and the labels; whole 512 x 512 x 350 volume, four bones:
//   390 MB with the process's 40) and 8 + 24 per competing label with ITK's sparse field (9,310 MB),
//   clean-up stages 8 (a distance map and masks).
// Mesh stages are bounded by their element caps instead.
#include <cstdint>

#include "base/Result.h"
#include "pipeline/Recipe.h"

namespace osteo::pipeline {

// 0 for stages not estimated.
int64_t stageMemoryEstimate(const Stage& s, int64_t voxels);

// An error naming the stage, the estimate and what is free when the estimate exceeds `available`
// (bytes; <= 0: unknown, nothing is checked).
Status checkStageMemory(const Stage& s, int64_t voxels, int64_t available);

}  // namespace osteo::pipeline
