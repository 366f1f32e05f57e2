#include "PolygonTool.h"

#include <QCoreApplication>
#include <QLineF>
#include <QStatusBar>
#include <algorithm>

#include "LabelPanel.h"
#include "MainWindow.h"
#include "segmentation/Brush.h"

namespace osteo::app {

using widgets::SliceView;

QString PolygonTool::name() const { return QCoreApplication::translate("PolygonTool", "Polygon"); }
QString PolygonTool::tip() const {
  return QCoreApplication::translate("PolygonTool", "Click vertices, click the first one or double-click to close, drag a "
                                                    "vertex to move it; Return fills, Escape clears (P)");
}
QString PolygonTool::hint() const {
  return QCoreApplication::translate("PolygonTool", "Polygon: click vertices, click the first or double-click to close, Return fills");
}

void PolygonTool::show() {
  for (int i = 0; i < 3; ++i)
    w_.sliceView(i)->setPolygon(i == polygon_.view ? polygon_.uv : std::vector<QPointF>{}, polygon_.closed, polygon_.slice);
}

void PolygonTool::press(const ToolEvent& e) {
  SliceView* v = w_.sliceView(e.view);
  if (polygon_.view != e.view || polygon_.slice != v->slice()) polygon_ = {{}, e.view, v->slice(), false};
  // A press on a vertex (within 6 px) moves it; on the first vertex of an open polygon, closes it.
  drag_ = -1;
  const QPointF at = v->widgetPoint(e.uv.x(), e.uv.y());
  for (size_t i = 0; i < polygon_.uv.size(); ++i)
    if (QLineF(v->widgetPoint(polygon_.uv[i].x(), polygon_.uv[i].y()), at).length() < 6) drag_ = int(i);
  if (drag_ == 0 && !polygon_.closed && polygon_.uv.size() >= 3) {
    polygon_.closed = true;
    drag_ = -1;
  } else if (drag_ < 0 && !polygon_.closed) {
    polygon_.uv.push_back(e.uv);
  }
  show();
}

void PolygonTool::move(const ToolEvent& e) {
  if (drag_ < 0 || polygon_.view != e.view) return;
  polygon_.uv[size_t(drag_)] = e.uv;
  show();
}

void PolygonTool::doubleClick(int view, const QPointF&) {
  if (polygon_.view != view || polygon_.uv.size() < 3) return;
  // The double-click's first press added a vertex on top of the last one: drop the duplicate.
  if (polygon_.uv.size() > 3 && QLineF(polygon_.uv.back(), polygon_.uv[polygon_.uv.size() - 2]).length() < 1)
    polygon_.uv.pop_back();
  polygon_.closed = true;
  show();
}

void PolygonTool::key(int, int key) {
  if (key == Qt::Key_Return || key == Qt::Key_Enter) {
    fill(false);
  } else if (key == Qt::Key_Escape) {
    clear();
  } else if ((key == Qt::Key_Backspace || key == Qt::Key_Delete) && !polygon_.uv.empty() && !polygon_.closed) {
    polygon_.uv.pop_back();
    show();
  }
}

void PolygonTool::clear() {
  polygon_ = {};
  show();
}

void PolygonTool::fill(bool erase) {
  if (!w_.labels() || polygon_.view < 0 || polygon_.uv.size() < 3) {
    w_.statusBar()->showMessage(QCoreApplication::translate("PolygonTool", "Draw a polygon of three or more vertices first (polygon tool)"), 4000);
    return;
  }
  SliceView* v = w_.sliceView(polygon_.view);
  image::LabelVolume& labels = *w_.labels();
  const auto& d = labels.geom.dims;
  std::vector<std::array<double, 2>> poly;
  for (const QPointF& p : polygon_.uv) poly.push_back({p.x(), p.y()});
  segmentation::LabelStroke stroke(labels, erase ? 0 : w_.labelPanel()->activeLabel(), w_.labelPanel()->drawRule());
  Index3 ix{0, 0, 0};
  ix[v->normal()] = polygon_.slice;
  for (const auto& [u, w] : segmentation::polygonPixels(poly, d[v->axisU()], d[v->axisV()])) {
    ix[v->axisU()] = u;
    ix[v->axisV()] = w;
    stroke.paint(ix[0], ix[1], ix[2]);
  }
  const int64_t n = stroke.changed();
  w_.commitLabelEdit(stroke.finish(), true,
                     erase ? QCoreApplication::translate("PolygonTool", "Polygon erase")
                           : QCoreApplication::translate("PolygonTool", "Polygon fill"));
  last_ = polygon_;
  clear();
  w_.statusBar()->showMessage(QCoreApplication::translate("PolygonTool", "The polygon changed %1 voxels").arg(n), 4000);
}

void PolygonTool::splitThrough() {
  if (!w_.labels() || polygon_.view < 0 || polygon_.uv.size() < 3) {
    w_.statusBar()->showMessage(QCoreApplication::translate("PolygonTool", "Draw a polygon of three or more vertices first (polygon tool)"), 4000);
    return;
  }
  SliceView* v = w_.sliceView(polygon_.view);
  const image::LabelVolume& labels = *w_.labels();
  const auto& d = labels.geom.dims;
  const uint8_t label = w_.labelPanel()->activeLabel();
  std::vector<std::array<double, 2>> poly;
  for (const QPointF& p : polygon_.uv) poly.push_back({p.x(), p.y()});
  const auto pixels = segmentation::polygonPixels(poly, d[v->axisU()], d[v->axisV()]);
  std::vector<int64_t> inside;  // every voxel of the label in the prism
  Index3 ix{0, 0, 0};
  for (int64_t s = 0; s < d[v->normal()]; ++s) {
    ix[v->normal()] = s;
    for (const auto& [u, w] : pixels) {
      ix[v->axisU()] = u;
      ix[v->axisV()] = w;
      const int64_t o = labels.geom.offset(ix[0], ix[1], ix[2]);
      if (labels.data[size_t(o)] == label) inside.push_back(o);
    }
  }
  if (inside.empty()) {
    w_.statusBar()->showMessage(QCoreApplication::translate("PolygonTool", "The active label has no voxel inside the polygon on any slice"), 4000);
    return;
  }
  const uint8_t next = w_.moveToNewLabel(inside, label, QCoreApplication::translate("PolygonTool", "Split inside polygon"));
  if (next == 0) return;
  last_ = polygon_;
  clear();
  w_.statusBar()->showMessage(
      QCoreApplication::translate("PolygonTool", "%1 voxels inside the polygon are now label %2").arg(inside.size()).arg(next), 5000);
}

void PolygonTool::pasteOnNextSlice() {
  if (last_.view < 0) {
    w_.statusBar()->showMessage(QCoreApplication::translate("PolygonTool", "No polygon filled yet"), 4000);
    return;
  }
  SliceView* v = w_.sliceView(last_.view);
  const int64_t next = std::min(last_.slice + 1, v->sliceCount() - 1);
  Index3 c = v->cursor3();
  c[v->normal()] = next;
  w_.moveCursor(c);
  polygon_ = last_;
  polygon_.slice = next;
  polygon_.closed = true;
  last_.slice = next;
  show();
}

}  // namespace osteo::app
