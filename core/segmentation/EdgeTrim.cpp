#include "segmentation/EdgeTrim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "base/Median.h"
#include "base/Parallel.h"
#include "image/Crop.h"
#include "segmentation/LabelTable.h"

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
  const bool tissues = p.scale == "tissues";
  if (!tissues && p.scale != "extremes") return badInput("trim_edges: scale must be extremes or tissues, not '" + p.scale + "'");
  auto chosen = labelsChosen(labels, p.labels, p.kStage);
  if (!chosen) return chosen.error();
  std::array<bool, 256> trims{};
  for (uint8_t l : *chosen) trims[l] = true;
  const Geometry& g = labels.geom;
  if (scan.geom.dims != g.dims) return badInput("trim_edges: the scan and the label map are not on one grid");
  const image::Box found = image::boundsOf(labels, [&](uint8_t v) { return v != 0 && trims[v]; });
  const double finest = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  const int64_t layers = int64_t(std::floor(p.depthMm / finest + 1e-3));
  if (found.holdsNothing() || p.fraction == 0 || layers == 0) return int64_t(0);
  // The bones' box, grown by the neighbourhood's reach so that every label voxel sees all of it.
  Index3 h;
  for (int a = 0; a < 3; ++a) h[a] = int64_t(std::floor(p.reachMm / g.spacing[a] + 1e-3));
  const image::Box box = found.grownWithin(h, g.dims);
  const Index3 lo = box.lo, n = box.size();
  auto global = [&](int64_t i, int64_t j, int64_t k) { return g.offset(lo[0] + i, lo[1] + j, lo[2] + k); };
  std::vector<int16_t> darkest, brightest;
  if (!tissues) {
    darkest.resize(size_t(n[0] * n[1] * n[2]));
    for (int64_t k = 0, o = 0; k < n[2]; ++k)
      for (int64_t j = 0; j < n[1]; ++j)
        for (int64_t i = 0; i < n[0]; ++i) darkest[size_t(o++)] = scan.data[size_t(global(i, j, k))];
    brightest = darkest;
    for (int a = 0; a < 3; ++a) {
      extremeAlong(darkest, n, a, h[a], [](int16_t x, int16_t y) { return std::min(x, y); });
      extremeAlong(brightest, n, a, h[a], [](int16_t x, int16_t y) { return std::max(x, y); });
      if (ctx.cancelled()) return cancelledError();
    }
  }
  // The soft tissue and the bone around the box's voxel (i, j, k), as medians over the box within reach.
  std::vector<uint8_t> inner;
  std::vector<int16_t> soft, bone;
  auto tissuesAround = [&](int64_t i, int64_t j, int64_t k, uint8_t label, double& dark, double& span) {
    soft.clear();
    bone.clear();
    for (int64_t c = std::max<int64_t>(0, k - h[2]); c <= std::min(n[2] - 1, k + h[2]); ++c)
      for (int64_t b = std::max<int64_t>(0, j - h[1]); b <= std::min(n[1] - 1, j + h[1]); ++b)
        for (int64_t a = std::max<int64_t>(0, i - h[0]); a <= std::min(n[0] - 1, i + h[0]); ++a) {
          const int64_t v = global(a, b, c);
          const uint8_t l = labels.data[size_t(v)];
          if (!l) soft.push_back(scan.data[size_t(v)]);
          else if (l == label && inner[size_t((c * n[1] + b) * n[0] + a)]) bone.push_back(scan.data[size_t(v)]);
        }
    if (soft.empty() || bone.empty()) return false;
    dark = medianInPlace(soft);
    span = double(medianInPlace(bone)) - dark;
    return true;
  };
  int64_t trimmed = 0;
  for (int64_t layer = 0; layer < layers; ++layer) {
    if (tissues) {  // the labels' inner voxels as this layer's surface leaves them
      inner.assign(size_t(n[0] * n[1] * n[2]), 0);
      for (int64_t k = 0, o = 0; k < n[2]; ++k)
        for (int64_t j = 0; j < n[1]; ++j)
          for (int64_t i = 0; i < n[0]; ++i, ++o) {
            const uint8_t l = labels.data[size_t(global(i, j, k))];
            const Index3 at{lo[0] + i, lo[1] + j, lo[2] + k};
            inner[size_t(o)] = l && !image::anyFaceNeighbour(labels, at, [l](uint8_t x) { return x != l; });
          }
    }
    // Judged all before any is taken off: a layer is the surface as it stood.
    std::vector<int64_t> off;
    for (int64_t k = 0, o = 0; k < n[2]; ++k) {
      // Against the tissues each surface voxel reads its whole neighbourhood: a wide reach is slow.
      if (ctx.cancelled()) return cancelledError();
      ctx.progress((double(layer) + double(k) / double(n[2])) / double(layers), "trimming edges");
      for (int64_t j = 0; j < n[1]; ++j)
        for (int64_t i = 0; i < n[0]; ++i, ++o) {
          const int64_t v = global(i, j, k);
          const uint8_t l = labels.data[size_t(v)];
          if (!l || !trims[l]) continue;
          const Index3 at{lo[0] + i, lo[1] + j, lo[2] + k};
          if (!image::anyFaceNeighbour(labels, at, [](uint8_t x) { return x == 0; })) continue;
          double dark = 0, span = 0;
          if (tissues) {
            if (!tissuesAround(i, j, k, l, dark, span)) continue;
          } else {
            dark = darkest[size_t(o)];
            span = double(brightest[size_t(o)]) - dark;
          }
          if (span > 0 && (double(scan.data[size_t(v)]) - dark) < p.fraction * span) off.push_back(v);
        }
    }
    for (int64_t v : off) labels.data[size_t(v)] = 0;
    trimmed += int64_t(off.size());
    if (off.empty()) break;
    if (ctx.cancelled()) return cancelledError();
  }
  return trimmed;
}

}  // namespace osteo::segmentation
