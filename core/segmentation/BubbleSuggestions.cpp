#include "segmentation/BubbleSuggestions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "image/Crop.h"
#include "image/DistanceTransform.h"
#include "image/Neighbourhood.h"
#include "segmentation/ConnectedComponents.h"

namespace osteo::segmentation {

namespace {

// Union-find over the solid voxels (numbered in offset order); each root keeps its basin's deepest
// depth (mm).
struct Basins {
  std::vector<int32_t> parent;
  std::vector<float> peak;
  explicit Basins(size_t m) : parent(m, -1), peak(m, 0) {}
  int32_t find(int32_t v) {
    while (parent[size_t(v)] != v) {
      parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
      v = parent[size_t(v)];
    }
    return v;
  }
};

// The solids: the bright voxels closed by a ball of wrapMm, and every pocket of the rest (a 6-connected
// region of the background) no deeper than cavityMm filled: marrow, between cortices the closing
// bridged. The space around the bones, and a pocket as deep as a skull's or a thorax's inside, stays:
// it is what a flood through the background from its voxels deeper than cavityMm reaches, and from
// the map's faces that lie inside the scan (an ROI's: the map ends there, the body does not); on the
// scan's own faces a cavity the scan cuts stays closed (a tibia's marrow at the scan's last slice).
std::vector<uint8_t> solids(const std::vector<uint8_t>& bright, const Geometry& g, const Index3& shift, const Index3& scanDims,
                            double wrapMm, double cavityMm) {
  std::vector<uint8_t> solid = bright;
  if (wrapMm > 0) image::closeMm(solid, g.dims, g.spacing, wrapMm);
  const size_t n = solid.size();
  std::vector<uint8_t> open(n, 0);
  {
    const std::vector<float> depth = image::squaredDistanceMm(solid, g.dims, g.spacing);
    const float limit = float(cavityMm * cavityMm);
    for (size_t i = 0; i < n; ++i) open[i] = !solid[i] && depth[i] > limit;
  }
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const int64_t ix[3] = {i, j, k};
        bool cut = false;  // on a face of the map inside the scan
        for (int a = 0; a < 3; ++a)
          cut = cut || (ix[a] == 0 && shift[a] > 0) || (ix[a] + 1 == g.dims[a] && shift[a] + g.dims[a] < scanDims[a]);
        const size_t o = size_t(i + g.dims[0] * (j + g.dims[1] * k));
        if (cut && !solid[o]) open[o] = 1;
      }
  auto neighbours = [&](int64_t o, auto&& f) { image::forFaceNeighbours(g.dims, o, f); };
  std::vector<int64_t> front;
  for (size_t i = 0; i < n; ++i)
    if (!solid[i] && !open[i]) {
      bool beside = false;
      neighbours(int64_t(i), [&](int64_t q) { beside = beside || open[size_t(q)] == 1; });
      if (beside) front.push_back(int64_t(i));
    }
  for (int64_t o : front) open[size_t(o)] = 2;  // reached, not a seed of the scan above
  while (!front.empty()) {
    const int64_t o = front.back();
    front.pop_back();
    neighbours(o, [&](int64_t q) {
      if (!solid[size_t(q)] && !open[size_t(q)]) {
        open[size_t(q)] = 2;
        front.push_back(q);
      }
    });
  }
  for (size_t i = 0; i < n; ++i)
    if (!solid[i] && !open[i]) solid[i] = 1;
  return solid;
}

// suggestBubbles on a map whose box its caller chose.
Result<std::vector<Bubble>> suggestIn(const image::FloatVolume& probability, const Index3& shift, const Index3& scanDims,
                                      const SuggestBubblesParams& p, const std::vector<Bubble>& seeded,
                                      const TaskContext& ctx, const std::optional<Index3>& focus) {
  const Geometry& g = probability.geom;
  const size_t n = probability.data.size();
  std::vector<uint8_t> bright(n), outside(n);
  for (size_t i = 0; i < n; ++i) bright[i] = probability.data[i] > 0;
  // Without a split, the basins are the bright components: no wrap, and every meeting merges.
  std::vector<uint8_t> solid = bright;
  if (p.neckRatio > 0) {
    ctx.progress(-1, "Suggesting bubbles: wrapping the bright voxels");
    solid = solids(bright, g, shift, scanDims, p.wrapMm, p.cavityMm);
  }
  if (ctx.cancelled()) return cancelledError();
  // The solid voxels, numbered; their depth.
  std::vector<int32_t> number(n, -1);
  std::vector<int64_t> offset;
  for (size_t i = 0; i < n; ++i) {
    outside[i] = !solid[i];
    if (solid[i]) {
      if (offset.size() >= size_t(std::numeric_limits<int32_t>::max())) return badInput("suggest_bubbles: too many bright voxels");
      number[i] = int32_t(offset.size());
      offset.push_back(int64_t(i));
    }
  }
  std::vector<float> depth(offset.size());
  {
    const std::vector<float> d = image::squaredDistanceMm(outside, g.dims, g.spacing);
    for (size_t m = 0; m < offset.size(); ++m) depth[m] = std::sqrt(d[size_t(offset[m])]);
  }
  ctx.progress(-1, "Suggesting bubbles: splitting at the necks");
  std::vector<int32_t> order(offset.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return depth[size_t(a)] > depth[size_t(b)]; });
  // The watershed, deepest voxels first: a voxel joins the deepest basin beside it; two basins that
  // meet merge unless the voxel where they meet (the neck) is thinner than neck_ratio of the
  // shallower basin's peak.
  Basins basins(offset.size());
  std::vector<int32_t> roots;
  for (const int32_t m : order) {
    if (ctx.cancelled()) return cancelledError();
    roots.clear();
    image::forFaceNeighbours(g.dims, offset[size_t(m)], [&](int64_t o) {
      const int32_t q = number[size_t(o)];
      if (q >= 0 && basins.parent[size_t(q)] >= 0) roots.push_back(basins.find(q));
    });
    const float here = depth[size_t(m)];
    if (roots.empty()) {
      basins.parent[size_t(m)] = m;
      basins.peak[size_t(m)] = here;
      continue;
    }
    std::sort(roots.begin(), roots.end());
    roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
    const int32_t main = *std::max_element(roots.begin(), roots.end(), [&](int32_t a, int32_t b) {
      return basins.peak[size_t(a)] < basins.peak[size_t(b)] || (basins.peak[size_t(a)] == basins.peak[size_t(b)] && a > b);
    });
    for (const int32_t r : roots)
      if (r != main && here >= p.neckRatio * basins.peak[size_t(r)]) basins.parent[size_t(r)] = main;
    basins.parent[size_t(m)] = main;
  }
  depth = {};
  order = {};
  // Per basin: its bright voxels and the deepest of them (the first in offset order among equals).
  for (size_t i = 0; i < n; ++i) outside[i] = !bright[i];
  const std::vector<float> brightDepth = image::squaredDistanceMm(outside, g.dims, g.spacing);
  // A bubble goes on a piece of the bright voxels opened by a voxel (6-connected) of at least
  // piece_ratio of the smallest bone's volume: a speck of bright marrow, joined to a shaft's cortex by
  // thin strands, may be deeper than the cortex, and a bubble there grows nothing (vhf-knee's tibiae:
  // 80 voxels in 100 iterations, a label of its own inside the bone).
  const double voxelMm3 = g.spacing[0] * g.spacing[1] * g.spacing[2];
  std::vector<uint8_t> large(n, 1);
  if (p.pieceRatio > 0) {
    const float voxel2 = float(std::pow(std::min({g.spacing[0], g.spacing[1], g.spacing[2]}), 2));
    for (size_t i = 0; i < n; ++i) outside[i] = brightDepth[i] > voxel2;  // the bright voxels eroded by a voxel
    const std::vector<float> fromCore = image::squaredDistanceMm(outside, g.dims, g.spacing);
    image::LabelVolume opened(g);
    for (size_t i = 0; i < n; ++i) opened.data[i] = bright[i] && fromCore[i] <= voxel2;
    const Components pieces = labelComponents(opened, 1);
    const double least = p.pieceRatio * p.minVolumeMm3 / voxelMm3;
    for (size_t i = 0; i < n; ++i)
      large[i] = pieces.ids[i] > 0 && double(pieces.sizes[size_t(pieces.ids[i] - 1)]) >= least;
  }
  std::vector<int64_t> size(offset.size(), 0), deepest(offset.size(), -1);
  for (size_t m = 0; m < offset.size(); ++m) {
    const size_t i = size_t(offset[m]);
    if (!bright[i]) continue;
    const int32_t r = basins.find(int32_t(m));
    ++size[size_t(r)];
    if (!large[i]) continue;
    int64_t& best = deepest[size_t(r)];
    if (best < 0 || brightDepth[i] > brightDepth[size_t(best)]) best = int64_t(i);
  }
  // The basin a scan voxel lies in (its root), or -1 outside the solids or the map.
  auto basinAt = [&](const Index3& voxel) -> int32_t {
    Index3 ix{};
    for (int a = 0; a < 3; ++a) {
      ix[a] = voxel[size_t(a)] - shift[a];
      if (ix[a] < 0 || ix[a] >= g.dims[a]) return -1;
    }
    const int32_t m = number[size_t(ix[0] + g.dims[0] * (ix[1] + g.dims[1] * ix[2]))];
    return m >= 0 ? basins.find(m) : -1;
  };
  for (const Bubble& b : seeded)
    if (const int32_t r = basinAt(b.center); r >= 0) size[size_t(r)] = 0;  // that bone is seeded already
  const int32_t focused = focus ? basinAt(*focus) : -1;
  std::vector<int32_t> bones;
  for (size_t r = 0; r < offset.size(); ++r)
    if (deepest[r] >= 0 && size[r] > 0 && double(size[r]) * voxelMm3 >= p.minVolumeMm3) bones.push_back(int32_t(r));
  std::stable_sort(bones.begin(), bones.end(), [&](int32_t a, int32_t b) {
    return (a == focused) > (b == focused) || ((a == focused) == (b == focused) && size[size_t(a)] > size[size_t(b)]);
  });
  bones.resize(std::min({bones.size(), size_t(p.maxBubbles), size_t(255)}));
  std::vector<Bubble> out;
  const double voxel = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
  for (size_t b = 0; b < bones.size(); ++b) {
    const int64_t o = deepest[size_t(bones[b])];
    const Index3 ix{o % g.dims[0], (o / g.dims[0]) % g.dims[1], o / (g.dims[0] * g.dims[1])};
    const double radius = std::clamp(std::sqrt(double(brightDepth[size_t(o)])), voxel, p.maxRadiusMm);
    out.push_back({{ix[0] + shift[0], ix[1] + shift[1], ix[2] + shift[2]}, radius, uint8_t(b + 1)});
  }
  return out;
}

}  // namespace

