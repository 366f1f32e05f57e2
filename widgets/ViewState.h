#pragma once
// What the slice views show in common: the linked crosshair, the window/level and the box ROI. The
// views observe one ViewState and write to it when the user moves the crosshair, drags the window or
// draws the ROI, so every view (and whoever else listens: the 3D view, the histogram, the journal)
// follows from one place.
#include <QObject>
#include <optional>

#include "base/Geometry.h"
#include "image/Crop.h"

namespace osteo::widgets {

class ViewState : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  const Index3& cursor() const { return cursor_; }
  double window() const { return window_; }
  double level() const { return level_; }
  const std::optional<image::Box>& roi() const { return roi_; }
  // Each tells its listeners only when the value changes (and returns whether it did).
  bool setCursor(const Index3& voxel);
  bool setWindowLevel(double window, double level);  // the window is at least 1 HU
  bool setRoi(const std::optional<image::Box>& roi);

 signals:
  void cursorChanged(const Index3& voxel);
  void windowLevelChanged(double window, double level);
  void roiChanged(const std::optional<image::Box>& roi);

 private:
  Index3 cursor_{0, 0, 0};
  double window_ = 2000, level_ = 300;  // bone preset
  std::optional<image::Box> roi_;
};

}  // namespace osteo::widgets
