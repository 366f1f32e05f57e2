#include "image/Crop.h"

#include <algorithm>
#include <cmath>

namespace osteo::image {

namespace {

Result<Box> worldBox(const std::vector<double>& mm, const Geometry& g) {
  if (mm.size() != 6) return badInput("crop: roi_mm needs six numbers x0,y0,z0,x1,y1,z1");
  for (double v : mm)
    if (!std::isfinite(v)) return badInput("crop: roi_mm holds a number that is not finite");
  // The box's eight corners in voxel coordinates: an oblique grid turns the world box.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int c = 0; c < 8; ++c) {
    const Vec3 ix = g.toIndex({mm[(c & 1) ? 3 : 0], mm[(c & 2) ? 4 : 1], mm[(c & 4) ? 5 : 2]});
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], ix[a]);
      hi[a] = std::max(hi[a], ix[a]);
    }
  }
  Box b;
  for (int a = 0; a < 3; ++a) {
    // Clipped to the image while still floating point: a far-away corner must not be cast (undefined).
    const double first = std::max(0.0, std::ceil(lo[a] - 1e-6)), last = std::min(double(g.dims[a] - 1), std::floor(hi[a] + 1e-6));
    if (!(first <= last)) return badInput("crop: the world box roi_mm does not overlap the image");
    b.lo[a] = int64_t(first);
    b.hi[a] = int64_t(last);
  }
  return b;
}

}  // namespace

Result<Box> resolveBox(const CropParams& p, const Geometry& g) {
  if (!p.roiMm.empty()) return worldBox(p.roiMm, g);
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
  CropParams p;
  p.roi = {b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]};
  auto r = resolveBox(p, g);
  return r ? ok() : Status(r.error());
}

Geometry cropGeometry(const Geometry& g, const Box& b) {
  Geometry out = g;
  out.dims = b.size();
  out.origin = g.toWorld({double(b.lo[0]), double(b.lo[1]), double(b.lo[2])});
  return out;
}

}  // namespace osteo::image
