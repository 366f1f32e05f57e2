#include "segmentation/Solidify.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/Parallel.h"
#include "image/Crop.h"
#include "image/DistanceTransform.h"

namespace osteo::segmentation {
namespace {

// The label's bounding box grown by `pad` voxels per axis, inside the scan.
struct Box {
  Index3 lo{0, 0, 0}, n{0, 0, 0};
  int64_t count() const { return n[0] * n[1] * n[2]; }
  int64_t at(int64_t i, int64_t j, int64_t k) const { return i + n[0] * (j + n[1] * k); }
};

// Fills, in place, the background of `solid` that cannot be reached from the box's faces lying
// inside the scan (the faces on the scan's edge are closed: there the scan cuts the bone), through
// 6-neighbours in 3D, or 4-neighbours within axial slice `slice` when it is >= 0.
void fillEnclosed(std::vector<uint8_t>& solid, const Box& b, const Index3& dims, int64_t slice) {
  const bool planar = slice >= 0;
  const int64_t plane = b.n[0] * b.n[1];
  const int64_t first = planar ? slice * plane : 0, count = planar ? plane : b.count();
  std::vector<uint8_t> reached(size_t(count), 0);
  std::vector<int64_t> stack;
  auto seed = [&](int64_t o) {  // o: offset in the box
    if (!solid[size_t(o)] && !reached[size_t(o - first)]) {
      reached[size_t(o - first)] = 1;
      stack.push_back(o);
    }
  };
  const int64_t k0 = planar ? slice : 0, k1 = planar ? slice : b.n[2] - 1;
  for (int a = 0; a < (planar ? 2 : 3); ++a)
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? b.lo[a] == 0 : b.lo[a] + b.n[a] == dims[a]) continue;  // the scan's edge
      const int64_t fixed = side == 0 ? 0 : b.n[a] - 1;
      for (int64_t k = k0; k <= k1; ++k)
        for (int64_t j = 0; j < b.n[1]; ++j)
          for (int64_t i = 0; i < b.n[0]; ++i) {
            const Index3 ix{i, j, k};
            if (ix[a] == fixed) seed(b.at(i, j, k));
          }
    }
  while (!stack.empty()) {
    const int64_t o = stack.back();
    stack.pop_back();
    const int64_t i = o % b.n[0], j = (o / b.n[0]) % b.n[1], k = o / plane;
    if (i > 0) seed(o - 1);
    if (i + 1 < b.n[0]) seed(o + 1);
    if (j > 0) seed(o - b.n[0]);
    if (j + 1 < b.n[1]) seed(o + b.n[0]);
    if (!planar) {
      if (k > 0) seed(o - plane);
      if (k + 1 < b.n[2]) seed(o + plane);
    }
  }
  for (int64_t o = first; o < first + count; ++o)
    if (!reached[size_t(o - first)]) solid[size_t(o)] = 1;
}

// seen[o] = 1 where a voxel of `solid` lies behind o along direction d (at o - t d, t >= 1, inside
// the box). Each loop runs the way its axis's component of d points, so o - d comes before o.
void sweepBehind(const std::vector<uint8_t>& solid, const Box& b, const Index3& d, std::vector<uint8_t>& seen) {
  const int64_t step = d[0] + b.n[0] * (d[1] + b.n[1] * d[2]);
  auto range = [&](int a) { return d[a] < 0 ? std::pair<int64_t, int64_t>{b.n[a] - 1, -1} : std::pair<int64_t, int64_t>{0, 1}; };
  const auto [k0, dk] = range(2);
  const auto [j0, dj] = range(1);
  const auto [i0, di] = range(0);
  for (int64_t k = k0; k >= 0 && k < b.n[2]; k += dk)
    for (int64_t j = j0; j >= 0 && j < b.n[1]; j += dj)
      for (int64_t i = i0; i >= 0 && i < b.n[0]; i += di) {
        const int64_t o = b.at(i, j, k);
        const int64_t pi = i - d[0], pj = j - d[1], pk = k - d[2];
        const bool inside = pi >= 0 && pi < b.n[0] && pj >= 0 && pj < b.n[1] && pk >= 0 && pk < b.n[2];
        seen[size_t(o)] = inside && (solid[size_t(o - step)] || seen[size_t(o - step)]);
      }
}

