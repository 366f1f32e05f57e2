#pragma once
// The plane a 2D filter runs in. Voxel axes are taken as an axial acquisition (i: right->left,
// j: anterior->posterior, k: along the body), so a sagittal slice is the (j, k) image at fixed i.
#include "base/EnumJson.h"

namespace osteo::image {

enum class Plane { Sagittal, Axial, Coronal, Volume3D };

inline constexpr std::array<std::pair<Plane, const char*>, 4> kPlaneNames{
    {{Plane::Sagittal, "sagittal"}, {Plane::Axial, "axial"}, {Plane::Coronal, "coronal"}, {Plane::Volume3D, "3d"}}};
inline void to_json(nlohmann::json& j, Plane p) { enumToJson(j, p, kPlaneNames); }
inline void from_json(const nlohmann::json& j, Plane& p) { enumFromJson(j, p, kPlaneNames); }

// The voxel axis normal to the plane (0 = i, 1 = j, 2 = k), or -1 for Volume3D.
inline int normalAxis(Plane p) {
  switch (p) {
    case Plane::Sagittal: return 0;
    case Plane::Coronal: return 1;
    case Plane::Axial: return 2;
    case Plane::Volume3D: return -1;
  }
  return -1;
}

}  // namespace osteo::image
