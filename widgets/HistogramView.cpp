#include "HistogramView.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace osteo::widgets {

HistogramView::HistogramView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(200, 120);
  setToolTip(tr("Stretch curve: drag a point, click to add one, right-click a point to remove it"));
}

void HistogramView::setStretch(const image::StretchParams& s) {
  stretch_ = s;
  update();
}

QRectF HistogramView::plot() const { return QRectF(rect()).adjusted(40, 18, -8, -22); }
double HistogramView::hu0() const { return hist_.counts.empty() ? -1024 : hist_.lo; }
double HistogramView::hu1() const {
  return hist_.counts.empty() ? 3071 : hist_.lo + double(hist_.counts.size()) * hist_.binWidth;
}

QPointF HistogramView::pointPosition(size_t i) const {
  const QRectF r = plot();
  const auto& pt = stretch_.points[i];
  return {r.left() + (pt[0] - hu0()) / (hu1() - hu0()) * r.width(), r.bottom() - (pt[1] - hu0()) / (hu1() - hu0()) * r.height()};
}

std::array<double, 2> HistogramView::valueAt(const QPointF& p) const {
  const QRectF r = plot();
  return {hu0() + (p.x() - r.left()) / r.width() * (hu1() - hu0()), hu0() + (r.bottom() - p.y()) / r.height() * (hu1() - hu0())};
}

int HistogramView::pointNear(const QPointF& p) const {
  for (size_t i = 0; i < stretch_.points.size(); ++i)
    if (QLineF(pointPosition(i), p).length() < 8) return int(i);
  return -1;
}

void HistogramView::mousePressEvent(QMouseEvent* e) {
  const int near = pointNear(e->position());
  if (e->button() == Qt::RightButton) {
    if (near >= 0 && stretch_.points.size() > 2) {
      stretch_.points.erase(stretch_.points.begin() + near);
      update();
      emit stretchChanged(stretch_);
    }
    return;
  }
  if (e->button() != Qt::LeftButton) return;
  dragging_ = near;
  if (near < 0 && plot().contains(e->position())) {  // a new point where the user clicked
    const auto [x, y] = valueAt(e->position());
    auto& pts = stretch_.points;
    auto it = std::lower_bound(pts.begin(), pts.end(), x, [](const std::array<double, 2>& a, double v) { return a[0] < v; });
    if (it != pts.end() && std::abs((*it)[0] - x) < 1) return;
    dragging_ = int(pts.insert(it, {x, y}) - pts.begin());
    update();
    emit stretchChanged(stretch_);
  }
}

void HistogramView::mouseMoveEvent(QMouseEvent* e) {
  if (dragging_ < 0) return;
  auto& pts = stretch_.points;
  // Inputs stay strictly increasing: a point moves between its neighbours.
  const double lo = dragging_ > 0 ? pts[size_t(dragging_) - 1][0] + 1 : -32768;
  const double hi = dragging_ + 1 < int(pts.size()) ? pts[size_t(dragging_) + 1][0] - 1 : 32767;
  const auto [x, y] = valueAt(e->position());
  pts[size_t(dragging_)] = {std::round(std::clamp(x, lo, hi)), std::round(std::clamp(y, -32768.0, 32767.0))};
  update();
  emit stretchChanged(stretch_);
}

void HistogramView::mouseReleaseEvent(QMouseEvent*) { dragging_ = -1; }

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
  const QRectF plot = this->plot();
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
  {  // the stretch curve, saturating beyond its end points
    QPolygonF curve;
    curve << QPointF(plot.left(), pointPosition(0).y());
    for (size_t i = 0; i < stretch_.points.size(); ++i) curve << pointPosition(i);
    curve << QPointF(plot.right(), pointPosition(stretch_.points.size() - 1).y());
    p.save();
    p.setClipRect(plot);
    p.setPen(QPen(QColor(255, 210, 0), 1.5));
    p.drawPolyline(curve);
    p.setBrush(QColor(255, 210, 0));
    for (size_t i = 0; i < stretch_.points.size(); ++i) p.drawRect(QRectF(pointPosition(i) - QPointF(3.5, 3.5), QSizeF(7, 7)));
    p.restore();
  }
  // Axes: decades of counts; HU ticks every 500, or as much more as keeps their numbers apart (a
  // scan up to 3000 HU in a narrow dock ran "-1000", "-500", "0" ... into one another).
  p.setPen(Qt::gray);
  for (int d = 0; d <= int(maxLog); ++d) {
    const double y = plot.bottom() - d / maxLog * plot.height();
    p.drawText(QPointF(2, y + 4), QString("1e%1").arg(d));
  }
  const double widest = p.fontMetrics().horizontalAdvance(QString::number(-int(std::max(std::abs(hu0), std::abs(hu1))))) + 8;
  int step = 500;
  while (step < 100000 && step / std::max(hu1 - hu0, 1.0) * plot.width() < widest) step *= 2;
  for (int hu = int(std::ceil(hu0 / step)) * step; hu <= hu1; hu += step) {
    const double x = xOf(hu);
    const QString text = QString::number(hu);
    p.drawLine(QPointF(x, plot.bottom()), QPointF(x, plot.bottom() + 4));
    p.drawText(QPointF(x - p.fontMetrics().horizontalAdvance(text) / 2.0, height() - 6), text);
  }
  p.drawText(QPointF(plot.left() + 4, 13), title_ + tr("  (log count, HU)"));
}

}  // namespace osteo::widgets
