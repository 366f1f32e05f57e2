#pragma once
// Distance from points to a triangle surface, through a uniform grid of the triangles: how far the
// repair moved the surface.
#include "surface/Surface.h"
#include "surface/TriangleGrid.h"

namespace osteo::surface {

class SurfaceDistance {
 public:
  explicit SurfaceDistance(const Surface& s);
  // The distance from p to the nearest triangle, or `limit` if none is within it.
  double operator()(const Vec3& p, double limit) const;

  struct Nearest {
    double distance = 0;
    Vec3 point{0, 0, 0};
    int32_t triangle = -1;  // -1: none within the limit
  };
  // With `facing` (a unit normal), only triangles whose normal is within acos(minCos) of it count:
  // a point between two close walls then finds its own wall, not the one facing it.
  Nearest nearest(const Vec3& p, double limit, const Vec3* facing = nullptr, double minCos = 0) const;
  const TriangleGrid& grid() const { return grid_; }

 private:
  const Surface& s_;
  TriangleGrid grid_;
};

Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
double pointTriangleDistance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Distance from p along the unit direction d to the first triangle of s (through its grid) that
// does not use node skipNode, or `limit` if none is nearer: the wall's thickness along the inward
// normal, the gap to the next wall along the outward one.
double rayDistance(const Surface& s, const TriangleGrid& grid, const Vec3& p, const Vec3& d, double limit,
                   int32_t skipNode);

}  // namespace osteo::surface
