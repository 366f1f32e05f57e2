#pragma once
// A 3D image on a Geometry, voxels stored x-fastest. Scans are int16 HU (half the memory of float);
// filtered images and probability maps are float; label maps are uint8 or uint16.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "base/Geometry.h"

namespace osteo::image {

template <class T>
struct Volume {
  Geometry geom;
  std::vector<T> data;

  Volume() = default;
  explicit Volume(const Geometry& g, T fill = T{}) : geom(g), data(static_cast<size_t>(g.voxelCount()), fill) {}

  T& at(int64_t i, int64_t j, int64_t k) { return data[geom.offset(i, j, k)]; }
  const T& at(int64_t i, int64_t j, int64_t k) const { return data[geom.offset(i, j, k)]; }
  int64_t bytes() const { return static_cast<int64_t>(data.size() * sizeof(T)); }
  bool empty() const { return data.empty(); }
};

using ScanVolume = Volume<int16_t>;   // CT numbers in HU
using FloatVolume = Volume<float>;    // filtered intensities, probability maps, level sets
using LabelVolume = Volume<uint8_t>;   // 0 = background, 1..255 = bone labels (written as uint8 or uint16)

// Whether a face neighbour of voxel `at` inside the grid holds a value `accept` takes.
template <class T, class Accept>
bool anyFaceNeighbour(const Volume<T>& v, const Index3& at, Accept accept) {
  for (int a = 0; a < 3; ++a)
    for (int s : {-1, 1}) {
      Index3 nb = at;
      nb[a] += s;
      if (nb[a] >= 0 && nb[a] < v.geom.dims[a] && accept(v.at(nb[0], nb[1], nb[2]))) return true;
    }
  return false;
}

template <class Out, class In>
Volume<Out> convertVolume(const Volume<In>& in) {
  Volume<Out> out;
  out.geom = in.geom;
  out.data.assign(in.data.begin(), in.data.end());
  return out;
}

}  // namespace osteo::image
