#pragma once
// Our own solver of the region-competition level set (RegionCompetition's PDE, ITK's discretisation:
// upwind propagation, central-difference mean curvature, ITK's CFL time step), on a narrow band
// around the contour instead of ITK's sparse field, every band voxel updated in parallel:
//   phi += dt * (beta C kappa |grad phi| - alpha F |grad phi|_upwind)
// The band (3 voxels either side) is rebuilt around the zero crossing every few iterations by a
// pull from the crossing outwards, so results do not depend on the number of threads. Voxels that
// cross the contour are counted exactly, every iteration (the convergence test).
#include <cstdint>
#include <functional>
#include <vector>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

class NarrowBand {
 public:
  // phi: the level set (negative inside), in mm, edited in place by run(); propagation and
  // curvature: alpha * F and beta * C per voxel of phi's grid (F in [-1, 1]); an empty curvature is
  // `curvatureWeight` everywhere (the plain region competition: no volume spent on a constant).
  NarrowBand(image::FloatVolume& phi, std::vector<float> propagation, std::vector<float> curvature, float curvatureWeight);
  struct Step {
    double rmsChange = 0;  // of phi over the voxels next to the contour
    int64_t moved = 0;     // voxels that crossed the contour
  };
  // One iteration.
  Step iterate();
  void restart();  // phi was replaced (rewind): the band is found again
  std::vector<float>& propagation() { return prop_; }  // for barriers: written between iterations
  size_t bandSize() const { return band_.size(); }

 private:
  void rebuild();  // the band around the zero crossing, phi there re-distanced
  image::FloatVolume& phi_;
  std::vector<float> prop_, curv_;
  float curvWeight_ = 0;
  std::vector<int64_t> band_;
  std::vector<float> update_;
  std::vector<int8_t> layer_;  // per voxel: its band layer + 1 while rebuilding (0: not in the band)
  double h_ = 1;               // the smallest spacing: the layers' step, as ITK's sparse field's
  int sinceRebuild_ = 0;
};

}  // namespace osteo::segmentation
