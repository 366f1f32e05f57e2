#include "QualityHistogramView.h"

#include <QMouseEvent>
#include <QPainter>
#include <algorithm>
#include <cmath>

namespace osteo::widgets {

QualityHistogramView::QualityHistogramView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(200, 110);
  setToolTip(tr("Click a bin or drag over bins to show those elements in the 3D view; right-click clears"));
}

void QualityHistogramView::setHistogram(const volmesh::Histogram& h, const QString& measure, const volmesh::Histogram& before) {
  hist_ = h;
  before_ = before.counts.size() == h.counts.size() ? before : volmesh::Histogram{};
  measure_ = measure;
  first_ = last_ = -1;
  update();
}

void QualityHistogramView::clearSelection() {
  first_ = last_ = -1;
  update();
}

std::optional<std::pair<double, double>> QualityHistogramView::selection() const {
  if (first_ < 0 || hist_.counts.empty()) return std::nullopt;
  const double w = (hist_.hi - hist_.lo) / double(hist_.counts.size());
  const int a = std::min(first_, last_), b = std::max(first_, last_);
  return std::pair{hist_.lo + a * w, hist_.lo + (b + 1) * w};
}

QRectF QualityHistogramView::plot() const { return QRectF(rect()).adjusted(44, 16, -8, -20); }

int QualityHistogramView::binAt(const QPointF& p) const {
  if (hist_.counts.empty()) return -1;
  const QRectF r = plot();
  const int n = int(hist_.counts.size());
  return std::clamp(int((p.x() - r.left()) / r.width() * n), 0, n - 1);
}

QPointF QualityHistogramView::binCentre(int bin) const {
  const QRectF r = plot();
  return {r.left() + (bin + 0.5) * r.width() / double(hist_.counts.size()), r.center().y()};
}

void QualityHistogramView::mousePressEvent(QMouseEvent* e) {
  if (e->button() == Qt::RightButton) {
    clearSelection();
    emit selectionCleared();
    return;
  }
  if (e->button() != Qt::LeftButton || hist_.counts.empty()) return;
  first_ = last_ = binAt(e->position());
  dragging_ = true;
  update();
}

void QualityHistogramView::mouseMoveEvent(QMouseEvent* e) {
  if (!dragging_) return;
  last_ = binAt(e->position());
  update();
}

void QualityHistogramView::mouseReleaseEvent(QMouseEvent* e) {
  if (!dragging_) return;
  dragging_ = false;
  last_ = binAt(e->position());
  update();
  if (auto s = selection()) emit rangeSelected(s->first, s->second);
}

void QualityHistogramView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(25, 25, 30));
  const QRectF r = plot();
  p.setPen(Qt::gray);
  p.drawRect(r);
  if (hist_.counts.empty()) {
    p.drawText(r, Qt::AlignCenter, tr("No mesh"));
    return;
  }
  const int n = int(hist_.counts.size());
  int64_t top = std::max<int64_t>(1, *std::max_element(hist_.counts.begin(), hist_.counts.end()));
  for (int64_t c : before_.counts) top = std::max(top, c);
  const double maxLog = std::log10(double(top) + 1);
  const int a = std::min(first_, last_), b = std::max(first_, last_);
  for (int i = 0; i < n; ++i) {
    // Log counts: the few poor elements a user looks for stay visible beside the many good ones.
    const double h = std::log10(double(hist_.counts[size_t(i)]) + 1) / maxLog * r.height();
    const QRectF bar(r.left() + i * r.width() / n + 1, r.bottom() - h, r.width() / n - 2, h);
    const bool selected = first_ >= 0 && i >= a && i <= b;
    p.fillRect(bar, selected ? QColor(255, 200, 0) : QColor(120, 170, 230));
  }
  if (!before_.counts.empty()) {
    p.setPen(QPen(QColor(240, 110, 90), 1.5));
    for (int i = 0; i < n; ++i) {
      const double h = std::log10(double(before_.counts[size_t(i)]) + 1) / maxLog * r.height();
      p.drawRect(QRectF(r.left() + i * r.width() / n + 1, r.bottom() - h, r.width() / n - 2, h));
    }
    p.drawText(QPointF(r.right() - 150, 12), tr("outline: TetGen alone"));
  }
  p.setPen(Qt::gray);
  p.drawText(QPointF(4, r.top() + 10), QString("1e%1").arg(maxLog, 0, 'f', 1));
  p.drawText(QPointF(4, r.bottom()), "1");
  p.drawText(QPointF(r.left(), height() - 5), QString::number(hist_.lo, 'g', 3));
  p.drawText(QPointF(r.right() - 30, height() - 5), QString::number(hist_.hi, 'g', 3));
  p.drawText(QPointF(r.left() + 4, 12), measure_ + tr("  (log count)"));
}

}  // namespace osteo::widgets
