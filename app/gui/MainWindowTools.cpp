// The label tools in the slice views (tools/: navigate, paintbrush, polygon, bubbles behind LabelTool):
// the brush outline the views draw, and the window's events passed to the active tool.
#include "MainWindow.h"

#include <algorithm>
#include <cmath>

#include "ToolPanel.h"
#include "tools/PolygonTool.h"
#include "segmentation/Brush.h"

namespace osteo::app {

using widgets::SliceView;

void MainWindow::updateBrushOutline() {
  if (!doc_.volume()) return;
  const auto b = toolPanel_->brush();
  for (SliceView* v : views_) {
    // The footprint's extent: whole voxels, as brushVoxels covers them.
    auto extent = [&](int axis) {
      const double sp = doc_.volume()->geom.spacing[axis];
      return double(std::max<int64_t>(1, std::llround(b.inMm ? b.size / sp : b.size))) * sp;
    };
    v->setBrushOutline(extent(v->axisU()), extent(v->axisV()), b.round);
  }
}

LabelTool& MainWindow::toolOf(int view) const { return *tools_[size_t(views_[view]->tool())]; }

void MainWindow::fillPolygon(bool erase) { polygonTool_->fill(erase); }
void MainWindow::pastePolygonOnNextSlice() { polygonTool_->pasteOnNextSlice(); }

}  // namespace osteo::app
