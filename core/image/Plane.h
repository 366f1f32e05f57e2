#pragma once
// The plane a 2D filter runs in. Voxel axes are taken as an axial acquisition (i: right->left,
// j: anterior->posterior, k: along the body), so a sagittal slice is the (j, k) image at fixed i.
#include <nlohmann/json.hpp>

namespace osteo::image {

enum class Plane { Sagittal, Axial, Coronal, Volume3D };

NLOHMANN_JSON_SERIALIZE_ENUM(Plane, {{Plane::Sagittal, "sagittal"},
                                     {Plane::Axial, "axial"},
                                     {Plane::Coronal, "coronal"},
                                     {Plane::Volume3D, "3d"}})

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
