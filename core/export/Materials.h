#pragma once
// Element materials for the FE deck:
//  - homogeneous: one linear-elastic material (cortical bone by default), one card per bone;
//  - hu: Bonemat-style, from the CT under each element: apparent density rho = a + b * HU (g/cm^3),
//    E = c * rho^d (MPa), binned into `bins` materials of equal E width (each bin gets its mean E).
#include <string>
#include <vector>

#include "base/EnumJson.h"
#include "base/Result.h"
#include "image/Volume.h"
#include "base/Params.h"
#include "volmesh/TetMesh.h"

namespace osteo::exporter {

enum class MaterialMode { Homogeneous, Hu };
inline constexpr std::array<std::pair<MaterialMode, const char*>, 2> kMaterialNames{
    {{MaterialMode::Homogeneous, "homogeneous"}, {MaterialMode::Hu, "hu"}}};
inline void to_json(nlohmann::json& j, MaterialMode m) { enumToJson(j, m, kMaterialNames); }
inline void from_json(const nlohmann::json& j, MaterialMode& m) { enumFromJson(j, m, kMaterialNames); }

struct MaterialParams {
  static constexpr const char* kStage = "materials";
  static constexpr int kVersion = 1;
  MaterialMode mode = MaterialMode::Homogeneous;
  double youngMpa = 17000;   // cortical bone, homogeneous mode
  double poisson = 0.3;
  double densityA = 0.0;     // rho = a + b * HU, g/cm^3 (the scan's calibration)
  double densityB = 0.0008;
  double modulusC = 6850;    // E = c * rho^d, MPa (Morgan et al. 2003, pooled anatomical sites)
  double modulusD = 1.49;
  double minYoungMpa = 10;   // floor for marrow and soft tissue under elements
  int bins = 10;
  template <class V>
  void visit(V& v) {
    v("materials", mode, kAny, "homogeneous or hu (Bonemat-style from the scan)");
    v("young_mpa", youngMpa, Range{1e-3, 1e7}, "Young's modulus E of the homogeneous material (MPa)");
    v("poisson", poisson, Range{0, 0.499}, "Poisson's ratio");
    v("density_a", densityA, Range{-10, 10}, "Calibration rho = a + b HU: a (g/cm^3)");
    v("density_b", densityB, Range{-1, 1}, "Calibration rho = a + b HU: b (g/cm^3 per HU)");
    v("modulus_c", modulusC, Range{0, 1e7}, "E = c rho^d: c (MPa)");
    v("modulus_d", modulusD, Range{0, 10}, "E = c rho^d: d");
    v("min_young_mpa", minYoungMpa, Range{1e-3, 1e7}, "Smallest E assigned (MPa)");
    v("bins", bins, Range{1, 1000}, "Number of material cards (hu)");
  }
};

struct MaterialAssignment {
  std::vector<double> youngMpa;     // per material card
  std::vector<int32_t> material;    // per element, index into youngMpa
  double poisson = 0.3;
};

// Refuses a scan that more than 1 % of the labelled voxels (of `label`, or of any label if 0) lie
// outside: checked before meshing, so a scan of another patient position never costs a mesh run.
Status checkScanCovers(const image::ScanVolume& scan, const image::LabelVolume& labels, uint8_t label = 0);

// `scan` is required for hu mode (HU sampled at each element's centroid, trilinear).
Result<MaterialAssignment> assignMaterials(const volmesh::TetMesh& m, const MaterialParams& p,
                                           const image::ScanVolume* scan);

}  // namespace osteo::exporter
