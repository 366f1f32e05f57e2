#pragma once
// A tool of the slice views behind one small interface: what it is called (name, key, hint, icon) and
// what a press, drag, release, double-click, wheel step or key in a view does with it. The tool panel's
// buttons, the tool keys and the status-bar hints are made from this one list (labelTools()).
#include <QIcon>
#include <QPointF>
#include <QString>
#include <memory>
#include <vector>

#include "SliceView.h"
#include "base/Geometry.h"

namespace osteo::app {

class MainWindow;

struct ToolEvent {
  int view = 0;  // 0 axial, 1 sagittal, 2 coronal
  Index3 voxel{0, 0, 0};
  QPointF uv;  // in-plane voxel coordinates of the view
};

class LabelTool {
 public:
  virtual ~LabelTool() = default;
  virtual widgets::SliceTool id() const = 0;
  virtual const char* objectName() const = 0;  // "tool-brush": the panel button's name and icon
  virtual QString name() const = 0;            // "Brush"
  virtual QString key() const = 0;             // "B"
  virtual QString tip() const = 0;             // the button's tooltip
  virtual QString hint() const = 0;            // the status bar while the tool is on
  QIcon icon() const { return QIcon(QString(":/icons/%1.svg").arg(objectName())); }  // resources/icons (SVG)
  virtual void press(const ToolEvent&) {}
  virtual void move(const ToolEvent&) {}
  virtual void release(int /*view*/) {}
  virtual void doubleClick(int /*view*/, const QPointF& /*uv*/) {}
  virtual void wheel(int /*view*/, int /*steps*/) {}
  virtual void key(int /*view*/, int /*key*/) {}
};

// Navigate (no label edit: the view itself moves the crosshair), then Brush, Polygon and Bubbles,
// in the order of widgets::SliceTool.
std::vector<std::unique_ptr<LabelTool>> labelTools(MainWindow& w);

}  // namespace osteo::app
