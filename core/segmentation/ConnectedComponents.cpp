#include "segmentation/ConnectedComponents.h"

#include <algorithm>
#include <numeric>

#include "image/Crop.h"

namespace osteo::segmentation {

Components labelComponents(const image::LabelVolume& labels, uint8_t label) {
  const Index3 d = labels.geom.dims;
  const int64_t n = labels.geom.voxelCount();
  Components c;
  c.ids.assign(n, 0);
  std::vector<int64_t> stack, rawSizes;
  for (int64_t start = 0; start < n; ++start) {
    if (labels.data[start] != label || c.ids[start]) continue;
    const int32_t id = int32_t(rawSizes.size() + 1);
    int64_t size = 0;
    c.ids[start] = id;
    stack.push_back(start);
    while (!stack.empty()) {
      const int64_t p = stack.back();
      stack.pop_back();
      ++size;
      const int64_t x = p % d[0], y = (p / d[0]) % d[1], z = p / (d[0] * d[1]);
      const int64_t nb[6] = {x > 0 ? p - 1 : -1,
                             x + 1 < d[0] ? p + 1 : -1,
                             y > 0 ? p - d[0] : -1,
                             y + 1 < d[1] ? p + d[0] : -1,
                             z > 0 ? p - d[0] * d[1] : -1,
                             z + 1 < d[2] ? p + d[0] * d[1] : -1};
      for (int64_t q : nb)
        if (q >= 0 && labels.data[q] == label && !c.ids[q]) {
          c.ids[q] = id;
          stack.push_back(q);
        }
    }
    rawSizes.push_back(size);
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

int64_t cleanComponents(image::LabelVolume& labels, uint8_t label, const ComponentsParams& p,
                        const std::vector<int64_t>& seeds) {
  // On the label's bounding box: a component id per voxel of the whole scan would be four bytes a
  // voxel, more than the rest of a whole-scan run holds.
  const Geometry& g = labels.geom;
  image::Box box{{g.dims[0], g.dims[1], g.dims[2]}, {-1, -1, -1}};
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j) {
      const uint8_t* row = &labels.at(0, j, k);
      for (int64_t i = 0; i < g.dims[0]; ++i)
        if (row[i] == label) {
          const Index3 at{i, j, k};
          for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::min(box.lo[a], at[a]);
            box.hi[a] = std::max(box.hi[a], at[a]);
          }
        }
    }
  if (box.hi[0] < 0) return 0;
  image::LabelVolume part = image::crop(labels, box);
  const Components c = labelComponents(part, label);
  std::vector<char> seeded(c.sizes.size() + 1, 0);
  if (p.keepSeeded)
    for (int64_t s : seeds) {
      if (s < 0 || s >= g.voxelCount()) continue;
      const Index3 at{s % g.dims[0] - box.lo[0], (s / g.dims[0]) % g.dims[1] - box.lo[1], s / (g.dims[0] * g.dims[1]) - box.lo[2]};
      if (part.geom.contains(at)) seeded[size_t(c.ids[size_t(part.geom.offset(at[0], at[1], at[2]))])] = 1;
    }
  int64_t removed = 0;
  for (size_t i = 0; i < c.ids.size(); ++i) {
    const int32_t id = c.ids[i];
    if (!id) continue;
    const bool drop = p.keepLargest ? id != 1 && !seeded[size_t(id)] : c.sizes[id - 1] < p.minVoxels;
    if (drop) {
      part.data[i] = 0;
      ++removed;
    }
  }
  image::paste(labels, part, box);
  return removed;
}

}  // namespace osteo::segmentation
