#pragma once
// The polygon: clicks add vertices in one view's slice, a click on the first vertex or a double-click
// closes it, a drag moves a vertex; Return fills it with the active label (Erase inside clears it),
// Escape drops it, Backspace removes the last vertex; the last filled polygon can be pasted onto the
// next slice to edit and fill again; Split cuts the label inside the polygon, through every slice,
// into a new label. Each is one undoable edit.
#include <vector>

#include "LabelTool.h"

namespace osteo::app {

class PolygonTool : public LabelTool {
 public:
  explicit PolygonTool(MainWindow& w) : w_(w) {}
  widgets::SliceTool id() const override { return widgets::SliceTool::Polygon; }
  const char* objectName() const override { return "tool-polygon"; }
  QString name() const override;
  QString key() const override { return "P"; }
  QString tip() const override;
  QString hint() const override;
  void press(const ToolEvent& e) override;
  void move(const ToolEvent& e) override;
  void release(int) override { drag_ = -1; }
  void doubleClick(int view, const QPointF& uv) override;
  void key(int view, int key) override;

  void fill(bool erase);
  // The active label's voxels inside the polygon's prism (the polygon on every slice of its view)
  // become a new label, which becomes the active one: one undoable edit.
  void splitThrough();
  void pasteOnNextSlice();
  void clear();

 private:
  struct Polygon {
    std::vector<QPointF> uv;  // in-plane voxel coordinates of view `view`, slice `slice`
    int view = -1;
    int64_t slice = -1;
    bool closed = false;
  };
  void show();

  MainWindow& w_;
  Polygon polygon_, last_;
  int drag_ = -1;  // the vertex being moved
};

}  // namespace osteo::app
