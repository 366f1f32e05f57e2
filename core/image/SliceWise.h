#pragma once
// Runs a volume filter slice by slice along a plane, or once in 3D. Slices run in parallel, one
// per worker thread; in 3D the filter itself is told it may use the threads.
#include <functional>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Plane.h"
#include "image/Volume.h"

namespace osteo::image {

// A filter over a block of voxels. A 2D slice arrives as a block one voxel thick, so the filter's
// neighbourhood must collapse along any axis of extent 1. `threaded`: the filter may use parallelFor.
// A filter polls ctx.cancelled() between passes and may return early; the result is then dropped.
// The block is the filter's: one that works in place returns it, sparing a block-sized copy.
using BlockFilter = std::function<FloatVolume(FloatVolume block, bool threaded, const TaskContext& ctx)>;

// The volume given is filtered in place (move it in to spare a copy): slice-wise slice by slice; in
// 3D slab by slab when a voxel's result depends on voxels no farther than `reach` (each slab is
// filtered with `reach` slices more either side and only its own slices kept: the same values as
// the whole volume at once, in a fraction of the memory), else as one block (reach < 0).
Result<FloatVolume> applyInPlane(FloatVolume in, Plane plane, const BlockFilter& filter, TaskContext& ctx,
                                 int64_t reach = -1);

// Calls visit(block, first, count) for consecutive slabs along z while it returns true: the block
// holds a slab's `count` slices from its slice `first`, with up to `reach` slices more either side, so
// that a filter of that reach gives the slab's own slices the values it would give them in the whole
// volume.
void forEachSlab(const FloatVolume& in, int64_t reach,
                 const std::function<bool(const FloatVolume& block, int64_t first, int64_t count)>& visit);

// Copies slice `index` normal to `axis` into a block whose third axis has extent 1; and back.
FloatVolume extractSlice(const FloatVolume& vol, int axis, int64_t index);
void insertSlice(FloatVolume& vol, int axis, int64_t index, const FloatVolume& slice);

}  // namespace osteo::image
