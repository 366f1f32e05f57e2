#pragma once
// OpenMesh's half-edge triangle mesh in double precision, and conversions to and from Surface: the
// structure decimation and remeshing edit (collapses, splits, flips need the half-edge adjacency).
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "surface/Surface.h"

namespace osteo::surface {

struct HalfEdgeTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge);
};
using HalfEdgeMesh = OpenMesh::TriMesh_ArrayKernelT<HalfEdgeTraits>;

// Fails (returns false) when a triangle cannot be added: the surface is not an oriented 2-manifold.
bool toHalfEdge(const Surface& s, HalfEdgeMesh& m);
Surface fromHalfEdge(HalfEdgeMesh& m);  // collects garbage first

}  // namespace osteo::surface
