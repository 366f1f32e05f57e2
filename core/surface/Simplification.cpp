#include "surface/Simplification.h"

#include <vtkDecimatePro.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>

#include "pipeline/ParamsJson.h"
#include "surface/SurfaceVtk.h"
#include "surface/VtkTask.h"

namespace osteo::surface {

Result<Surface> decimate(const Surface& in, const DecimateParams& p, const TaskContext& ctx) {
  if (auto s = pipeline::validate(p); !s) return s.error();
  if (in.empty()) return badInput("decimate: the surface is empty");
  auto f = vtkSmartPointer<vtkDecimatePro>::New();
  f->SetInputData(toPolyData(in));
  f->SetTargetReduction(p.reduction);
  f->SetFeatureAngle(p.featureAngle);
  f->PreserveTopologyOn();
  f->SplittingOff();
  f->BoundaryVertexDeletionOff();
  if (auto s = runVtk(f, ctx, "decimation"); !s) return s.error();
  return fromPolyData(f->GetOutput());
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