// Fills the background voxels of `solid` with solid on both sides along at least 12 of the 13 lines
// through them. A closed cavity is surrounded along all 13; a cavity's voxel in line with a gap of its
// shell loses one line, a tube's its axis; a dent or fossa, open to a side, loses every line with a
// component that way (nine of the thirteen for an opening facing an axis).
void fillSurrounded(std::vector<uint8_t>& solid, const Box& b) {
  constexpr int kLines = 12;
  std::vector<uint8_t> lines(solid.size(), 0), ahead(solid.size()), behind(solid.size());
  for (int64_t dz = 0; dz <= 1; ++dz)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dx = -1; dx <= 1; ++dx) {
        if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0))) continue;  // one direction of each line
        sweepBehind(solid, b, {dx, dy, dz}, behind);
        sweepBehind(solid, b, {-dx, -dy, -dz}, ahead);
        for (size_t o = 0; o < solid.size(); ++o) lines[o] += behind[o] && ahead[o];
      }
  for (size_t o = 0; o < solid.size(); ++o)
    if (!solid[o] && lines[o] >= kLines) solid[o] = 1;
}

}  // namespace

Result<int64_t> solidify(image::LabelVolume& labels, uint8_t label, const SolidifyParams& p, const TaskContext& ctx) {
  if (label == 0) return badInput("solidify: label 0 is the background");
  if (!(p.closingMm >= 0) || !std::isfinite(p.closingMm)) return badInput("solidify: closing_mm must be a finite number >= 0");
  const Geometry& g = labels.geom;
  const image::Box found = image::boundsOf(labels, [label](uint8_t v) { return v == label; });
  if (found.holdsNothing()) return int64_t(0);
  const Index3 &lo = found.lo, &hi = found.hi;
  Box b;
  for (int a = 0; a < 3; ++a) {
    const int64_t pad = int64_t(std::ceil(p.closingMm / g.spacing[a])) + 1;
    b.lo[a] = std::max<int64_t>(0, lo[a] - pad);
    b.n[a] = std::min<int64_t>(g.dims[a] - 1, hi[a] + pad) - b.lo[a] + 1;
  }
  auto global = [&](int64_t o) {
    const int64_t i = o % b.n[0], j = (o / b.n[0]) % b.n[1], k = o / (b.n[0] * b.n[1]);
    return g.offset(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
  };
  std::vector<uint8_t> solid(size_t(b.count()));
  for (int64_t o = 0; o < b.count(); ++o) solid[size_t(o)] = labels.data[size_t(global(o))] == label;
  // The wrap: the closing (dilation, then erosion) by a ball of closing_mm, from exact distances.
  if (p.closingMm > 0) {
    const float r2 = float(p.closingMm * p.closingMm);
    const std::vector<float> toLabel = image::squaredDistanceMm(solid, b.n, g.spacing);
    std::vector<uint8_t> beyond(solid.size());
    for (size_t o = 0; o < solid.size(); ++o) beyond[o] = toLabel[o] > r2;
    if (ctx.cancelled()) return cancelledError();
    const std::vector<float> toBeyond = image::squaredDistanceMm(beyond, b.n, g.spacing);
    for (size_t o = 0; o < solid.size(); ++o) solid[o] = solid[o] || toBeyond[o] > r2;
  }
  if (ctx.cancelled()) return cancelledError();
  if (p.surroundFill) fillSurrounded(solid, b);
  if (ctx.cancelled()) return cancelledError();
  // The cavities the wrap encloses in 3D, then (optionally) those closed in an axial slice.
  fillEnclosed(solid, b, g.dims, -1);
  if (p.sliceFill) parallelFor(0, b.n[2], [&](int64_t k) { fillEnclosed(solid, b, g.dims, k); });
  // Written into background only, and never against another label.
  int64_t added = 0;
  for (int64_t o = 0; o < b.count(); ++o) {
    if (!solid[size_t(o)]) continue;
    const int64_t go = global(o);
    if (labels.data[size_t(go)] != 0) continue;
    const int64_t i = go % g.dims[0], j = (go / g.dims[0]) % g.dims[1], k = go / (g.dims[0] * g.dims[1]);
    bool nearOther = false;
    const Index3 c{i, j, k};
    for (int a = 0; a < 3 && !nearOther; ++a)
      for (int s : {-1, 1}) {
        Index3 nb = c;
        nb[a] += s;
        if (nb[a] < 0 || nb[a] >= g.dims[a]) continue;
        const uint8_t v = labels.data[size_t(g.offset(nb[0], nb[1], nb[2]))];
        if (v != 0 && v != label) nearOther = true;
      }
    if (nearOther) continue;
    labels.data[size_t(go)] = label;
    ++added;
  }
  return added;
}

}  // namespace osteo::segmentation
