// The label tools in the slice views (tools/: navigate, paintbrush, polygon, bubbles behind LabelTool):
// the brush outline the views draw, and the window's events passed to the active tool.
#include "MainWindow.h"

#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QStatusBar>
#include <QTimer>
#include <algorithm>
#include <cmath>

#include "GuidePanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "tools/PolygonTool.h"
#include "document/Edit.h"
#include "io/SliceCheck.h"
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

// The active tool, shown wherever the user looks: the views' cursor carries its icon, the status
// bar and the Snake panel name it (a bubble click that lands unnoticed resets the snake).
void MainWindow::showActiveTool() {
  const LabelTool& t = *tools_[size_t(toolPanel_->tool())];
  for (SliceView* v : views_) v->setTool(t.id(), t.icon());
  const QString text = tr("Tool: %1 (%2)").arg(t.name(), t.key());
  toolIndicator_->setText(text);
  snakePanel_->setActiveTool(text + " - " + t.hint());
  statusBar()->showMessage(t.hint(), 8000);
}

// The "Next step" bar across the top (the left column is full). It follows the session by polling:
// the state it reads changes in many places, and reading it costs nothing.
void MainWindow::buildGuideDock() {
  guide_ = new GuidePanel;
  auto* d = new QDockWidget(tr("Next step"), this);
  d->setObjectName("guide");
  d->setWidget(guide_);
  addDockWidget(Qt::TopDockWidgetArea, d);
  connect(guide_, &GuidePanel::showMe, this, &MainWindow::showGuideStep);
  auto* timer = new QTimer(this);
  connect(timer, &QTimer::timeout, this, &MainWindow::updateGuide);
  timer->start(300);
  updateGuide();
}

void MainWindow::updateGuide() {
  GuideState s;
  s.scan = doc_.volume() != nullptr;
  s.defective = s.scan && !doc_.state().replaceDefective && doc_.state().cropCount() == 0 && !io::defectiveSlices(info_).empty();
  s.roi = viewState_->roi().has_value();
  s.preset = preset_->currentIndex() > 0;
  s.bubbles = !bubbles_.empty();
  s.snakeRan = runner_->latest().status.iterations > 0;
  s.labelled = std::any_of(doc_.done().begin(), doc_.done().end(),
                           [](const auto& e) { return dynamic_cast<const document::LabelMapEdit*>(e.get()) != nullptr; });
  s.surfaces = !surfaces_.empty();
  s.surfaceFailed = !failedSurfaces_.empty();
  s.tets = tets_ != nullptr;
  s.exported = lastExport_.has_value();
  guide_->setState(s);
}

void MainWindow::showGuideStep(int step) {
  auto raiseDock = [this](const char* name) { findChild<QDockWidget*>(name)->raise(); };
  switch (GuidePanel::Step(step)) {
    case GuidePanel::Open: openDicomFolderDialog(); break;
    case GuidePanel::Mend: replaceDefectiveSlices(); break;
    case GuidePanel::Roi:
      views_[0]->setFocus();
      statusBar()->showMessage(tr("Shift + drag in a slice view draws the box; drag its edges to adjust it"), 8000);
      break;
    case GuidePanel::Preset:
      preset_->setFocus();
      preset_->showPopup();
      break;
    case GuidePanel::Bubbles:
      toolPanel_->setTool(widgets::SliceTool::Bubble);
      raiseDock("snake");
      break;
    case GuidePanel::Snake:
    case GuidePanel::Finish: raiseDock("snake"); break;
    case GuidePanel::Surface:
    case GuidePanel::Tets:
    case GuidePanel::Export: raiseDock("mesh"); break;
    case GuidePanel::Done: break;
  }
}

LabelTool& MainWindow::toolOf(int view) const { return *tools_[size_t(views_[view]->tool())]; }

void MainWindow::fillPolygon(bool erase) { polygonTool_->fill(erase); }
void MainWindow::pastePolygonOnNextSlice() { polygonTool_->pasteOnNextSlice(); }

}  // namespace osteo::app
