#pragma once
// One slice of a scan in a plane (axial, sagittal, coronal), drawn with QPainter at the scan's mm
// aspect ratio, with the linked crosshair, orientation letters (R/L, A/P, S/I for an axially
// acquired scan), a scale bar and the slice number.
// Mouse (ITK-SNAP-like): left click/drag moves the crosshair, wheel or Up/Down / PageUp/PageDown
// scroll slices, right drag sets window (horizontal) and level (vertical), Ctrl+wheel zooms,
// middle drag pans, Shift+left drag draws the box ROI (or moves the edge of the box it starts on).
// The view reads the scan; it never changes it.
#include <QImage>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "image/Crop.h"
#include "segmentation/IntensityRegion.h"
#include "image/Volume.h"

namespace osteo::widgets {

enum class SliceOrientation { Axial, Sagittal, Coronal };

class SliceView : public QWidget {
  Q_OBJECT
 public:
  explicit SliceView(SliceOrientation o, QWidget* parent = nullptr);

  void setVolume(std::shared_ptr<const image::ScanVolume> volume);
  void setCursor3(const Index3& voxel);  // the crosshair; the slice shown is its index along the normal
  void setWindowLevel(double window, double level);
  void setRoi(const std::optional<image::Box>& roi);
  // The bone probability map P in [-1, 1] (intensity region) as a red overlay where P > 0.
  void setIntensityRegion(const std::optional<segmentation::IntensityRegionParams>& p);
  Index3 cursor3() const { return cursor_; }
  int64_t slice() const;
  int64_t sliceCount() const;
  double window() const { return window_; }
  double level() const { return level_; }
  SliceOrientation orientation() const { return orientation_; }
  // Widget position of the centre of in-plane voxel (u, v): for tests and overlays.
  QPointF widgetPoint(double u, double v) const;

 signals:
  void cursorMoved(const Index3& voxel);
  void windowLevelChanged(double window, double level);
  void hovered(const Index3& voxel, int hu);  // the voxel under the mouse and its value
  // The ROI drawn or adjusted here: in-plane bounds set, the normal's range kept (or the whole).
  void roiChanged(const image::Box& roi);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  int axisU() const;
  int axisV() const;
  int normal() const;
  bool flipV() const;  // sagittal and coronal show superior at the top
  QRectF imageRect() const;
  bool voxelAt(const QPointF& p, Index3& voxel) const;
  void rebuildImage();
  void stepSlice(int delta);
  void dragRoi(const QPointF& p);

  SliceOrientation orientation_;
  std::shared_ptr<const image::ScanVolume> volume_;
  Index3 cursor_{0, 0, 0};
  double window_ = 2000, level_ = 300;  // bone preset
  double zoom_ = 1.0;
  QPointF pan_{0, 0};
  QImage image_;
  bool imageValid_ = false;
  std::vector<QRgb> lut_;  // int16 value -> colour; rebuilt when window/level or the region change
  enum class Drag { None, Cursor, WindowLevel, Pan, Roi };
  Drag drag_ = Drag::None;
  QPointF dragStart_;
  double dragWindow_ = 0, dragLevel_ = 0;
  QPointF dragPan_;
  std::optional<image::Box> roi_;
  std::optional<segmentation::IntensityRegionParams> region_;
  image::Box roiStart_;
  int roiEdge_ = -1;  // 0 left, 1 right, 2 top, 3 bottom while moving an edge; -1 drawing a new box
  Index3 roiAnchor_{0, 0, 0};
};

}  // namespace osteo::widgets
