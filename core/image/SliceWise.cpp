#include "image/SliceWise.h"

#include <algorithm>
#include <atomic>

#include "base/Parallel.h"

namespace osteo::image {
namespace {
// In-plane axes (u, v) for a slice normal to `axis`, in increasing voxel-axis order.
std::array<int, 2> inPlaneAxes(int axis) {
  if (axis == 0) return {1, 2};
  if (axis == 1) return {0, 2};
  return {0, 1};
}
}  // namespace

FloatVolume extractSlice(const FloatVolume& vol, int axis, int64_t index) {
  const auto [ua, va] = inPlaneAxes(axis);
  Geometry g;
  g.dims = {vol.geom.dims[ua], vol.geom.dims[va], 1};
  g.spacing = {vol.geom.spacing[ua], vol.geom.spacing[va], vol.geom.spacing[axis]};
  FloatVolume s(g);
  Index3 ix{0, 0, 0};
  ix[axis] = index;
  for (int64_t v = 0; v < g.dims[1]; ++v) {
    ix[va] = v;
    for (int64_t u = 0; u < g.dims[0]; ++u) {
      ix[ua] = u;
      s.data[u + g.dims[0] * v] = vol.at(ix[0], ix[1], ix[2]);
    }
  }
  return s;
}

void insertSlice(FloatVolume& vol, int axis, int64_t index, const FloatVolume& slice) {
  const auto [ua, va] = inPlaneAxes(axis);
  Index3 ix{0, 0, 0};
  ix[axis] = index;
  for (int64_t v = 0; v < slice.geom.dims[1]; ++v) {
    ix[va] = v;
    for (int64_t u = 0; u < slice.geom.dims[0]; ++u) {
      ix[ua] = u;
      vol.at(ix[0], ix[1], ix[2]) = slice.data[u + slice.geom.dims[0] * v];
    }
  }
}

namespace {

// Slices per slab: four times the reach at least, so that no more than half of each block is the
// overlap filtered twice.
int64_t slabSlices(int64_t reach) { return std::max<int64_t>(32, 4 * reach); }

}  // namespace

Result<FloatVolume> applyInPlane(FloatVolume in, Plane plane, const BlockFilter& filter, TaskContext& ctx,
                                 int64_t reach) {
  const int axis = normalAxis(plane);
  const int64_t nz = in.geom.dims[2], slab = slabSlices(reach);
  if (axis < 0 && (reach < 0 || nz <= slab + 2 * reach)) {
    const Geometry g = in.geom;
    FloatVolume out = filter(std::move(in), true, ctx);
    if (ctx.cancelled()) return cancelledError();
    out.geom = g;
    return out;
  }
  if (axis < 0) {
    const size_t plane = size_t(in.geom.dims[0] * in.geom.dims[1]);
    std::vector<float> below;  // the original slices under the slab being made (already overwritten)
    for (int64_t z0 = 0; z0 < nz; z0 += slab) {
      const int64_t z1 = std::min(nz, z0 + slab), lo = std::max<int64_t>(0, z0 - reach), hi = std::min(nz, z1 + reach);
      FloatVolume block;
      block.geom = in.geom;
      block.geom.dims[2] = hi - lo;
      block.data.reserve(size_t(hi - lo) * plane);
      block.data.assign(below.begin(), below.end());
      block.data.insert(block.data.end(), in.data.begin() + ptrdiff_t(size_t(z0) * plane), in.data.begin() + ptrdiff_t(size_t(hi) * plane));
      const FloatVolume out = filter(std::move(block), true, ctx);
      if (ctx.cancelled()) return cancelledError();
      const int64_t next = std::max<int64_t>(0, z1 - reach);  // the next slab's first slice below it
      below.assign(in.data.begin() + ptrdiff_t(size_t(next) * plane), in.data.begin() + ptrdiff_t(size_t(z1) * plane));
      std::copy(out.data.begin() + ptrdiff_t(size_t(z0 - lo) * plane), out.data.begin() + ptrdiff_t(size_t(z1 - lo) * plane),
                in.data.begin() + ptrdiff_t(size_t(z0) * plane));
      ctx.progress(double(z1) / double(nz));
    }
    return in;
  }
  // Slice by slice in place: each slice is read and written back by one thread and no other slice
  // reads it, so the volume is filtered without a second one.
  const int64_t n = in.geom.dims[axis];
  std::atomic<int64_t> done{0};
  parallelFor(0, n, [&](int64_t s) {
    if (ctx.cancelled()) return;
    insertSlice(in, axis, s, filter(extractSlice(in, axis, s), false, ctx));
    ctx.progress(double(++done) / double(n));
  });
  if (ctx.cancelled()) return cancelledError();
  return in;
}

void forEachSlab(const FloatVolume& in, int64_t reach,
                 const std::function<bool(const FloatVolume& block, int64_t first, int64_t count)>& visit) {
  const int64_t nz = in.geom.dims[2], slab = slabSlices(reach);
  const size_t plane = size_t(in.geom.dims[0] * in.geom.dims[1]);
  for (int64_t z0 = 0; z0 < nz; z0 += slab) {
    const int64_t z1 = std::min(nz, z0 + slab), lo = std::max<int64_t>(0, z0 - reach), hi = std::min(nz, z1 + reach);
    FloatVolume block;
    block.geom = in.geom;
    block.geom.dims[2] = hi - lo;
    block.data.assign(in.data.begin() + ptrdiff_t(size_t(lo) * plane), in.data.begin() + ptrdiff_t(size_t(hi) * plane));
    if (!visit(block, z0 - lo, z1 - z0)) return;
  }
}

}  // namespace osteo::image
