#pragma once
// Crop to a box region of interest given by inclusive voxel bounds; the cropped geometry keeps
// world positions (its origin is the world position of the box's first voxel).
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>
#include <string>

#include "base/Result.h"
#include "image/Volume.h"
#include "base/Params.h"

namespace osteo::image {

struct Box {
  Index3 lo{0, 0, 0};  // first voxel, inclusive
  Index3 hi{0, 0, 0};  // last voxel, inclusive
  Index3 size() const { return {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1}; }
  bool operator==(const Box&) const = default;
  // A box holding nothing on a grid of `dims`, until include() grows it.
  static Box none(const Index3& dims) { return {{dims[0], dims[1], dims[2]}, {-1, -1, -1}}; }
  bool holdsNothing() const { return hi[0] < lo[0]; }
  void include(const Index3& from, const Index3& to) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], from[a]);
      hi[a] = std::max(hi[a], to[a]);
    }
  }
  // The box grown by by[a] voxels along each axis a, cut to a grid of `dims`.
  Box grownWithin(const Index3& by, const Index3& dims) const {
    Box b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = std::max<int64_t>(0, lo[a] - by[a]);
      b.hi[a] = std::min<int64_t>(dims[a] - 1, hi[a] + by[a]);
    }
    return b;
  }
};

// The box of the voxels whose value `in` accepts (holdsNothing() when there are none).
template <class T, class Accept>
Box boundsOf(const Volume<T>& volume, Accept in) {
  const Geometry& g = volume.geom;
  Box box = Box::none(g.dims);
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i)
        if (in(volume.data[size_t(g.offset(i, j, k))])) box.include({i, j, k}, {i, j, k});
  return box;
}

struct CropParams {
  static constexpr const char* kStage = "crop";
  static constexpr int kVersion = 1;
  std::array<int64_t, 6> roi{0, 0, 0, -1, -1, -1};  // i0, j0, k0, i1, j1, k1 inclusive; -1 = last voxel
  // Or the box in world millimetres (x0, y0, z0, x1, y1, z1, two opposite corners), which transfers
  // to another scan of the same patient position: the voxels whose centres lie inside, clipped to
  // the image. Empty: `roi`.
  std::vector<double> roiMm;
  template <class V>
  void visit(V& v) {
    v("roi", roi, kAny, "Box i0,j0,k0,i1,j1,k1 in voxels, inclusive (-1 = last voxel)");
    v("roi_mm", roiMm, kAny, "Or the box x0,y0,z0,x1,y1,z1 in world mm (empty = roi)");
  }
};

// Resolves -1 bounds (or the world box) against `g` and checks the box lies inside it.
Result<Box> resolveBox(const CropParams& p, const Geometry& g);
// A box inside g with lo <= hi on every axis: checked wherever a box comes from a file or a user.
Status checkBox(const Box& b, const Geometry& g);
Geometry cropGeometry(const Geometry& g, const Box& b);

// The box of `in`, each voxel converted to Out (no copy of the box in in's own type first).
template <class Out, class T>
Volume<Out> cropAs(const Volume<T>& in, const Box& b) {
  Volume<Out> out(cropGeometry(in.geom, b));
  const Index3 n = b.size();
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j) {
      const T* src = &in.at(b.lo[0], b.lo[1] + j, b.lo[2] + k);
      std::copy(src, src + n[0], &out.at(0, j, k));
    }
  return out;
}
template <class T>
Volume<T> crop(const Volume<T>& in, const Box& b) {
  return cropAs<T>(in, b);
}

// Writes `part` (a cropped volume) back into `full` at box `b`.
template <class T>
void paste(Volume<T>& full, const Volume<T>& part, const Box& b) {
  const Index3 n = b.size();
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j) {
      const T* src = &part.at(0, j, k);
      std::copy(src, src + n[0], &full.at(b.lo[0], b.lo[1] + j, b.lo[2] + k));
    }
}

}  // namespace osteo::image