Result<std::vector<Bubble>> suggestBubbles(const image::FloatVolume& probability, const Index3& shift,
                                           const Index3& scanDims, const SuggestBubblesParams& p,
                                           const std::vector<Bubble>& seeded, const TaskContext& ctx,
                                           const std::optional<Index3>& focus) {
  if (!(p.neckRatio >= 0 && p.neckRatio <= 1)) return badInput("suggest_bubbles: neck_ratio must lie in [0, 1]");
  if (!(p.wrapMm >= 0) || !std::isfinite(p.wrapMm)) return badInput("suggest_bubbles: wrap_mm must be a finite number >= 0");
  if (!(p.cavityMm >= 0) || !std::isfinite(p.cavityMm)) return badInput("suggest_bubbles: cavity_mm must be a finite number >= 0");
  if (!(p.pieceRatio >= 0 && p.pieceRatio <= 1)) return badInput("suggest_bubbles: piece_ratio must lie in [0, 1]");
  // Only the bright voxels' box and a margin round it matter, so the work is done there (a fifth of
  // vhf-knee's grid): the closing stays inside the box, and with wrap_mm twice and cavity_mm more
  // round it, the closing's erosion sees no voxel the margin cut off and every voxel on the margin's
  // faces is background deeper than cavity_mm, open as the faces of an ROI inside the scan are.
  const Geometry& g = probability.geom;
  const image::Box found = image::boundsOf(probability, [](float v) { return v > 0; });
  if (found.holdsNothing()) return std::vector<Bubble>{};
  const double marginMm = p.neckRatio > 0 ? p.cavityMm + 2 * p.wrapMm : 0;
  Index3 margin;
  for (int a = 0; a < 3; ++a) margin[a] = int64_t(std::ceil(marginMm / g.spacing[a])) + 2;
  const image::Box box = found.grownWithin(margin, g.dims);
  if (box.size() == g.dims) return suggestIn(probability, shift, scanDims, p, seeded, ctx, focus);
  const Index3 first{shift[0] + box.lo[0], shift[1] + box.lo[1], shift[2] + box.lo[2]};
  return suggestIn(image::crop(probability, box), first, scanDims, p, seeded, ctx, focus);
}

void labelSuggestions(std::vector<Bubble>& suggested, uint8_t preferred, const std::vector<Bubble>& placed,
                      const LabelTable& table, bool eachLabel) {
  if (!eachLabel) {
    for (Bubble& b : suggested) b.label = preferred;
    return;
  }
  // value[bone]: the label of bone number `bone`, in the order the bones first appear (largest first).
  std::array<int, 256> value{};
  int next = preferred;
  bool preferredFree = preferred != 0;
  for (const Bubble& b : placed) {
    const uint8_t grows = b.label ? b.label : preferred;
    next = std::max<int>(next, grows);
    preferredFree = preferredFree && grows != preferred;
  }
  for (const Label& l : table.labels) next = std::max<int>(next, l.value);
  ++next;
  std::vector<Bubble> labelled;
  for (Bubble b : suggested) {
    int& v = value[b.label];
    if (!v) {
      if (preferredFree) {
        v = preferred;
        preferredFree = false;
      } else {
        v = next <= 255 ? next++ : -1;
      }
    }
    if (v < 0) continue;  // all 255 values taken
    b.label = uint8_t(v);
    labelled.push_back(b);
  }
  suggested = std::move(labelled);
}

}  // namespace osteo::segmentation
