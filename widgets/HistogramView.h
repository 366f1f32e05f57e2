#pragma once
// The volume histogram with a logarithmic count axis (reference Fig. 5.1), HU along x, and the
// current window drawn as a shaded band.
#include <QWidget>

#include <optional>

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
  const image::IntensityHistogram& histogram() const { return hist_; }
  QSize sizeHint() const override { return {320, 180}; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  image::IntensityHistogram hist_;
  QString title_;
  double window_ = 0, level_ = 0;
  std::optional<segmentation::IntensityRegionParams> region_;
};

}  // namespace osteo::widgets
