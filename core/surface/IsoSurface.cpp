#include "surface/IsoSurface.h"

#include <vtkDiscreteFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <string>

#include "image/Crop.h"
#include "surface/SurfaceVtk.h"
#include "surface/VtkTask.h"

namespace osteo::surface {

namespace {

// The surface around the voxels `in` takes; `what` names them in the error when there are none.
template <class In>
Result<Surface> isoSurfaceOf(const image::LabelVolume& labels, In in, const std::string& what, const TaskContext& ctx) {
  const Geometry& g = labels.geom;
  const image::Box found = image::boundsOf(labels, in);
  if (found.holdsNothing()) return badInput(what + " is empty or absent from the label map");
  const Index3 &lo = found.lo, &hi = found.hi;
  // The label's bounding box plus one voxel of background on every side, in index space.
  auto img = vtkSmartPointer<vtkImageData>::New();
  int ext[3];
  for (int a = 0; a < 3; ++a) ext[a] = int(hi[a] - lo[a] + 3);
  img->SetDimensions(ext);
  img->SetOrigin(double(lo[0] - 1), double(lo[1] - 1), double(lo[2] - 1));
  img->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* dst = static_cast<uint8_t*>(img->GetScalarPointer());
  std::fill(dst, dst + int64_t(ext[0]) * ext[1] * ext[2], 0);
  for (int64_t k = lo[2]; k <= hi[2]; ++k)
    for (int64_t j = lo[1]; j <= hi[1]; ++j)
      for (int64_t i = lo[0]; i <= hi[0]; ++i)
        if (in(labels.at(i, j, k)))
          dst[(i - lo[0] + 1) + ext[0] * ((j - lo[1] + 1) + int64_t(ext[1]) * (k - lo[2] + 1))] = 1;
  auto fe = vtkSmartPointer<vtkDiscreteFlyingEdges3D>::New();
  fe->SetInputData(img);
  fe->SetValue(0, 1);
  fe->ComputeNormalsOff();
  fe->ComputeGradientsOff();
  fe->ComputeScalarsOff();
  if (auto s = runVtk(fe, ctx, "iso-surface"); !s) return s.error();
  Surface s = fromPolyData(fe->GetOutput());
  for (auto& pt : s.points) pt = g.toWorld(pt);
  if (signedVolume(s) < 0)
    for (auto& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

}  // namespace

Result<Surface> isoSurface(const image::LabelVolume& labels, const IsoSurfaceParams& p, const TaskContext& ctx) {
  const uint8_t value = uint8_t(p.label);
  return isoSurfaceOf(labels, [value](uint8_t v) { return v == value; }, "label " + std::to_string(p.label), ctx);
}

Result<Surface> boneSurface(const image::LabelVolume& labels, const TaskContext& ctx) {
  return isoSurfaceOf(labels, [](uint8_t v) { return v != 0; }, "every label", ctx);
}

}  // namespace osteo::surface
