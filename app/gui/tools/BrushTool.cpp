#include "BrushTool.h"

#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <algorithm>
#include <cmath>

#include "LabelPanel.h"
#include "MainWindow.h"
#include "ToolPanel.h"
#include "segmentation/Brush.h"

namespace osteo::app {

QString BrushTool::name() const { return QCoreApplication::translate("BrushTool", "Brush"); }
QString BrushTool::tip() const {
  return QCoreApplication::translate("BrushTool", "Paint or erase the active label (B); Shift+wheel changes the size");
}
QString BrushTool::hint() const {
  return QCoreApplication::translate("BrushTool", "Brush: drag to paint the active label (erase mode clears); Shift+wheel: size");
}

void BrushTool::press(const ToolEvent& e) {
  if (!w_.labels()) return;
  const uint8_t value = w_.toolPanel()->erasing() ? 0 : w_.labelPanel()->activeLabel();
  stroke_.emplace(*w_.labels(), value, w_.labelPanel()->drawRule());
  last_ = e.voxel;
  paintTo(e.view, e.voxel);
}

void BrushTool::move(const ToolEvent& e) {
  if (stroke_) paintTo(e.view, e.voxel);
}

void BrushTool::paintTo(int view, const Index3& voxel) {
  // From the last voxel of the stroke to this one, so that a fast drag leaves no gaps.
  const Index3 from = last_;
  int64_t steps = 0;
  for (int a = 0; a < 3; ++a) steps = std::max<int64_t>(steps, std::abs(voxel[a] - from[a]));
  const auto shape = w_.toolPanel()->brush();
  const int normal = w_.sliceView(view)->normal();
  for (int64_t s = steps > 0 ? 1 : 0; s <= steps; ++s) {
    Index3 at;
    for (int a = 0; a < 3; ++a) at[a] = from[a] + (steps ? std::llround(double(voxel[a] - from[a]) * double(s) / double(steps)) : 0);
    for (const Index3& v : segmentation::brushVoxels(w_.labels()->geom, at, normal, shape)) stroke_->paint(v[0], v[1], v[2]);
  }
  last_ = voxel;
  w_.labelsEdited();
}

void BrushTool::release(int) {
  if (!stroke_) return;
  const bool erase = w_.toolPanel()->erasing();
  // The painted preview becomes one edit, journalled before it is applied.
  w_.commitLabelEdit(stroke_->finish(), true,
                     erase ? QCoreApplication::translate("BrushTool", "Erase stroke")
                           : QCoreApplication::translate("BrushTool", "Brush stroke"));
  stroke_.reset();
}

void BrushTool::wheel(int, int steps) {
  QDoubleSpinBox* size = w_.toolPanel()->sizeBox();
  size->setValue(size->value() + steps);
}

}  // namespace osteo::app
