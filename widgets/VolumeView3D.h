#pragma once
// The 3D view: the scan's three orthogonal slice planes through the crosshair, in world mm, rotated
// with the mouse (trackball), the snake's contour as a surface while it evolves, and the meshes
// (MeshScene). A click without dragging picks a mesh element; Ctrl + drag moves the active clipping
// plane along its normal (up = towards +normal).
#include <array>
#include <memory>
#include <optional>

#include "VtkRenderWidget.h"
#include "image/Crop.h"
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
  void setSlicesVisible(bool visible);  // off while meshes are shown
  // The user's choice for the slice planes: 1 opaque, between 0 and 1 translucent, 0 hidden.
  void setSliceOpacity(double opacity);
  double sliceOpacity() const { return sliceOpacity_; }
  bool slicesShown() const;  // some plane is drawn
  void setRoi(const std::optional<image::Box>& roi);  // what frameContent() frames before the contour
  // The camera, its direction kept, fitted to the meshes, else the ROI, else the snake's contour,
  // else the scan.
  void frameContent();
  MeshScene& scene() { return *scene_; }
  // The clipping planes (the active one is moved by Ctrl + drag).
  void setClipPlanes(const std::vector<volmesh::Plane>& planes, int active);
  enum class Direction { Anterior, Lateral, Superior };
  void viewFrom(Direction d);  // resets the camera to a standard view of what frameContent() frames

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
  bool contentBounds(double b[6]) const;
  void showPlanes();
  int activePlane_ = -1;
  std::optional<image::Box> roi_;
  bool slicesWanted_ = true;  // setSlicesVisible
  double sliceOpacity_ = 1;
  QPointF pressAt_;
  bool clipDrag_ = false;
  double clipStartD_ = 0;
};

}  // namespace osteo::widgets
