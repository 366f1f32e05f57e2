#include "VolumeView3D.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkImageActor.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkImageProperty.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkShortArray.h>

#include <algorithm>

#include "surface/SurfaceVtk.h"

namespace osteo::widgets {

VolumeView3D::VolumeView3D(QWidget* parent) : VtkRenderWidget(parent) {
  renderer()->SetBackground(0.08, 0.08, 0.1);
  for (auto& p : planes_) {
    p = vtkSmartPointer<vtkImageActor>::New();
    p->GetProperty()->SetInterpolationTypeToNearest();
  }
}

VolumeView3D::~VolumeView3D() = default;

void VolumeView3D::setContour(const surface::Surface* s) {
  if (!contour_) {
    contour_ = vtkSmartPointer<vtkActor>::New();
    contour_->SetMapper(vtkSmartPointer<vtkPolyDataMapper>::New());
    contour_->GetProperty()->SetColor(1.0, 0.9, 0.0);
    renderer()->AddActor(contour_);
  }
  contour_->SetVisibility(s != nullptr);
  if (s) vtkPolyDataMapper::SafeDownCast(contour_->GetMapper())->SetInputData(surface::toPolyData(*s));
  update();
}

bool VolumeView3D::showsContour() const { return contour_ && contour_->GetVisibility(); }

void VolumeView3D::setVolume(std::shared_ptr<const image::ScanVolume> volume) {
  volume_ = std::move(volume);
  for (auto& p : planes_) renderer()->RemoveViewProp(p);
  if (!volume_) return;
  const auto& g = volume_->geom;
  // Wrap the scan's buffer without copying (VTK must not free it: save = 1).
  image_ = vtkSmartPointer<vtkImageData>::New();
  image_->SetDimensions(int(g.dims[0]), int(g.dims[1]), int(g.dims[2]));
  image_->SetSpacing(g.spacing.data());
  image_->SetOrigin(g.origin.data());
  auto array = vtkSmartPointer<vtkShortArray>::New();
  array->SetArray(const_cast<int16_t*>(volume_->data.data()), vtkIdType(volume_->data.size()), 1);
  image_->GetPointData()->SetScalars(array);
  for (auto& p : planes_) {
    p->GetMapper()->SetInputData(image_);
    renderer()->AddViewProp(p);
  }
  setCursor3({g.dims[0] / 2, g.dims[1] / 2, g.dims[2] / 2});
  renderer()->ResetCamera();
  renderer()->GetActiveCamera()->Elevation(-60);
  renderer()->GetActiveCamera()->Azimuth(30);
  renderer()->ResetCamera();
  update();
}

void VolumeView3D::setCursor3(const Index3& c) {
  if (!volume_) return;
  const auto& d = volume_->geom.dims;
  planes_[0]->SetDisplayExtent(int(c[0]), int(c[0]), 0, int(d[1] - 1), 0, int(d[2] - 1));  // sagittal
  planes_[1]->SetDisplayExtent(0, int(d[0] - 1), int(c[1]), int(c[1]), 0, int(d[2] - 1));  // coronal
  planes_[2]->SetDisplayExtent(0, int(d[0] - 1), 0, int(d[1] - 1), int(c[2]), int(c[2]));  // axial
  update();
}

void VolumeView3D::setDisplay(const image::StretchParams& stretch, double window, double level) {
  // A table over the CT range, one entry per 4 HU: fine enough for any curve a user drags.
  constexpr double lo = -2048, hi = 6144;
  constexpr int n = 2048;
  if (!lut_) lut_ = vtkSmartPointer<vtkLookupTable>::New();
  lut_->SetNumberOfTableValues(n);
  lut_->SetTableRange(lo, hi);
  const double w = std::max(1.0, window), bottom = level - w / 2;
  for (int i = 0; i < n; ++i) {
    const double x = lo + (hi - lo) * (i + 0.5) / n;
    const double g = std::clamp((image::stretchValue(stretch, x) - bottom) / w, 0.0, 1.0);
    lut_->SetTableValue(i, g, g, g, 1.0);
  }
  lut_->Modified();
  for (auto& p : planes_) {
    p->GetProperty()->SetLookupTable(lut_);
    p->GetProperty()->UseLookupTableScalarRangeOn();
  }
  update();
}

}  // namespace osteo::widgets
