#include "surface/Smoothing.h"

#include <vtkPolyData.h>
#include <vtkSmoothPolyDataFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "pipeline/ParamsJson.h"
#include "surface/SurfaceVtk.h"
#include "surface/VtkTask.h"

namespace osteo::surface {

Result<Surface> smooth(const Surface& in, const SmoothParams& p, const TaskContext& ctx) {
  if (auto s = pipeline::validate(p); !s) return s.error();
  if (in.empty()) return badInput("smooth: the surface is empty");
  if (p.iterations == 0) return in;
  auto pd = toPolyData(in);
  Surface out;
  if (p.method == SmoothMethod::Laplacian) {
    auto f = vtkSmartPointer<vtkSmoothPolyDataFilter>::New();
    f->SetInputData(pd);
    f->SetNumberOfIterations(p.iterations);
    f->SetRelaxationFactor(p.relaxation);
    f->SetConvergence(p.convergence);
    f->FeatureEdgeSmoothingOff();
    f->BoundarySmoothingOn();
    if (auto s = runVtk(f, ctx, "Laplacian smoothing"); !s) return s.error();
    out = fromPolyData(f->GetOutput());
  } else {
    auto f = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
    f->SetInputData(pd);
    f->SetNumberOfIterations(p.iterations);
    f->SetPassBand(p.passBand);
    f->NormalizeCoordinatesOn();  // numerically stable for any scale
    f->FeatureEdgeSmoothingOff();
    f->BoundarySmoothingOn();
    f->NonManifoldSmoothingOn();
    if (auto s = runVtk(f, ctx, "windowed-sinc smoothing"); !s) return s.error();
    out = fromPolyData(f->GetOutput());
  }
  return out;
}

}  // namespace osteo::surface
