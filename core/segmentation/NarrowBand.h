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
// The level set is kept in blocks (BlockLevelSet): values only where the band is, so a front costs
// its band, not a volume; the forces are read from a SpeedField every front of a run shares.
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "segmentation/BlockLevelSet.h"
#include "segmentation/OwnerMap.h"
#include "segmentation/SpeedField.h"

namespace osteo::segmentation {

class NarrowBand {
 public:
  // phi: the level set (negative inside, mm) on the speed's grid padded by `pad` voxels each side
  // (the padding reads the speed of the grid's nearest voxel); spacing: the grid's.
  NarrowBand(BlockLevelSet phi, std::shared_ptr<const SpeedField> speed, int64_t pad);
  struct Step {
    double rmsChange = 0;  // of phi over the voxels next to the contour
    int64_t moved = 0;     // voxels that crossed the contour
  };
  // One iteration.
  Step iterate();
  void restart(BlockLevelSet phi);  // a new level set (rewind): the band is found again, the flips forgotten
  // The level set's far value: what the band's layers reach (bubbleBlocks needs it).
  static float farFor(const Geometry& g);
  const BlockLevelSet& levelSet() const { return phi_; }
  // Where the owner of a voxel (on the speed's grid) is neither 0 nor `self`, another front holds it
  // and the propagation is the blocked one. The map is read during iterate() and written by its
  // owner only between iterations; nullptr lifts it.
  void setOwners(const OwnerMap* owners, uint8_t self) {
    owners_ = owners;
    self_ = self;
  }
  size_t bandSize() const { return band_.size(); }
  // With recording on, the voxels whose phi changed sign (crossed the contour) are kept, in a fixed
  // order, until taken: where other fronts' barriers may have to change (LabelCompetition). Offsets
  // on the speed's grid.
  void recordFlips(bool on) { recording_ = on; }
  std::vector<int64_t> takeFlips() { return std::exchange(flips_, {}); }

 private:
  void rebuild();  // the band around the zero crossing, phi there re-distanced
  // The voxel of the speed's grid a padded voxel reads: its coordinates on that grid (the owner
  // map's) and where the speed stores it.
  struct Site {
    int64_t i, j, k, stored;
  };
  Site siteOf(const Index3& padded) const;
  float propagation(const Site& s) const {
    if (owners_) {
      const uint8_t o = owners_->at(s.i, s.j, s.k);
      if (o != 0 && o != self_) return speed_->blockedPropagation();
    }
    return speed_->propagation(s.stored);
  }
  float speedAtSurface(const Index3& c, const Site& own, float v, const float* up, const float* down) const;
  bool interior(int64_t o) const;
  BlockLevelSet phi_;
  std::shared_ptr<const SpeedField> speed_;
  int64_t pad_ = 0;
  Index3 speedDims_{0, 0, 0};
  const OwnerMap* owners_ = nullptr;
  uint8_t self_ = 0;
  std::vector<int64_t> front_;  // the zero crossing: voxels with a face neighbour on the other side
  std::vector<int64_t> band_;   // the crossing and kLayers layers either side (the PDE's stencil)
  std::vector<float> update_;
  std::vector<int32_t> inBand_;  // band voxels per block, to hand blocks the band left back
  double h_ = 1;               // the smallest spacing: the layers' step, as ITK's sparse field's
  double sc_[3] = {1, 1, 1};   // 1 / spacing
  bool recording_ = false;
  std::vector<int64_t> flips_;
};

}  // namespace osteo::segmentation
