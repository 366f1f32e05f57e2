#pragma once
// Bubbles, the snake's seeds: a click places one (of the Snake panel's radius), a press inside one
// selects it and a drag moves it in the view's plane, the wheel (with Shift) resizes the selected
// one, Delete removes it.
#include "LabelTool.h"

namespace osteo::app {

class BubbleTool : public LabelTool {
 public:
  explicit BubbleTool(MainWindow& w) : w_(w) {}
  widgets::SliceTool id() const override { return widgets::SliceTool::Bubble; }
  const char* objectName() const override { return "tool-bubble"; }
  QString name() const override;
  QString key() const override { return "S"; }
  QString tip() const override;
  QString hint() const override;
  void press(const ToolEvent& e) override;
  void move(const ToolEvent& e) override;
  void release(int) override { moving_ = false; }
  void wheel(int view, int steps) override;
  void key(int view, int key) override;

 private:
  MainWindow& w_;
  bool moving_ = false;
};

}  // namespace osteo::app
