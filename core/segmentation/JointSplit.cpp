#include "segmentation/JointSplit.h"

#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

#include "image/DistanceTransform.h"
#include "image/Neighbourhood.h"
#include "segmentation/LabelTable.h"

namespace osteo::segmentation {

Result<int64_t> splitJoints(image::LabelVolume& labels, const JointSplitParams& p, const TaskContext& ctx) {
  if (!(p.bandMm >= 0) || !std::isfinite(p.bandMm)) return badInput("split_joints: band_mm must be a finite number >= 0");
  const std::vector<uint8_t> values = labelsIn(labels);
  if (values.size() < 2 || p.bandMm == 0) return int64_t(0);
  const Geometry& g = labels.geom;
  const size_t n = labels.data.size();
  // contact[v]: squared distance (mm^2) from bone voxel v to the nearest voxel of another label.
  std::vector<float> contact(n, std::numeric_limits<float>::infinity());
  std::vector<uint8_t> mask(n);
  for (uint8_t l : values) {
    if (ctx.cancelled()) return cancelledError();
    for (size_t v = 0; v < n; ++v) mask[v] = labels.data[v] == l;
    const std::vector<float> d = image::squaredDistanceMm(mask, g.dims, g.spacing);
    for (size_t v = 0; v < n; ++v)
      if (labels.data[v] != 0 && labels.data[v] != l) contact[v] = std::min(contact[v], d[v]);
  }
  // Depth: squared distance to the background, the watershed's height.
  for (size_t v = 0; v < n; ++v) mask[v] = labels.data[v] == 0;
  const std::vector<float> depth = image::squaredDistanceMm(mask, g.dims, g.spacing);
  if (ctx.cancelled()) return cancelledError();
  const float band2 = float(p.bandMm * p.bandMm);
  std::vector<uint8_t> out = labels.data;
  std::array<int64_t, 256> kept{};
  for (size_t v = 0; v < n; ++v) {
    if (out[v] && contact[v] <= band2) out[v] = 0;
    ++kept[out[v]];
  }
  for (size_t v = 0; v < n; ++v)  // a bone lying wholly within the band keeps its voxels as its seed
    if (labels.data[v] && !kept[labels.data[v]]) out[v] = labels.data[v];
  // Flood from the labels left into the freed voxels, deepest first; ties in offset order, so the
  // result does not depend on anything but the input.
  using Item = std::pair<float, int64_t>;
  auto later = [](const Item& a, const Item& b) { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  std::priority_queue<Item, std::vector<Item>, decltype(later)> front(later);
  auto neighbours = [&](int64_t o, auto&& f) { image::forFaceNeighbours(g.dims, o, f); };
  std::vector<uint8_t> queued(n, 0);
  auto offer = [&](int64_t o) {
    if (labels.data[size_t(o)] && !out[size_t(o)] && !queued[size_t(o)]) {
      queued[size_t(o)] = 1;
      front.push({depth[size_t(o)], o});
    }
  };
  for (size_t v = 0; v < n; ++v)
    if (out[v]) neighbours(int64_t(v), offer);
  while (!front.empty()) {
    const int64_t o = front.top().second;
    front.pop();
    // The label of its deepest labelled neighbour (the one the flood came from).
    float best = -1;
    uint8_t owner = 0;
    neighbours(o, [&](int64_t q) {
      if (out[size_t(q)] && depth[size_t(q)] > best) {
        best = depth[size_t(q)];
        owner = out[size_t(q)];
      }
    });
    out[size_t(o)] = owner;
    neighbours(o, offer);
  }
  int64_t changed = 0;
  for (size_t v = 0; v < n; ++v) {
    if (labels.data[v] && !out[v]) out[v] = labels.data[v];  // freed but unreachable: as it was
    changed += out[v] != labels.data[v];
  }
  labels.data.swap(out);
  return changed;
}

}  // namespace osteo::segmentation
