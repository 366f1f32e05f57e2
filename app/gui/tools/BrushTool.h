#pragma once
// The paintbrush: a drag paints the active label (or erases, per the tool panel's mode) with a disc
// or sphere, square or round, under the draw-over rule; the stroke shows as it is painted and is one
// undoable edit on release. The wheel (with Shift) changes the size.
#include <optional>

#include "LabelTool.h"
#include "segmentation/LabelEdit.h"

namespace osteo::app {

class BrushTool : public LabelTool {
 public:
  explicit BrushTool(MainWindow& w) : w_(w) {}
  widgets::SliceTool id() const override { return widgets::SliceTool::Brush; }
  const char* objectName() const override { return "tool-brush"; }
  QString name() const override;
  QString key() const override { return "B"; }
  QString tip() const override;
  QString hint() const override;
  void press(const ToolEvent& e) override;
  void move(const ToolEvent& e) override;
  void release(int view) override;
  void wheel(int view, int steps) override;

 private:
  void paintTo(int view, const Index3& voxel);

  MainWindow& w_;
  std::optional<segmentation::LabelStroke> stroke_;
  Index3 last_{0, 0, 0};
};

}  // namespace osteo::app
