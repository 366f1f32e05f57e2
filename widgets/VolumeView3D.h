#pragma once
// The 3D view: the scan's three orthogonal slice planes through the crosshair, in world mm, rotated
// with the mouse (trackball), the snake's contour as a surface while it evolves, and the meshes
// (MeshScene). A click without dragging picks a mesh element; Ctrl + drag moves the active clipping
// plane along its normal (up = towards +normal).
#include <array>
#include <memory>

#include "VtkRenderWidget.h"
#include "image/ContrastStretch.h"
#include "image/Volume.h"
#include "MeshScene.h"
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
  void setSlicesVisible(bool visible);
  MeshScene& scene() { return *scene_; }
  // The clipping planes (the active one is moved by Ctrl + drag).
  void setClipPlanes(const std::vector<volmesh::Plane>& planes, int active);
  enum class Direction { Anterior, Lateral, Superior };
  void viewFrom(Direction d);  // resets the camera to a standard view of the mesh (or the scan)

 signals:
  void elementPicked(int32_t element);  // -1: nothing under the click
  void clipPlanesChanged(const std::vector<osteo::volmesh::Plane>& planes);

 protected:
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  std::shared_ptr<const image::ScanVolume> volume_;
  vtkSmartPointer<vtkImageData> image_;
  std::array<vtkSmartPointer<vtkImageActor>, 3> planes_;
  vtkSmartPointer<vtkActor> contour_;
  vtkSmartPointer<vtkLookupTable> lut_;
  std::unique_ptr<MeshScene> scene_;
  int activePlane_ = -1;
  QPointF pressAt_;
  bool clipDrag_ = false;
  double clipStartD_ = 0;
};

}  // namespace osteo::widgets
