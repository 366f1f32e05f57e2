#pragma once
// The voxels a paintbrush covers (ITK-SNAP's paintbrush): round or square, its diameter in voxels or
// millimetres (per axis through the spacing, so a 5 mm disc stays round on anisotropic voxels),
// a 2D disc in the slice being drawn or a 3D sphere. An n-voxel-wide brush covers n voxels across:
// centred on the voxel for odd n, on its lower corner for even n.
#include <vector>

#include "base/Geometry.h"

namespace osteo::segmentation {

struct BrushShape {
  double size = 5;      // diameter
  bool inMm = false;    // size in millimetres instead of voxels
  bool round = true;    // disc/sphere, else square/cube
  bool sphere = false;  // 3D; else 2D in the plane normal to `normalAxis`
};

// In-grid voxels under the brush centred at `c`.
std::vector<Index3> brushVoxels(const Geometry& g, const Index3& c, int normalAxis, const BrushShape& b);

// Voxel centres (integer u, v) inside a closed polygon given in continuous in-plane voxel coordinates,
// even-odd rule, clipped to [0, width) x [0, height).
std::vector<std::array<int64_t, 2>> polygonPixels(const std::vector<std::array<double, 2>>& polygon, int64_t width,
                                                  int64_t height);

}  // namespace osteo::segmentation
