// The label tools in the slice views: the paintbrush (2D/3D, paint or erase) and the polygon (draw, move its vertices, fill or erase, paste on the next slice), each edit one undoable label change.
#include "MainWindow.h"

#include <QDoubleSpinBox>
#include <QStatusBar>
#include <algorithm>
#include <cmath>

#include "FilterPanel.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "base/JsonInteger.h"
#include "base/ParamsJson.h"
#include "document/Project.h"
#include "segmentation/Brush.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/HoleFill.h"

namespace osteo::app {

using widgets::SliceTool;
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

void MainWindow::paintBrush(int view, const Index3& voxel) {
  // From the last voxel of the stroke to this one, so that a fast drag leaves no gaps.
  const Index3 from = lastBrushVoxel_;
  int64_t steps = 0;
  for (int a = 0; a < 3; ++a) steps = std::max<int64_t>(steps, std::abs(voxel[a] - from[a]));
  const auto shape = toolPanel_->brush();
  for (int64_t s = steps > 0 ? 1 : 0; s <= steps; ++s) {
    Index3 at;
    for (int a = 0; a < 3; ++a) at[a] = from[a] + (steps ? std::llround(double(voxel[a] - from[a]) * double(s) / double(steps)) : 0);
    for (const Index3& v : segmentation::brushVoxels(doc_.labels()->geom, at, views_[view]->normal(), shape)) stroke_->paint(v[0], v[1], v[2]);
  }
  lastBrushVoxel_ = voxel;
  labelsEdited();
}

void MainWindow::showPolygon() {
  for (int i = 0; i < 3; ++i)
    views_[i]->setPolygon(i == polygon_.view ? polygon_.uv : std::vector<QPointF>{}, polygon_.closed, polygon_.slice);
}

void MainWindow::onToolPressed(int view, const Index3& voxel, const QPointF& uv, Qt::KeyboardModifiers) {
  if (!doc_.labels()) return;
  SliceView* v = views_[view];
  switch (v->tool()) {
    case SliceTool::Brush: {
      const uint8_t value = toolPanel_->erasing() ? 0 : labelPanel_->activeLabel();
      stroke_.emplace(*doc_.labels(), value, labelPanel_->drawRule());
      lastBrushVoxel_ = voxel;
      paintBrush(view, voxel);
      break;
    }
    case SliceTool::Polygon: {
      if (polygon_.view != view || polygon_.slice != v->slice()) polygon_ = {{}, view, v->slice(), false};
      // A press on a vertex (within 6 px) moves it; on the first vertex of an open polygon, closes it.
      polygonDrag_ = -1;
      const QPointF at = v->widgetPoint(uv.x(), uv.y());
      for (size_t i = 0; i < polygon_.uv.size(); ++i)
        if (QLineF(v->widgetPoint(polygon_.uv[i].x(), polygon_.uv[i].y()), at).length() < 6) polygonDrag_ = int(i);
      if (polygonDrag_ == 0 && !polygon_.closed && polygon_.uv.size() >= 3) {
        polygon_.closed = true;
        polygonDrag_ = -1;
      } else if (polygonDrag_ < 0 && !polygon_.closed) {
        polygon_.uv.push_back(uv);
      }
      showPolygon();
      break;
    }
    case SliceTool::Bubble: {
      // A press inside a bubble's circle selects it and starts moving it; elsewhere places a new one.
      const auto& g = doc_.volume()->geom;
      int hit = -1;
      for (size_t i = 0; i < bubbles_.size(); ++i) {
        const auto& b = bubbles_[i];
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
          const double d = double(voxel[a] - b.center[a]) * g.spacing[a];
          d2 += d * d;
        }
        if (d2 <= b.radiusMm * b.radiusMm) hit = int(i);
      }
      if (hit >= 0) {
        movingBubble_ = true;
        setBubbles(bubbles_, hit);
      } else {
        auto b = bubbles_;
        b.push_back({voxel, snakePanel_->radius()});
        setBubbles(std::move(b), int(bubbles_.size()));
        movingBubble_ = false;
      }
      break;
    }
    case SliceTool::Navigate: break;
  }
}

void MainWindow::onToolMoved(int view, const Index3& voxel, const QPointF& uv) {
  SliceView* v = views_[view];
  if (v->tool() == SliceTool::Brush && stroke_) paintBrush(view, voxel);
  if (v->tool() == SliceTool::Polygon && polygonDrag_ >= 0 && polygon_.view == view) {
    polygon_.uv[size_t(polygonDrag_)] = uv;
    showPolygon();
  }
  if (v->tool() == SliceTool::Bubble && movingBubble_ && selectedBubble_ >= 0) {
    auto b = bubbles_;
    Index3& c = b[size_t(selectedBubble_)].center;
    c[v->axisU()] = voxel[v->axisU()];
    c[v->axisV()] = voxel[v->axisV()];
    setBubbles(std::move(b), selectedBubble_);
  }
}

