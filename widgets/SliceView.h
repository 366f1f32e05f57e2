#pragma once
// One slice of a scan in a plane (axial, sagittal, coronal), drawn with QPainter at the scan's mm
// aspect ratio, with the linked crosshair, orientation letters (R/L, A/P, S/I for an axially
// acquired scan), a scale bar and the slice number.
// Mouse (ITK-SNAP-like): left click/drag moves the crosshair, wheel or Up/Down / PageUp/PageDown
// scroll slices, right drag sets window (horizontal) and level (vertical), Ctrl+wheel zooms,
// middle drag pans, Shift+left drag draws the box ROI (or moves the edge of the box it starts on).
// Overlays: the label map in its labels' colours and opacities, the evolving snake, the bubbles (the
// circle each sphere cuts in this slice), the polygon being drawn, the brush outline under the mouse,
// and a filter preview of this slice (after, or split: original left, filtered right). Grey is the
// window/level of the stretch curve's output.
// With a tool other than Navigate the left button reports voxels (tool signals) instead of moving
// the crosshair; the window decides what a tool does. The view reads the data; it never changes it.
#include <QImage>
#include <QIcon>
#include <QWidget>
#include <memory>
#include <optional>
#include <vector>

#include "image/Crop.h"
#include "image/ContrastStretch.h"
#include "segmentation/Bubble.h"
#include "segmentation/IntensityRegion.h"
#include "image/Volume.h"
#include "ViewState.h"

namespace osteo::widgets {

enum class SliceOrientation { Axial, Sagittal, Coronal };
enum class SliceTool { Navigate, Brush, Polygon, Bubble };
enum class PreviewMode { Off, After, Split };

struct LabelColours {
  std::array<QRgb, 256> rgb{};
  std::array<float, 256> alpha{};  // 0 = hidden
};

class SliceView : public QWidget {
  Q_OBJECT
 public:
  explicit SliceView(SliceOrientation o, QWidget* parent = nullptr);

  void setVolume(std::shared_ptr<const image::ScanVolume> volume);
  // The crosshair, window/level and ROI it shows and changes: shared by linked views. The view
  // follows it (the setters below) and writes to it when the user clicks, scrolls, drags or draws.
  void setViewState(ViewState* state);
  ViewState* viewState() const { return state_; }
  void setCursor3(const Index3& voxel);  // the crosshair; the slice shown is its index along the normal
  void setWindowLevel(double window, double level);
  void setRoi(const std::optional<image::Box>& roi);
  // The bone probability map P in [-1, 1] (intensity region) as a red overlay where P > 0.
  void setIntensityRegion(const std::optional<segmentation::IntensityRegionParams>& p);
  // A bone probability map P in [-1, 1] made otherwise (the classifier's), on its own grid whose first
  // voxel is `shift` in the scan, shown the same way; null: none.
  void setProbability(std::shared_ptr<const image::FloatVolume> map, const Index3& shift);
  void setStretch(const image::StretchParams& s);
  // The label map on the scan's grid; call labelsEdited() after changing it in place.
  void setLabels(std::shared_ptr<const image::LabelVolume> labels, const LabelColours& colours);
  void labelsEdited();
  // The snake's inside (non-zero voxels) on its own grid, whose first voxel is `shift` in the scan.
  void setSnake(std::shared_ptr<const image::LabelVolume> mask, const Index3& shift);
  void setBubbles(const std::vector<segmentation::Bubble>& bubbles, int selected);
  // The bubbles (indices) on no bone, drawn dashed until the bubbles change.
  void setBubblesOffBone(const std::vector<size_t>& offBone);
  // Polygon vertices in this view's in-plane voxel coordinates (u, v), shown on slice `slice` only.
  void setPolygon(const std::vector<QPointF>& uv, bool closed, int64_t slice);
  // The filtered slice `index` (extractSlice layout: u fastest) and how to show it.
  void setPreview(std::shared_ptr<const image::FloatVolume> slice, int64_t index, PreviewMode mode);
  void setTool(SliceTool t, const QIcon& icon = {});  // the cursor shows the icon
  // The brush's extent in mm along u and v and its shape, outlined under the mouse in Brush mode.
  void setBrushOutline(double uMm, double vMm, bool round);
  SliceTool tool() const { return tool_; }
  PreviewMode previewMode() const { return previewMode_; }
  QRgb displayedPixel(int u, int v);  // the colour shown for in-plane voxel (u, v), for tests
  Index3 cursor3() const { return cursor_; }
  int64_t slice() const;
  int64_t sliceCount() const;
  double window() const { return window_; }
  double level() const { return level_; }
  SliceOrientation orientation() const { return orientation_; }
  // Widget position of the centre of in-plane voxel (u, v): for tests and overlays.
  QPointF widgetPoint(double u, double v) const;
  QPointF inPlane(const QPointF& widget) const;  // continuous (u, v) voxel coordinates of a widget point
  int axisU() const;
  int axisV() const;
  int normal() const;

