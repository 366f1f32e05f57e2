#include "segmentation/ConnectedComponents.h"

#include <algorithm>
#include <numeric>

#include "base/ParamsJson.h"
#include "segmentation/LabelTable.h"

namespace osteo::segmentation {
namespace {

// Visits the 6-connected voxels from `start` for which `take(q)` holds (it must also mark q so
// that it is not taken twice), calling visit(q) for each, start included; returns how many.
template <class Take, class Visit>
int64_t floodFill(const Index3& d, int64_t start, std::vector<int64_t>& stack, Take take, Visit visit) {
  int64_t size = 0;
  stack.assign(1, start);
  while (!stack.empty()) {
    const int64_t p = stack.back();
    stack.pop_back();
    ++size;
    visit(p);
    const int64_t x = p % d[0], y = (p / d[0]) % d[1], z = p / (d[0] * d[1]);
    const int64_t nb[6] = {x > 0 ? p - 1 : -1,
                           x + 1 < d[0] ? p + 1 : -1,
                           y > 0 ? p - d[0] : -1,
                           y + 1 < d[1] ? p + d[0] : -1,
                           z > 0 ? p - d[0] * d[1] : -1,
                           z + 1 < d[2] ? p + d[0] * d[1] : -1};
    for (int64_t q : nb)
      if (q >= 0 && take(q)) stack.push_back(q);
  }
  return size;
}

}  // namespace

Components labelComponents(const image::LabelVolume& labels, uint8_t label) {
  const Index3 d = labels.geom.dims;
  const int64_t n = labels.geom.voxelCount();
  Components c;
  c.ids.assign(n, 0);
  std::vector<int64_t> stack, rawSizes;
  for (int64_t start = 0; start < n; ++start) {
    if (labels.data[start] != label || c.ids[start]) continue;
    const int32_t id = int32_t(rawSizes.size() + 1);
    c.ids[start] = id;
    auto take = [&](int64_t q) {
      if (labels.data[q] != label || c.ids[q]) return false;
      c.ids[q] = id;
      return true;
    };
    rawSizes.push_back(floodFill(d, start, stack, take, [](int64_t) {}));
  }
  // Renumber so that id 1 is the largest.
  std::vector<int32_t> order(rawSizes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) { return rawSizes[a] > rawSizes[b]; });
  std::vector<int32_t> rank(rawSizes.size());
  for (size_t r = 0; r < order.size(); ++r) {
    rank[order[r]] = int32_t(r + 1);
    c.sizes.push_back(rawSizes[order[r]]);
  }
  for (auto& id : c.ids)
    if (id) id = rank[id - 1];
  return c;
}

int64_t keepComponents(image::LabelVolume& labels, uint8_t label, const KeepComponent& keep, std::vector<int64_t> seeds) {
  // No id per voxel (four bytes each, more than a whole-scan run holds otherwise): a bit marks the
  // voxels found, and a component that goes is found again from its first voxel.
  const Index3 d = labels.geom.dims;
  const int64_t n = labels.geom.voxelCount();
  std::vector<bool> found(size_t(n), false);
  std::sort(seeds.begin(), seeds.end());
  std::vector<ComponentInfo> pieces;
  std::vector<int64_t> starts, stack;
  for (int64_t start = 0; start < n; ++start) {
    if (labels.data[size_t(start)] != label || found[size_t(start)]) continue;
    ComponentInfo piece;
    found[size_t(start)] = true;
    auto take = [&](int64_t q) {
      if (labels.data[size_t(q)] != label || found[size_t(q)]) return false;
      found[size_t(q)] = true;
      return true;
    };
    piece.size = floodFill(d, start, stack, take,
                           [&](int64_t q) { piece.seeded = piece.seeded || std::binary_search(seeds.begin(), seeds.end(), q); });
    pieces.push_back(piece);
    starts.push_back(start);
  }
  // The largest: the first found of that size.
  size_t first = 0;
  for (size_t c = 0; c < pieces.size(); ++c)
    if (pieces[c].size > pieces[first].size) first = c;
  int64_t removed = 0;
  for (size_t c = 0; c < pieces.size(); ++c) {
    pieces[c].largest = pieces[first].size;
    pieces[c].isLargest = c == first;
    if (keep(pieces[c])) continue;
    removed += pieces[c].size;
    labels.data[size_t(starts[c])] = 0;
    auto take = [&](int64_t q) {
      if (labels.data[size_t(q)] != label) return false;
      labels.data[size_t(q)] = 0;
      return true;
    };
    floodFill(d, starts[c], stack, take, [](int64_t) {});
  }
  return removed;
}

int64_t cleanComponents(image::LabelVolume& labels, uint8_t label, const ComponentsParams& p,
                        const std::vector<int64_t>& seeds) {
  return keepComponents(
      labels, label,
      [&](const ComponentInfo& c) { return p.keepLargest ? c.isLargest || (p.keepSeeded && c.seeded) : c.size >= p.minVoxels; },
      p.keepSeeded ? seeds : std::vector<int64_t>{});
}

Result<int64_t> cleanLabels(image::LabelVolume& labels, const ComponentsParams& p,
                            const std::function<std::vector<int64_t>(uint8_t)>& seedsOf) {
  if (auto s = validate(p); !s) return s.error();
  auto chosen = labelsChosen(labels, p.labels, p.kStage);
  if (!chosen) return chosen.error();
  int64_t removed = 0;  // per label: the largest component of each bone is kept, and the seeded ones
  for (uint8_t l : *chosen) removed += cleanComponents(labels, l, p, seedsOf(l));
  return removed;
}

}  // namespace osteo::segmentation
