#pragma once
// The element-quality histogram of the tet panel (rho by default, or the dihedral or radius-edge
// ratio): bars per bin, a click selects a bin, a drag selects a range of bins; the range is what
// the 3D view then shows solid. An outline per bin shows the same measure before the sliver removal
// (TetGen alone), where it was measured.
#include <QWidget>
#include <optional>
#include <utility>

#include "volmesh/Quality.h"

namespace osteo::widgets {

class QualityHistogramView : public QWidget {
  Q_OBJECT
 public:
  explicit QualityHistogramView(QWidget* parent = nullptr);
  // `before`: the same bins before the sliver removal, or empty.
  void setHistogram(const volmesh::Histogram& h, const QString& measure, const volmesh::Histogram& before = {});
  void clearSelection();
  std::optional<std::pair<double, double>> selection() const;  // [lo, hi] of the selected bins
  QPointF binCentre(int bin) const;                            // widget position, for tests
  const volmesh::Histogram& before() const { return before_; }
  QSize sizeHint() const override { return {320, 150}; }

 signals:
  void rangeSelected(double lo, double hi);
  void selectionCleared();

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;

 private:
  QRectF plot() const;
  int binAt(const QPointF& p) const;
  volmesh::Histogram hist_, before_;
  QString measure_;
  int first_ = -1, last_ = -1;  // selected bins, inclusive
  bool dragging_ = false;
};

}  // namespace osteo::widgets
