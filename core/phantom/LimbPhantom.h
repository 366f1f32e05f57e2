#pragma once
// A procedural CT of a lower leg with its ground truth: skin, fat, muscle, a tibia and a fibula (cortical
// shell around marrow, cancellous bone in the flared proximal end), the scanner table under the leg,
// Gaussian noise and streak artefacts. Deterministic from the seed. It is the bundled default scan
// and the basis of the accuracy tests.
#include <cstdint>
#include <vector>

#include "image/Volume.h"
#include "io/Scan.h"
#include "base/Params.h"
#include "segmentation/Bubble.h"

namespace osteo::phantom {

struct LimbPhantomParams {
  static constexpr const char* kStage = "phantom";
  static constexpr int kVersion = 1;
  uint64_t seed = 1;
  int64_t nx = 128, ny = 128, nz = 96;  // voxels
  double pixelMm = 0.9, sliceMm = 1.25; // spacing
  double noiseHu = 25;                  // standard deviation of the Gaussian noise
  bool streaks = true;                  // radial streaks in every 12th slice
  double vesselHu = 0;                  // a contrast-filled artery in the muscle as bright as this (0: none)
  template <class V>
  void visit(V& v) {
    v("seed", seed, Range{0, 1e18}, "Random seed");
    v("nx", nx, Range{32, 1024}, "Columns");
    v("ny", ny, Range{32, 1024}, "Rows");
    v("nz", nz, Range{8, 2048}, "Slices");
    v("pixel_mm", pixelMm, Range{0.1, 5}, "Pixel spacing (mm)");
    v("slice_mm", sliceMm, Range{0.1, 10}, "Slice spacing (mm)");
    v("noise_hu", noiseHu, Range{0, 500}, "Noise standard deviation (HU)");
    v("streaks", streaks, kAny, "Add streak artefacts");
    v("vessel_hu", vesselHu, Range{0, 3071}, "HU of a contrast-filled artery beside the tibia (0: none)");
  }
};

inline constexpr uint8_t kTibiaLabel = 6;   // as in LabelTable::bones()
inline constexpr uint8_t kFibulaLabel = 7;

struct LimbPhantom {
  image::ScanVolume scan;   // HU
  image::LabelVolume truth; // 0, kTibiaLabel, kFibulaLabel (bone = cortex + marrow)
  image::LabelVolume vessel; // 1 inside the artery (none when vesselHu is 0)
  std::vector<segmentation::Bubble> tibiaBubbles, fibulaBubbles;  // seeds inside each cortex
};

LimbPhantom makeLimbPhantom(const LimbPhantomParams& p);

// The phantom as a scan, with its metadata: the workstation's bundled default.
io::Scan phantomScan(const LimbPhantomParams& p = {});

}  // namespace osteo::phantom
