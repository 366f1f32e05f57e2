#include "segmentation/EdgeTrim.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/Parallel.h"
#include "image/Crop.h"

namespace osteo::segmentation {
namespace {

// Replaces each voxel of `a` (a box of n voxels) by the extreme, as `pick` chooses, of the voxels
// within h of it along `axis`.
template <class Pick>
void extremeAlong(std::vector<int16_t>& a, const Index3& n, int axis, int64_t h, Pick pick) {
  if (h == 0) return;
  const int64_t stride = axis == 0 ? 1 : axis == 1 ? n[0] : n[0] * n[1];
  const int64_t len = n[axis], lines = n[0] * n[1] * n[2] / len;
  parallelFor(0, lines, [&](int64_t line) {
    // The line's first voxel: lines run over the two other axes.
    const int64_t first = axis == 0 ? line * n[0] : axis == 1 ? (line % n[0]) + (line / n[0]) * n[0] * n[1] : line;
    std::vector<int16_t> in(static_cast<size_t>(len));
    for (int64_t t = 0; t < len; ++t) in[size_t(t)] = a[size_t(first + t * stride)];
    for (int64_t t = 0; t < len; ++t) {
      int16_t e = in[size_t(t)];
      for (int64_t s = std::max<int64_t>(0, t - h); s <= std::min(len - 1, t + h); ++s) e = pick(e, in[size_t(s)]);
      a[size_t(first + t * stride)] = e;
    }
  });
}

}  // namespace

Result<int64_t> trimEdges(image::LabelVolume& labels, const image::ScanVolume& scan, const EdgeTrimParams& p,
                          const TaskContext& ctx) {
  if (!(p.fraction >= 0 && p.fraction <= 1)) return badInput("trim_edges: fraction must be a number in [0, 1]");
  if (!(p.reachMm >= 0) || !std::isfinite(p.reachMm)) return badInput("trim_edges: reach_mm must be a finite number >= 0");
  if (!(p.depthMm >= 0) || !std::isfinite(p.depthMm)) return badInput("trim_edges: depth_mm must be a finite number >= 0");
  const Geometry& g = labels.geom;
  if (scan.geom.dims != g.dims) return badInput("trim_edges: the scan and the label map are not on one grid");
  const image::Box found = image::boundsOf(labels, [](uint8_t v) { return v != 0; });
  const double finest = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  const int64_t layers = int64_t(std::floor(p.depthMm / finest + 1e-3));
  if (found.holdsNothing() || p.fraction == 0 || layers == 0) return int64_t(0);
  // The bones' box, grown by the neighbourhood's reach so that every label voxel sees all of it.
  Index3 h, lo, n;
  for (int a = 0; a < 3; ++a) {
    h[a] = int64_t(std::floor(p.reachMm / g.spacing[a] + 1e-3));
    lo[a] = std::max<int64_t>(0, found.lo[a] - h[a]);
    n[a] = std::min<int64_t>(g.dims[a] - 1, found.hi[a] + h[a]) - lo[a] + 1;
  }
  auto global = [&](int64_t i, int64_t j, int64_t k) { return g.offset(lo[0] + i, lo[1] + j, lo[2] + k); };
  std::vector<int16_t> darkest(size_t(n[0] * n[1] * n[2]));
  for (int64_t k = 0, o = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) darkest[size_t(o++)] = scan.data[size_t(global(i, j, k))];
  std::vector<int16_t> brightest = darkest;
  for (int a = 0; a < 3; ++a) {
    extremeAlong(darkest, n, a, h[a], [](int16_t x, int16_t y) { return std::min(x, y); });
    extremeAlong(brightest, n, a, h[a], [](int16_t x, int16_t y) { return std::max(x, y); });
    if (ctx.cancelled()) return cancelledError();
  }
  int64_t trimmed = 0;
  for (int64_t layer = 0; layer < layers; ++layer) {
    // Judged all before any is taken off: a layer is the surface as it stood.
    std::vector<int64_t> off;
    for (int64_t k = 0, o = 0; k < n[2]; ++k)
      for (int64_t j = 0; j < n[1]; ++j)
        for (int64_t i = 0; i < n[0]; ++i, ++o) {
          const int64_t v = global(i, j, k);
          if (!labels.data[size_t(v)]) continue;
          const Index3 at{lo[0] + i, lo[1] + j, lo[2] + k};
          if (!image::anyFaceNeighbour(labels, at, [](uint8_t l) { return l == 0; })) continue;
          const double dark = darkest[size_t(o)], span = double(brightest[size_t(o)]) - dark;
          if (span > 0 && (double(scan.data[size_t(v)]) - dark) < p.fraction * span) off.push_back(v);
        }
    for (int64_t v : off) labels.data[size_t(v)] = 0;
    trimmed += int64_t(off.size());
    if (off.empty()) break;
    if (ctx.cancelled()) return cancelledError();
  }
  return trimmed;
}

}  // namespace osteo::segmentation
