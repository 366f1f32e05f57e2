#pragma once
// The 3D view: the scan's three orthogonal slice planes through the crosshair, in world mm, rotated
// with the mouse (trackball). Surfaces join it with the meshing issues.
#include <array>
#include <memory>

#include "VtkRenderWidget.h"
#include "image/Volume.h"

class vtkImageActor;
class vtkImageData;

namespace osteo::widgets {

class VolumeView3D : public VtkRenderWidget {
  Q_OBJECT
 public:
  explicit VolumeView3D(QWidget* parent = nullptr);
  ~VolumeView3D() override;
  void setVolume(std::shared_ptr<const image::ScanVolume> volume);
  void setCursor3(const Index3& voxel);
  void setWindowLevel(double window, double level);

 private:
  std::shared_ptr<const image::ScanVolume> volume_;
  vtkSmartPointer<vtkImageData> image_;
  std::array<vtkSmartPointer<vtkImageActor>, 3> planes_;
};

}  // namespace osteo::widgets
