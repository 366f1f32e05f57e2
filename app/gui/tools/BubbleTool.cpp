#include "BubbleTool.h"

#include <QCoreApplication>
#include <algorithm>
#include <cmath>

#include "LabelPanel.h"
#include "MainWindow.h"
#include "SnakePanel.h"

namespace osteo::app {

QString BubbleTool::name() const { return QCoreApplication::translate("BubbleTool", "Bubbles"); }
QString BubbleTool::tip() const {
  return QCoreApplication::translate("BubbleTool", "Click to place a bubble, drag one to move it, Shift+wheel resizes, "
                                                   "Delete removes it (S)");
}
QString BubbleTool::hint() const {
  return QCoreApplication::translate("BubbleTool", "Bubbles: click to place, drag to move, Shift+wheel resizes, Delete removes");
}

void BubbleTool::press(const ToolEvent& e) {
  if (!w_.volume()) return;
  w_.newBubbleGesture();
  // A press inside a bubble's circle selects it and starts moving it; elsewhere places a new one.
  const auto& g = w_.volume()->geom;
  const auto& bubbles = w_.bubbles();
  int hit = -1;
  for (size_t i = 0; i < bubbles.size(); ++i) {
    double d2 = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = double(e.voxel[a] - bubbles[i].center[a]) * g.spacing[a];
      d2 += d * d;
    }
    if (d2 <= bubbles[i].radiusMm * bubbles[i].radiusMm) hit = int(i);
  }
  if (hit >= 0) {
    moving_ = true;
    w_.setBubbles(bubbles, hit);
  } else {
    auto b = bubbles;
    b.push_back({e.voxel, w_.snakePanel()->radius(), w_.labelPanel()->activeLabel()});
    const int added = int(b.size()) - 1;
    w_.setBubbles(std::move(b), added);
    moving_ = false;
  }
}

void BubbleTool::move(const ToolEvent& e) {
  const int selected = w_.selectedBubble();
  if (!moving_ || selected < 0) return;
  auto b = w_.bubbles();
  const widgets::SliceView* v = w_.sliceView(e.view);
  Index3& c = b[size_t(selected)].center;
  c[v->axisU()] = e.voxel[v->axisU()];
  c[v->axisV()] = e.voxel[v->axisV()];
  w_.setBubbles(std::move(b), selected);
}

void BubbleTool::wheel(int, int steps) {
  const int selected = w_.selectedBubble();
  if (selected < 0) return;
  auto b = w_.bubbles();
  double& r = b[size_t(selected)].radiusMm;
  r = std::clamp(r * std::pow(1.1, steps), 0.5, 100.0);
  w_.setBubbles(std::move(b), selected);
}

void BubbleTool::key(int, int key) {
  const int selected = w_.selectedBubble();
  if ((key != Qt::Key_Delete && key != Qt::Key_Backspace) || selected < 0) return;
  w_.newBubbleGesture();
  auto b = w_.bubbles();
  b.erase(b.begin() + selected);
  const int next = std::min(selected, int(b.size()) - 1);
  w_.setBubbles(std::move(b), next);
}

}  // namespace osteo::app
