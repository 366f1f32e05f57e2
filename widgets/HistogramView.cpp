#include "HistogramView.h"

#include <QPainter>
#include <algorithm>
#include <cmath>

namespace osteo::widgets {

HistogramView::HistogramView(QWidget* parent) : QWidget(parent) { setMinimumSize(200, 120); }

void HistogramView::setHistogram(image::IntensityHistogram h, const QString& title) {
  hist_ = std::move(h);
  title_ = title;
  update();
}

void HistogramView::setWindowLevel(double window, double level) {
  window_ = window;
  level_ = level;
  update();
}

void HistogramView::setIntensityRegion(const std::optional<segmentation::IntensityRegionParams>& p) {
  region_ = p;
  update();
}

void HistogramView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(25, 25, 30));
  const QRectF plot = QRectF(rect()).adjusted(40, 18, -8, -22);
  p.setPen(Qt::gray);
  p.drawRect(plot);
  if (hist_.counts.empty()) {
    p.drawText(plot, Qt::AlignCenter, title_.isEmpty() ? tr("No scan") : title_);
    return;
  }
  const double maxLog = std::log10(double(*std::max_element(hist_.counts.begin(), hist_.counts.end())) + 1);
  const double hu0 = hist_.lo, hu1 = hist_.lo + double(hist_.counts.size()) * hist_.binWidth;
  auto xOf = [&](double hu) { return plot.left() + (hu - hu0) / (hu1 - hu0) * plot.width(); };
  // Window band.
  if (window_ > 0) {
    const QRectF band(QPointF(xOf(level_ - window_ / 2), plot.top()), QPointF(xOf(level_ + window_ / 2), plot.bottom()));
    p.fillRect(band.intersected(plot), QColor(0, 120, 200, 60));
  }
  p.setPen(QColor(230, 230, 230));
  for (size_t b = 0; b < hist_.counts.size(); ++b) {
    if (!hist_.counts[b]) continue;
    const double hgt = std::log10(double(hist_.counts[b]) + 1) / maxLog * plot.height();
    const double x = xOf(hist_.lo + double(b) * hist_.binWidth);
    p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() - hgt));
  }
  if (region_) {  // the sigmoid, P = -1 at the bottom to +1 at the top
    QPolygonF curve;
    for (int px = 0; px <= int(plot.width()); px += 2) {
      const double hu = hu0 + (hu1 - hu0) * px / plot.width();
      const double pv = segmentation::intensityRegionValue(*region_, hu);
      curve << QPointF(plot.left() + px, plot.bottom() - (pv + 1) / 2 * plot.height());
    }
    p.setPen(QPen(QColor(255, 80, 80), 1.5));
    p.drawPolyline(curve);
  }
  // Axes: decades of counts, HU ticks every 500.
  p.setPen(Qt::gray);
  for (int d = 0; d <= int(maxLog); ++d) {
    const double y = plot.bottom() - d / maxLog * plot.height();
    p.drawText(QPointF(2, y + 4), QString("1e%1").arg(d));
  }
  for (int hu = int(std::ceil(hu0 / 500.0)) * 500; hu <= hu1; hu += 500) {
    const double x = xOf(hu);
    p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
    p.drawText(QPointF(x - 14, height() - 6), QString::number(hu));
  }
  p.drawText(QPointF(plot.left() + 4, 13), title_ + tr("  (log count, HU)"));
}

}  // namespace osteo::widgets
