#pragma once
// The volume histogram with a logarithmic count axis (reference Fig. 5.1), HU along x, and the
// current window drawn as a shaded band; over it the piecewise-linear stretch curve (output on the
// same HU scale upwards), edited with the mouse: drag a point, click empty space to add one,
// right-click a point to remove it (two always stay).
#include <QWidget>

#include <optional>

#include "image/ContrastStretch.h"
#include "image/Histogram.h"
#include "segmentation/IntensityRegion.h"

namespace osteo::widgets {

class HistogramView : public QWidget {
  Q_OBJECT
 public:
  explicit HistogramView(QWidget* parent = nullptr);
  void setHistogram(image::IntensityHistogram h, const QString& title);
  void setWindowLevel(double window, double level);
  // Draws the threshold sigmoid P(x) in [-1, 1] over the histogram.
  void setIntensityRegion(const std::optional<segmentation::IntensityRegionParams>& p);
  void setStretch(const image::StretchParams& s);
  const image::StretchParams& stretch() const { return stretch_; }
  const image::IntensityHistogram& histogram() const { return hist_; }
  QPointF pointPosition(size_t i) const;  // widget position of stretch point i (for tests)
  QSize sizeHint() const override { return {320, 180}; }

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 signals:
  void stretchChanged(const image::StretchParams& s);  // while a point is dragged, added or removed

 private:
  image::IntensityHistogram hist_;
  QString title_;
  double window_ = 0, level_ = 0;
  std::optional<segmentation::IntensityRegionParams> region_;
  image::StretchParams stretch_;
  int dragging_ = -1;
  QRectF plot() const;
  double hu0() const;
  double hu1() const;
  int pointNear(const QPointF& p) const;
  std::array<double, 2> valueAt(const QPointF& p) const;  // (input, output) HU under a widget point
};

}  // namespace osteo::widgets