 signals:
  void hovered(const Index3& voxel, int hu);  // the voxel under the mouse and its value
  // Tools: the left button pressed, dragged and released over voxel `voxel` at in-plane `uv`.
  void toolPressed(const Index3& voxel, const QPointF& uv, Qt::KeyboardModifiers mods);
  void toolMoved(const Index3& voxel, const QPointF& uv);
  void toolReleased();
  void toolDoubleClicked(const QPointF& uv);
  void toolWheel(int steps);  // Shift + wheel with a tool
  void toolKey(int key);      // Return, Escape, Delete with a tool

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void keyPressEvent(QKeyEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;
  void leaveEvent(QEvent* e) override;

 private:
  bool flipV() const;  // sagittal and coronal show superior at the top
  QRectF imageRect() const;
  bool voxelAt(const QPointF& p, Index3& voxel) const;
  void rebuildImage();
  void stepSlice(int delta);
  void dragRoi(const QPointF& p);  // the ROI drawn or adjusted here: in-plane bounds set, the normal's range kept (or the whole)

  SliceOrientation orientation_;
  ViewState* state_ = nullptr;
  std::shared_ptr<const image::ScanVolume> volume_;
  Index3 cursor_{0, 0, 0};
  double window_ = 2000, level_ = 300;  // bone preset
  double zoom_ = 1.0;
  QPointF pan_{0, 0};
  QImage image_;
  bool imageValid_ = false;
  std::vector<QRgb> lut_;  // int16 value -> colour; rebuilt when window/level, stretch or region change
  QRgb lookup(float value) const;
  image::StretchParams stretch_;
  std::shared_ptr<const image::LabelVolume> labels_;
  LabelColours colours_;
  std::shared_ptr<const image::LabelVolume> snake_;
  Index3 snakeShift_{0, 0, 0};
  std::vector<segmentation::Bubble> bubbles_;
  int selectedBubble_ = -1;
  std::vector<size_t> offBone_;
  std::vector<QPointF> polygon_;
  bool polygonClosed_ = false;
  int64_t polygonSlice_ = -1;
  std::shared_ptr<const image::FloatVolume> preview_;
  int64_t previewIndex_ = -1;
  PreviewMode previewMode_ = PreviewMode::Off;
  SliceTool tool_ = SliceTool::Navigate;
  double brushU_ = 0, brushV_ = 0;
  bool brushRound_ = true;
  std::optional<QPointF> mouse_;
  enum class Drag { None, Cursor, WindowLevel, Pan, Roi, Tool };
  Drag drag_ = Drag::None;
  QPointF dragStart_;
  double dragWindow_ = 0, dragLevel_ = 0;
  QPointF dragPan_;
  std::optional<image::Box> roi_;
  std::optional<segmentation::IntensityRegionParams> region_;
  std::shared_ptr<const image::FloatVolume> probability_;
  Index3 probabilityShift_{0, 0, 0};
  image::Box roiStart_;
  int roiEdge_ = -1;  // 0 left, 1 right, 2 top, 3 bottom while moving an edge; -1 drawing a new box
  Index3 roiAnchor_{0, 0, 0};
};

}  // namespace osteo::widgets
