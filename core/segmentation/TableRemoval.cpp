#include "segmentation/TableRemoval.h"

#include <cmath>

#include "base/Parallel.h"
#include "segmentation/ConnectedComponents.h"

namespace osteo::segmentation {
namespace {

// Binary erosion (value 0) or dilation (value 1) along one in-plane axis with a window of 2r+1:
// a voxel becomes `value` when any voxel of `value` lies in its window. O(n) per line.
void sweep(image::LabelVolume& m, int axis, int64_t r, uint8_t value) {
  const Index3 d = m.geom.dims;
  const int64_t stride = axis == 0 ? 1 : d[0], n = d[axis];
  const int64_t lines = m.geom.voxelCount() / n;
  parallelFor(0, lines, [&](int64_t l) {
    const int64_t base = axis == 0 ? l * d[0] : (l % d[0]) + (l / d[0]) * d[0] * d[1];
    std::vector<uint8_t> line(n);
    for (int64_t i = 0; i < n; ++i) line[i] = m.data[base + i * stride];
    int64_t count = 0;  // voxels equal to `value` in the window [i - r, i + r]
    for (int64_t i = 0; i < std::min(r, n); ++i) count += line[i] == value;
    for (int64_t i = 0; i < n; ++i) {
      if (i + r < n) count += line[i + r] == value;
      if (i - r - 1 >= 0) count -= line[i - r - 1] == value;
      m.data[base + i * stride] = count > 0 ? value : uint8_t(1 - value);
    }
  });
}

void squareMorph(image::LabelVolume& m, int64_t rx, int64_t ry, uint8_t value) {
  sweep(m, 0, rx, value);
  sweep(m, 1, ry, value);
}

}  // namespace

template <class T>
image::LabelVolume bodyMask(const image::Volume<T>& in, const TableRemovalParams& p) {
  image::LabelVolume thr(in.geom);
  for (size_t i = 0; i < in.data.size(); ++i) thr.data[i] = double(in.data[i]) > p.bodyThreshold ? 1 : 0;
  const int64_t rx = std::lround(p.openingMm / in.geom.spacing[0]);
  const int64_t ry = std::lround(p.openingMm / in.geom.spacing[1]);
  image::LabelVolume m = thr;
  squareMorph(m, rx, ry, 0);  // erosion
  keepComponents(m, 1, [&](const ComponentInfo& c) { return double(c.size) >= p.keepFraction * double(c.largest); });
  squareMorph(m, rx, ry, 1);  // dilation back
  for (size_t i = 0; i < m.data.size(); ++i) m.data[i] &= thr.data[i];
  return m;
}

template <class T>
int64_t removeTable(image::Volume<T>& vol, const TableRemovalParams& p) {
  const image::LabelVolume body = bodyMask(vol, p);
  int64_t objects = 0;
  for (size_t i = 0; i < vol.data.size(); ++i)
    if (!body.data[i]) {
      objects += double(vol.data[i]) > p.bodyThreshold;
      vol.data[i] = T(p.fill);
    }
  return objects;
}

template image::LabelVolume bodyMask(const image::ScanVolume&, const TableRemovalParams&);
template image::LabelVolume bodyMask(const image::FloatVolume&, const TableRemovalParams&);
template int64_t removeTable(image::ScanVolume&, const TableRemovalParams&);
template int64_t removeTable(image::FloatVolume&, const TableRemovalParams&);

}  // namespace osteo::segmentation
