#pragma once
// The 3D view: the scan's three orthogonal slice planes through the crosshair, in world mm, rotated
// with the mouse (trackball), and the snake's contour as a surface while it evolves.
#include <array>
#include <memory>

#include "VtkRenderWidget.h"
#include "image/ContrastStretch.h"
#include "image/Volume.h"
#include "surface/Surface.h"

class vtkImageActor;
class vtkImageData;
class vtkActor;
class vtkLookupTable;

namespace osteo::widgets {

class VolumeView3D : public VtkRenderWidget {
  Q_OBJECT
 public:
  explicit VolumeView3D(QWidget* parent = nullptr);
  ~VolumeView3D() override;
  void setVolume(std::shared_ptr<const image::ScanVolume> volume);
  void setCursor3(const Index3& voxel);
  // Grey as in the slice views: the window/level of the stretch curve's output.
  void setDisplay(const image::StretchParams& stretch, double window, double level);
  void setContour(const surface::Surface* s);  // nullptr hides it
  bool showsContour() const;

 private:
  std::shared_ptr<const image::ScanVolume> volume_;
  vtkSmartPointer<vtkImageData> image_;
  std::array<vtkSmartPointer<vtkImageActor>, 3> planes_;
  vtkSmartPointer<vtkActor> contour_;
  vtkSmartPointer<vtkLookupTable> lut_;
};

}  // namespace osteo::widgets
