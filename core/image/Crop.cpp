#include "image/Crop.h"

namespace osteo::image {

Result<Box> resolveBox(const CropParams& p, const Geometry& g) {
  Box b;
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = p.roi[a];
    b.hi[a] = p.roi[a + 3] < 0 ? g.dims[a] - 1 : p.roi[a + 3];
    if (b.lo[a] < 0 || b.hi[a] >= g.dims[a] || b.lo[a] > b.hi[a])
      return badInput("crop: ROI " + std::to_string(p.roi[0]) + "," + std::to_string(p.roi[1]) + "," +
                      std::to_string(p.roi[2]) + "," + std::to_string(p.roi[3]) + "," + std::to_string(p.roi[4]) +
                      "," + std::to_string(p.roi[5]) + " does not fit the image of " + std::to_string(g.dims[0]) +
                      "x" + std::to_string(g.dims[1]) + "x" + std::to_string(g.dims[2]) + " voxels");
  }
  return b;
}

Status checkBox(const Box& b, const Geometry& g) {
  for (int a = 0; a < 3; ++a)
    if (b.hi[a] < 0) return badInput("the box's last voxel is negative");  // -1 means "last" only in a CropParams
  auto r = resolveBox({{b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]}}, g);
  return r ? ok() : Status(r.error());
}

Geometry cropGeometry(const Geometry& g, const Box& b) {
  Geometry out = g;
  out.dims = b.size();
  out.origin = g.toWorld({double(b.lo[0]), double(b.lo[1]), double(b.lo[2])});
  return out;
}

}  // namespace osteo::image
