#pragma once
// Our own solver of the region-competition level set (RegionCompetition's PDE, ITK's discretisation:
// upwind propagation and advection, central-difference mean curvature, the speed taken at the
// contour point nearest each voxel, ITK's CFL time step), on the voxels of the zero crossing,
// updated in parallel:
//   phi += dt * (beta C kappa |grad phi| - alpha F |grad phi|_upwind - grad(gamma A) . grad phi_upwind)
// After every iteration the band (the crossing and two layers either side, what the stencil reads)
// is rebuilt from the crossing outwards by a pull, as ITK's sparse field re-derives its layers, so
// results do not depend on the number of threads. Voxels that cross the contour are counted
// exactly, every iteration (the convergence test).
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::segmentation {

class NarrowBand {
 public:
  // phi: the level set (negative inside), in mm, edited in place by run(); propagation and
  // curvature: alpha * F and beta * C per voxel of phi's grid (F in [-1, 1]); an empty curvature is
  // `curvatureWeight` everywhere (the plain region competition: no volume spent on a constant);
  // advection: the potential gamma * A whose gradient the contour is drawn along, or empty (none).
  NarrowBand(image::FloatVolume& phi, std::vector<float> propagation, std::vector<float> curvature, float curvatureWeight,
             std::vector<float> advection = {});
  struct Step {
    double rmsChange = 0;  // of phi over the voxels next to the contour
    int64_t moved = 0;     // voxels that crossed the contour
  };
  // One iteration.
  Step iterate();
  void restart();  // phi was replaced (rewind): the band is found again (and the flips forgotten)
  std::vector<float>& propagation() { return prop_; }  // for barriers: written between iterations
  size_t bandSize() const { return band_.size(); }
  // With recording on, the voxels whose phi changed sign (crossed the contour) are kept, in a fixed
  // order, until taken: where other fronts' barriers may have to change (LabelCompetition).
  void recordFlips(bool on) { recording_ = on; }
  std::vector<int64_t> takeFlips() { return std::exchange(flips_, {}); }

 private:
  void rebuild();  // the band around the zero crossing, phi there re-distanced
  float speedAtSurface(int64_t o, float v) const;
  image::FloatVolume& phi_;
  std::vector<float> prop_, curv_, adv_;
  float curvWeight_ = 0;
  std::vector<int64_t> front_;  // the zero crossing: voxels with a face neighbour on the other side
  std::vector<int64_t> band_;   // the crossing and kLayers layers either side (the PDE's stencil)
  std::vector<float> update_;
  std::vector<int8_t> layer_;  // per voxel: its band layer + 1 while rebuilding (0: not in the band)
  double h_ = 1;               // the smallest spacing: the layers' step, as ITK's sparse field's
  bool recording_ = false;
  std::vector<int64_t> flips_;
};

}  // namespace osteo::segmentation