void MainWindow::onToolReleased(int) {
  if (stroke_) {
    const bool erase = toolPanel_->erasing();
    commitLabelEdit(stroke_->finish(), true, erase ? tr("Erase stroke") : tr("Brush stroke"));
    stroke_.reset();
  }
  polygonDrag_ = -1;
  movingBubble_ = false;
}

void MainWindow::onToolDoubleClicked(int view, const QPointF&) {
  if (views_[view]->tool() == SliceTool::Polygon && polygon_.view == view && polygon_.uv.size() >= 3) {
    // The double-click's first press added a vertex on top of the last one: drop the duplicate.
    if (polygon_.uv.size() > 3 && QLineF(polygon_.uv.back(), polygon_.uv[polygon_.uv.size() - 2]).length() < 1)
      polygon_.uv.pop_back();
    polygon_.closed = true;
    showPolygon();
  }
}

void MainWindow::onToolWheel(int view, int steps) {
  const SliceTool t = views_[view]->tool();
  if (t == SliceTool::Bubble && selectedBubble_ >= 0) {
    auto b = bubbles_;
    double& r = b[size_t(selectedBubble_)].radiusMm;
    r = std::clamp(r * std::pow(1.1, steps), 0.5, 100.0);
    setBubbles(std::move(b), selectedBubble_);
  } else if (t == SliceTool::Brush) {
    toolPanel_->sizeBox()->setValue(toolPanel_->sizeBox()->value() + steps);
  }
}

void MainWindow::onToolKey(int view, int key) {
  const SliceTool t = views_[view]->tool();
  if (t == SliceTool::Polygon) {
    if (key == Qt::Key_Return || key == Qt::Key_Enter) fillPolygon(false);
    else if (key == Qt::Key_Escape) {
      polygon_ = {};
      showPolygon();
    } else if ((key == Qt::Key_Backspace || key == Qt::Key_Delete) && !polygon_.uv.empty() && !polygon_.closed) {
      polygon_.uv.pop_back();
      showPolygon();
    }
  } else if (t == SliceTool::Bubble && (key == Qt::Key_Delete || key == Qt::Key_Backspace) && selectedBubble_ >= 0) {
    auto b = bubbles_;
    b.erase(b.begin() + selectedBubble_);
    setBubbles(std::move(b), std::min(selectedBubble_, int(b.size()) - 1));
  }
}

void MainWindow::fillPolygon(bool erase) {
  if (!doc_.labels() || polygon_.view < 0 || polygon_.uv.size() < 3) {
    statusBar()->showMessage(tr("Draw a polygon of three or more vertices first (polygon tool)"), 4000);
    return;
  }
  SliceView* v = views_[polygon_.view];
  const auto& d = doc_.labels()->geom.dims;
  std::vector<std::array<double, 2>> poly;
  for (const QPointF& p : polygon_.uv) poly.push_back({p.x(), p.y()});
  segmentation::LabelStroke stroke(*doc_.labels(), erase ? 0 : labelPanel_->activeLabel(), labelPanel_->drawRule());
  Index3 ix{0, 0, 0};
  ix[v->normal()] = polygon_.slice;
  for (const auto& [u, w] : segmentation::polygonPixels(poly, d[v->axisU()], d[v->axisV()])) {
    ix[v->axisU()] = u;
    ix[v->axisV()] = w;
    stroke.paint(ix[0], ix[1], ix[2]);
  }
  const int64_t n = stroke.changed();
  commitLabelEdit(stroke.finish(), true, erase ? tr("Polygon erase") : tr("Polygon fill"));
  lastPolygon_ = polygon_;
  polygon_ = {};
  showPolygon();
  statusBar()->showMessage(tr("The polygon changed %1 voxels").arg(n), 4000);
}

void MainWindow::pastePolygonOnNextSlice() {
  if (lastPolygon_.view < 0) {
    statusBar()->showMessage(tr("No polygon filled yet"), 4000);
    return;
  }
  SliceView* v = views_[lastPolygon_.view];
  const int64_t next = std::min(lastPolygon_.slice + 1, v->sliceCount() - 1);
  Index3 c = v->cursor3();
  c[v->normal()] = next;
  onCursorMoved(c);
  polygon_ = lastPolygon_;
  polygon_.slice = next;
  polygon_.closed = true;
  lastPolygon_.slice = next;
  showPolygon();
}

}  // namespace osteo::app
