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

#include <QMouseEvent>
#include <algorithm>
#include <cmath>

#include "surface/SurfaceVtk.h"

namespace osteo::widgets {

VolumeView3D::VolumeView3D(QWidget* parent) : VtkRenderWidget(parent) {
  renderer()->SetBackground(0.08, 0.08, 0.1);
  for (auto& p : planes_) {
    p = vtkSmartPointer<vtkImageActor>::New();
    p->GetProperty()->SetInterpolationTypeToNearest();
    p->PickableOff();
  }
  scene_ = std::make_unique<MeshScene>(renderer());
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

void VolumeView3D::setSlicesVisible(bool visible) {
  slicesWanted_ = visible;
  showPlanes();
}

void VolumeView3D::setSliceOpacity(double opacity) {
  sliceOpacity_ = std::clamp(opacity, 0.0, 1.0);
  showPlanes();
}

bool VolumeView3D::slicesShown() const { return planes_[0]->GetVisibility() != 0; }

void VolumeView3D::showPlanes() {
  for (auto& p : planes_) {
    p->SetVisibility(slicesWanted_ && sliceOpacity_ > 0);
    p->SetOpacity(sliceOpacity_);
  }
  update();
}

bool VolumeView3D::contentBounds(double b[6]) const {
  if (scene_->hasMesh()) {
    const auto mb = scene_->meshBounds();
    std::copy(mb.begin(), mb.end(), b);
    return true;
  }
  if (!volume_) return false;
  if (!roi_ && showsContour()) {
    contour_->GetBounds(b);
    if (b[0] <= b[1]) return true;
  }
  const auto& g = volume_->geom;
  const image::Box box = roi_ ? *roi_ : image::Box{{0, 0, 0}, {g.dims[0] - 1, g.dims[1] - 1, g.dims[2] - 1}};
  const Vec3 lo = g.toWorld({double(box.lo[0]), double(box.lo[1]), double(box.lo[2])}),
             hi = g.toWorld({double(box.hi[0]), double(box.hi[1]), double(box.hi[2])});
  for (int a = 0; a < 3; ++a) {
    b[2 * a] = std::min(lo[a], hi[a]);
    b[2 * a + 1] = std::max(lo[a], hi[a]);
  }
  return true;
}

void VolumeView3D::setRoi(const std::optional<image::Box>& roi) { roi_ = roi; }

void VolumeView3D::frameContent() {
  double b[6];
  if (!contentBounds(b)) return;
  renderer()->ResetCamera(b);
  update();
}

void VolumeView3D::setClipPlanes(const std::vector<volmesh::Plane>& planes, int active) {
  activePlane_ = active;
  scene_->setClipPlanes(planes);
  update();
}

void VolumeView3D::viewFrom(Direction d) {
  auto* cam = renderer()->GetActiveCamera();
  double b[6];
  if (!contentBounds(b)) return;
  const double c[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  // Patient LPS axes: anterior is -y, the right side -x, superior +z.
  static constexpr double kFrom[3][3] = {{0, -1, 0}, {-1, 0, 0}, {0, 0, 1}};
  static constexpr double kUp[3][3] = {{0, 0, 1}, {0, 0, 1}, {0, -1, 0}};
  const int i = int(d);
  cam->SetFocalPoint(c);
  cam->SetPosition(c[0] + kFrom[i][0], c[1] + kFrom[i][1], c[2] + kFrom[i][2]);
  cam->SetViewUp(kUp[i][0], kUp[i][1], kUp[i][2]);
  renderer()->ResetCamera(b);
  update();
}

void VolumeView3D::mousePressEvent(QMouseEvent* e) {
  pressAt_ = e->position();
  const auto& planes = scene_->clipPlanes();
  clipDrag_ = e->button() == Qt::LeftButton && (e->modifiers() & Qt::ControlModifier) && activePlane_ >= 0 &&
              activePlane_ < int(planes.size());
  if (clipDrag_) {
    clipStartD_ = planes[size_t(activePlane_)].d;
    return;
  }
  VtkRenderWidget::mousePressEvent(e);
}

void VolumeView3D::mouseMoveEvent(QMouseEvent* e) {
  if (!clipDrag_) return VtkRenderWidget::mouseMoveEvent(e);
  // Millimetres per pixel at the focal point, so the plane follows the pointer.
  auto* cam = renderer()->GetActiveCamera();
  const double mmPerPx = 2 * cam->GetDistance() * std::tan(cam->GetViewAngle() * M_PI / 360) / std::max(1, height());
  auto planes = scene_->clipPlanes();
  auto& p = planes[size_t(activePlane_)];
  const double len = std::sqrt(p.a * p.a + p.b * p.b + p.c * p.c);
  p.d = clipStartD_ + (e->position().y() - pressAt_.y()) * mmPerPx * len;  // up: the plane moves along +normal
  scene_->setClipPlanes(planes);
  update();
  emit clipPlanesChanged(planes);
}

void VolumeView3D::mouseReleaseEvent(QMouseEvent* e) {
  if (clipDrag_) {
    clipDrag_ = false;
    return;
  }
  VtkRenderWidget::mouseReleaseEvent(e);
  if (e->button() == Qt::LeftButton && QLineF(pressAt_, e->position()).length() < 3 && scene_->hasMesh()) {
    const qreal dpr = devicePixelRatioF();
    emit elementPicked(scene_->pick(int(e->position().x() * dpr), int((height() - e->position().y()) * dpr)));
  }
}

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
  showPlanes();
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
