#include "surface/Simplification.h"

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include "pipeline/ParamsJson.h"
#include "surface/HalfEdgeMesh.h"
#include "surface/SurfaceVtk.h"
#include "surface/VtkTask.h"

namespace osteo::surface {

namespace dec = OpenMesh::Decimater;

Result<Surface> decimate(const Surface& in, const DecimateParams& p, const TaskContext& ctx, double voxelMm) {
  if (auto s = pipeline::validate(p); !s) return s.error();
  if (in.empty()) return badInput("decimate: the surface is empty");
  HalfEdgeMesh m;
  if (!toHalfEdge(in, m)) return badInput("decimate: the surface is not an oriented 2-manifold");
  m.update_face_normals();
  dec::DecimaterT<HalfEdgeMesh> d(m);
  dec::ModQuadricT<HalfEdgeMesh>::Handle quadric;
  dec::ModNormalFlippingT<HalfEdgeMesh>::Handle flips;
  dec::ModAspectRatioT<HalfEdgeMesh>::Handle aspect;
  dec::ModHausdorffT<HalfEdgeMesh>::Handle hausdorff;
  d.add(quadric);
  d.add(flips);
  d.add(aspect);
  d.add(hausdorff);
  d.module(quadric).unset_max_err();
  d.module(flips).set_max_normal_deviation(p.featureAngle);
  d.module(aspect).set_aspect_ratio(float(p.maxAspect));
  d.module(aspect).set_binary(true);
  d.module(hausdorff).set_tolerance(p.maxDistance * voxelMm);
  if (!d.initialize()) return Error{ErrorKind::Internal, "decimate: OpenMesh's decimater did not initialise"};
  // In steps, so that cancel is honoured and progress shown between them. The decimater counts the
  // deleted faces until garbage collection: its goal is offset by them, and the live faces are
  // counted from the collapses (two each on a closed surface).
  const size_t start = in.triangles.size();
  const size_t target = size_t(double(start) * (1.0 - p.reduction));
  size_t faces = start;
  for (int stepNo = 1; stepNo <= 10 && faces > target; ++stepNo) {
    if (ctx.cancelled()) return cancelledError();
    ctx.progress(0.1 * (stepNo - 1), "decimation");
    const size_t goal = std::max(target, size_t(double(start) * (1.0 - p.reduction * stepNo / 10.0)));
    const size_t collapses = d.decimate_to_faces(0, goal + (start - faces));
    faces -= std::min(faces, 2 * collapses);
    if (collapses == 0) break;  // every remaining collapse breaks a bound
  }
  return fromHalfEdge(m);
}

Result<Surface> quadricCluster(const Surface& in, const ClusterParams& p, const TaskContext& ctx) {
  for (int d : p.divisions)
    if (d < 2 || d > 2048) return badInput("quadric_clustering: divisions must be 2..2048");
  if (in.empty()) return badInput("quadric_clustering: the surface is empty");
  auto f = vtkSmartPointer<vtkQuadricClustering>::New();
  f->SetInputData(toPolyData(in));
  f->SetNumberOfDivisions(p.divisions[0], p.divisions[1], p.divisions[2]);
  f->UseInputPointsOff();
  f->AutoAdjustNumberOfDivisionsOff();
  if (auto s = runVtk(f, ctx, "quadric clustering"); !s) return s.error();
  return fromPolyData(f->GetOutput());
}

}  // namespace osteo::surface
