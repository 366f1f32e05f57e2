#include "ViewState.h"

#include <algorithm>

namespace osteo::widgets {

bool ViewState::setCursor(const Index3& voxel) {
  if (voxel == cursor_) return false;
  cursor_ = voxel;
  emit cursorChanged(voxel);
  return true;
}

bool ViewState::setWindowLevel(double window, double level) {
  window = std::max(1.0, window);
  if (window == window_ && level == level_) return false;
  window_ = window;
  level_ = level;
  emit windowLevelChanged(window, level);
  return true;
}

bool ViewState::setRoi(const std::optional<image::Box>& roi) {
  if (roi == roi_) return false;
  roi_ = roi;
  emit roiChanged(roi);
  return true;
}

}  // namespace osteo::widgets
