#include "surface/Simplification.h"

#include <algorithm>
#include <cmath>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModAspectRatioT.hh>
#include <OpenMesh/Tools/Decimater/ModHausdorffT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <OpenMesh/Tools/Decimater/Observer.hh>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include "base/ParamsJson.h"
#include "surface/HalfEdgeMesh.h"
#include "surface/SurfaceVtk.h"
#include "surface/VtkTask.h"

namespace osteo::surface {

namespace dec = OpenMesh::Decimater;

Result<Surface> decimate(const Surface& in, const DecimateParams& p, const TaskContext& ctx, double voxelMm) {
  if (auto s = osteo::validate(p); !s) return s.error();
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
  // Progress and cancel through the decimater's observer, every 1000 collapses.
  struct Watch : dec::Observer {
    const TaskContext& ctx;
    size_t total;
    Watch(const TaskContext& c, size_t n) : dec::Observer(1000), ctx(c), total(std::max<size_t>(n, 1)) {}
    void notify(size_t step) override { ctx.progress(double(step) / double(total), "decimation"); }
    bool abort() const override { return ctx.cancelled(); }
  } watch(ctx, size_t(double(in.triangles.size()) * p.reduction / 2));
  d.set_observer(&watch);
  d.decimate_to_faces(0, size_t(double(in.triangles.size()) * (1.0 - p.reduction)));
  d.set_observer(nullptr);
  if (ctx.cancelled()) return cancelledError();
  return fromHalfEdge(m);
}

Result<Surface> quadricCluster(const Surface& in, const ClusterParams& p, const TaskContext& ctx, double voxelMm) {
  for (int d : p.divisions)
    if (d < 2 || d > 2048) return badInput("quadric_clustering: divisions must be 2..2048");
  if (in.empty()) return badInput("quadric_clustering: the surface is empty");
  auto f = vtkSmartPointer<vtkQuadricClustering>::New();
  f->SetInputData(toPolyData(in));
  Vec3 lo = in.points.front(), hi = lo;
  for (const auto& q : in.points)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], q[a]);
      hi[a] = std::max(hi[a], q[a]);
    }
  std::array<int, 3> div;
  for (int a = 0; a < 3; ++a)
    div[a] = std::clamp(int(std::ceil((hi[a] - lo[a]) / (0.2 * voxelMm))), 2, p.divisions[a]);
  f->SetNumberOfDivisions(div[0], div[1], div[2]);
  f->UseInputPointsOff();
  f->AutoAdjustNumberOfDivisionsOff();
  if (auto s = runVtk(f, ctx, "quadric clustering"); !s) return s.error();
  return fromPolyData(f->GetOutput());
}

}  // namespace osteo::surface
