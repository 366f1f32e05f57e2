#include "SliceView.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace osteo::widgets {

SliceView::SliceView(SliceOrientation o, QWidget* parent) : QWidget(parent), orientation_(o) {
  setViewState(new ViewState(this));  // its own until the window links the views through one
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(120, 120);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

int SliceView::normal() const {
  return orientation_ == SliceOrientation::Axial ? 2 : orientation_ == SliceOrientation::Sagittal ? 0 : 1;
}
int SliceView::axisU() const { return orientation_ == SliceOrientation::Sagittal ? 1 : 0; }
int SliceView::axisV() const { return orientation_ == SliceOrientation::Axial ? 1 : 2; }
bool SliceView::flipV() const { return orientation_ != SliceOrientation::Axial; }

void SliceView::setViewState(ViewState* s) {
  if (state_) disconnect(state_, nullptr, this, nullptr);
  state_ = s;
  connect(s, &ViewState::cursorChanged, this, &SliceView::setCursor3);
  connect(s, &ViewState::windowLevelChanged, this, &SliceView::setWindowLevel);
  connect(s, &ViewState::roiChanged, this, &SliceView::setRoi);
  setCursor3(s->cursor());
  setWindowLevel(s->window(), s->level());
  setRoi(s->roi());
}

void SliceView::setVolume(std::shared_ptr<const image::ScanVolume> volume) {
  volume_ = std::move(volume);
  if (volume_) cursor_ = {volume_->geom.dims[0] / 2, volume_->geom.dims[1] / 2, volume_->geom.dims[2] / 2};
  zoom_ = 1;
  pan_ = {0, 0};
  imageValid_ = false;
  update();
}

void SliceView::setCursor3(const Index3& voxel) {
  if (voxel[normal()] != cursor_[normal()]) imageValid_ = false;
  cursor_ = voxel;
  update();
}

void SliceView::setWindowLevel(double window, double level) {
  window_ = std::max(1.0, window);
  level_ = level;
  lut_.clear();
  imageValid_ = false;
  update();
}

void SliceView::setIntensityRegion(const std::optional<segmentation::IntensityRegionParams>& p) {
  region_ = p;
  lut_.clear();
  imageValid_ = false;
  update();
}

void SliceView::setProbability(std::shared_ptr<const image::FloatVolume> map, const Index3& shift) {
  probability_ = std::move(map);
  probabilityShift_ = shift;
  imageValid_ = false;
  update();
}

void SliceView::setStretch(const image::StretchParams& st) {
  stretch_ = st;
  lut_.clear();
  imageValid_ = false;
  update();
}

void SliceView::setLabels(std::shared_ptr<const image::LabelVolume> labels, const LabelColours& colours) {
  labels_ = std::move(labels);
  colours_ = colours;
  labelsEdited();
}

void SliceView::labelsEdited() {
  imageValid_ = false;
  update();
}

void SliceView::setSnake(std::shared_ptr<const image::LabelVolume> mask, const Index3& shift) {
  snake_ = std::move(mask);
  snakeShift_ = shift;
  imageValid_ = false;
  update();
}

void SliceView::setBubbles(const std::vector<segmentation::Bubble>& bubbles, int selected) {
  if (bubbles != bubbles_) offBone_.clear();  // found for other bubbles
  bubbles_ = bubbles;
  selectedBubble_ = selected;
  update();
}

void SliceView::setBubblesOffBone(const std::vector<size_t>& offBone) {
  if (offBone == offBone_) return;
  offBone_ = offBone;
  update();
}

void SliceView::setPolygon(const std::vector<QPointF>& uv, bool closed, int64_t slice) {
  polygon_ = uv;
  polygonClosed_ = closed;
  polygonSlice_ = slice;
  update();
}

void SliceView::setPreview(std::shared_ptr<const image::FloatVolume> slice, int64_t index, PreviewMode mode) {
  preview_ = std::move(slice);
  previewIndex_ = index;
  previewMode_ = mode;
  imageValid_ = false;
  update();
}

void SliceView::setTool(SliceTool t, const QIcon& icon) {
  tool_ = t;
  if (t == SliceTool::Navigate || icon.isNull()) {
    setCursor(t == SliceTool::Navigate ? Qt::ArrowCursor : Qt::CrossCursor);
  } else {
    // A cross whose centre is the hot spot, the tool's icon below right of it.
    QPixmap cursor(32, 32);
    cursor.fill(Qt::transparent);
    QPainter p(&cursor);
    for (const auto& [colour, width] : {std::pair{QColor(0, 0, 0), 3}, std::pair{QColor(255, 255, 255), 1}}) {
      p.setPen(QPen(colour, width));
      p.drawLine(8, 0, 8, 16);
      p.drawLine(0, 8, 16, 8);
    }
    p.drawPixmap(14, 14, icon.pixmap(18, 18));
    p.end();
    setCursor(QCursor(cursor, 8, 8));
  }
  update();
}

void SliceView::setBrushOutline(double uMm, double vMm, bool round) {
  brushU_ = uMm;
  brushV_ = vMm;
  brushRound_ = round;
  update();
}

QRgb SliceView::displayedPixel(int u, int v) {
  if (!imageValid_) rebuildImage();
  return image_.pixel(u, flipV() ? image_.height() - 1 - v : v);
}

void SliceView::setRoi(const std::optional<image::Box>& roi) {
  roi_ = roi;
  update();
}

int64_t SliceView::slice() const { return cursor_[normal()]; }
int64_t SliceView::sliceCount() const { return volume_ ? volume_->geom.dims[normal()] : 0; }

QRectF SliceView::imageRect() const {
  if (!volume_) return {};
  const auto& g = volume_->geom;
  const double wMm = g.dims[axisU()] * g.spacing[axisU()], hMm = g.dims[axisV()] * g.spacing[axisV()];
  const double scale = std::min(width() / wMm, height() / hMm) * zoom_;
  const QSizeF size(wMm * scale, hMm * scale);
  return QRectF(QPointF((width() - size.width()) / 2, (height() - size.height()) / 2) + pan_, size);
}

QPointF SliceView::widgetPoint(double u, double v) const {
  const QRectF r = imageRect();
  const auto& g = volume_->geom;
  const double fu = (u + 0.5) / double(g.dims[axisU()]);
  double fv = (v + 0.5) / double(g.dims[axisV()]);
  if (flipV()) fv = 1 - fv;
  return {r.left() + fu * r.width(), r.top() + fv * r.height()};
}

QPointF SliceView::inPlane(const QPointF& p) const {
  const QRectF r = imageRect();
  const auto& g = volume_->geom;
  double fv = (p.y() - r.top()) / r.height();
  if (flipV()) fv = 1 - fv;
  return {(p.x() - r.left()) / r.width() * double(g.dims[axisU()]) - 0.5, fv * double(g.dims[axisV()]) - 0.5};
}

QRgb SliceView::lookup(float value) const {
  return lut_[size_t(std::clamp(std::lround(value), -32768L, 32767L) + 32768)];
}

bool SliceView::voxelAt(const QPointF& p, Index3& voxel) const {
  if (!volume_) return false;
  const QRectF r = imageRect();
  const auto& g = volume_->geom;
  double fu = (p.x() - r.left()) / r.width(), fv = (p.y() - r.top()) / r.height();
  if (fu < 0 || fu >= 1 || fv < 0 || fv >= 1) return false;
  if (flipV()) fv = 1 - fv;
  voxel = cursor_;
  voxel[axisU()] = std::clamp<int64_t>(int64_t(fu * g.dims[axisU()]), 0, g.dims[axisU()] - 1);
  voxel[axisV()] = std::clamp<int64_t>(int64_t(fv * g.dims[axisV()]), 0, g.dims[axisV()] - 1);
  return true;
}

void SliceView::rebuildImage() {
  const auto& g = volume_->geom;
  const int w = int(g.dims[axisU()]), h = int(g.dims[axisV()]);
  // One table over the int16 range, then one lookup per pixel: grey from window/level of the stretch
  // curve's output, blended towards red by the bone probability P where P > 0.
  if (lut_.empty()) {
    const double lo = level_ - window_ / 2;
    lut_.resize(65536);
    for (int v = -32768; v < 32768; ++v) {
      const int grey = int(std::clamp((image::stretchValue(stretch_, v) - lo) / window_ * 255.0, 0.0, 255.0));
      const double p = region_ ? segmentation::intensityRegionValue(*region_, v) : 0.0;
      const double a = p > 0 ? 0.6 * p : 0.0;
      lut_[v + 32768] = qRgb(int(grey * (1 - a) + 255 * a), int(grey * (1 - a)), int(grey * (1 - a)));
    }
  }
  const std::vector<QRgb>& lut = lut_;
  image_ = QImage(w, h, QImage::Format_RGB32);
  Index3 ix = cursor_;
  const bool preview = previewMode_ != PreviewMode::Off && preview_ && previewIndex_ == slice() &&
                       preview_->geom.dims[0] == w && preview_->geom.dims[1] == h;
  const int previewFrom = previewMode_ == PreviewMode::Split ? w / 2 : 0;
  const bool labels = labels_ && labels_->geom.dims == g.dims;
  auto blend = [](QRgb c, QRgb over, float a) {
    return qRgb(int(qRed(c) * (1 - a) + qRed(over) * a), int(qGreen(c) * (1 - a) + qGreen(over) * a),
                int(qBlue(c) * (1 - a) + qBlue(over) * a));
  };
  const QRgb snakeColour = qRgb(255, 230, 0);
  for (int y = 0; y < h; ++y) {
    auto* row = reinterpret_cast<QRgb*>(image_.scanLine(y));
    const int vv = flipV() ? h - 1 - y : y;
    ix[axisV()] = vv;
    for (int x = 0; x < w; ++x) {
      ix[axisU()] = x;
      const int64_t off = g.offset(ix[0], ix[1], ix[2]);
      QRgb c = preview && x >= previewFrom ? lookup(preview_->data[size_t(x + int64_t(w) * vv)])
                                           : lut[volume_->data[size_t(off)] + 32768];
      if (probability_) {  // as the lookup table blends the thresholds' P
        const Index3 s{ix[0] - probabilityShift_[0], ix[1] - probabilityShift_[1], ix[2] - probabilityShift_[2]};
        const float p = probability_->geom.contains(s) ? probability_->at(s[0], s[1], s[2]) : 0.0f;
        if (p > 0) c = blend(c, qRgb(255, 0, 0), 0.6f * p);
      }
      if (labels) {
        const uint8_t l = labels_->data[size_t(off)];
        if (l && colours_.alpha[l] > 0) c = blend(c, colours_.rgb[l], colours_.alpha[l]);
      }
      if (snake_) {
        const Index3 s{ix[0] - snakeShift_[0], ix[1] - snakeShift_[1], ix[2] - snakeShift_[2]};
        if (snake_->geom.contains(s) && snake_->at(s[0], s[1], s[2])) c = blend(c, snakeColour, 0.45f);
      }
      row[x] = c;
    }
  }
  imageValid_ = true;
}

void SliceView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), Qt::black);
  if (!volume_) {
    p.setPen(Qt::gray);
    p.drawText(rect(), Qt::AlignCenter, tr("No scan"));
    return;
  }
  if (!imageValid_) rebuildImage();
  const QRectF r = imageRect();
  p.setRenderHint(QPainter::SmoothPixmapTransform, false);
  p.drawImage(r, image_);
  // Crosshair through the cursor voxel.
  const QPointF c = widgetPoint(double(cursor_[axisU()]), double(cursor_[axisV()]));
  p.setPen(QPen(QColor(0, 200, 255), 1));
  p.drawLine(QPointF(r.left(), c.y()), QPointF(r.right(), c.y()));
  p.drawLine(QPointF(c.x(), r.top()), QPointF(c.x(), r.bottom()));
  if (roi_) {
    const QPointF a = widgetPoint(roi_->lo[axisU()] - 0.5, roi_->lo[axisV()] - 0.5);
    const QPointF b = widgetPoint(roi_->hi[axisU()] + 0.5, roi_->hi[axisV()] + 0.5);
    const bool inside = slice() >= roi_->lo[normal()] && slice() <= roi_->hi[normal()];
    p.setPen(QPen(QColor(255, 60, 60), 1.5, inside ? Qt::SolidLine : Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    p.drawRect(QRectF(a, b).normalized());
  }
  if (previewMode_ == PreviewMode::Split && preview_ && previewIndex_ == slice()) {
    const double x = widgetPoint(volume_->geom.dims[axisU()] / 2 - 0.5, 0).x();
    p.setPen(QPen(QColor(0, 255, 120), 1.5));
    p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
    p.drawText(QPointF(x + 4, r.top() + 14), tr("filtered"));
  }
  const auto& g = volume_->geom;
  const double pxPerMm = r.width() / (g.dims[axisU()] * g.spacing[axisU()]);
  for (size_t i = 0; i < bubbles_.size(); ++i) {  // the circle each sphere cuts in this slice
    const auto& b = bubbles_[i];
    const double d = double(slice() - b.center[normal()]) * g.spacing[normal()];
    if (std::abs(d) >= b.radiusMm) continue;
    const double rc = std::sqrt(b.radiusMm * b.radiusMm - d * d) * pxPerMm;
    const bool selected = int(i) == selectedBubble_;
    // in the colour of the label it grows, so bubbles of different bones can be told apart
    const QColor own = b.label && colours_.alpha[b.label] > 0 ? QColor(colours_.rgb[b.label]) : QColor(0, 255, 255);
    const bool off = std::find(offBone_.begin(), offBone_.end(), i) != offBone_.end();  // it shrinks away
    p.setPen(QPen(selected ? QColor(255, 255, 0) : own, selected ? 2.5 : 1.5, off ? Qt::DashLine : Qt::SolidLine));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(widgetPoint(double(b.center[axisU()]), double(b.center[axisV()])), rc, rc);
  }
  if (!polygon_.empty() && polygonSlice_ == slice()) {
    QPolygonF poly;
    for (const QPointF& uv : polygon_) poly << widgetPoint(uv.x(), uv.y());
    p.setPen(QPen(QColor(255, 120, 0), 1.5));
    p.setBrush(polygonClosed_ ? QBrush(QColor(255, 120, 0, 60)) : Qt::NoBrush);
    polygonClosed_ ? p.drawPolygon(poly) : p.drawPolyline(poly);
    p.setBrush(QColor(255, 120, 0));
    for (const QPointF& q : poly) p.drawRect(QRectF(q - QPointF(3, 3), QSizeF(6, 6)));
  }
  if (tool_ == SliceTool::Brush && mouse_) {
    const QSizeF size(brushU_ * pxPerMm, brushV_ * pxPerMm);
    const QRectF box(*mouse_ - QPointF(size.width() / 2, size.height() / 2), size);
    p.setPen(QPen(Qt::white, 1, Qt::DashLine));
    p.setBrush(Qt::NoBrush);
    brushRound_ ? p.drawEllipse(box) : p.drawRect(box);
  }
  // Orientation letters (patient LPS axes of an axial acquisition).
  static const char* kLetters[3][4] = {{"R", "L", "A", "P"}, {"A", "P", "S", "I"}, {"R", "L", "S", "I"}};
  const auto& L = kLetters[int(orientation_)];
  p.setPen(QColor(255, 220, 0));
  const QFontMetrics fm(font());
  p.drawText(QPointF(4, height() / 2.0), L[0]);
  p.drawText(QPointF(width() - 4 - fm.horizontalAdvance(L[1]), height() / 2.0), L[1]);
  p.drawText(QPointF(width() / 2.0, fm.height()), L[2]);
  p.drawText(QPointF(width() / 2.0, height() - 4), L[3]);
  // Scale bar: the largest of 1, 2, 5, 10, 20, 50, 100 mm that fits a quarter of the width.
  double mm = 1;
  for (double cand : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0})
    if (cand * pxPerMm <= width() / 4.0) mm = cand;
  const double bar = mm * pxPerMm;
  p.setPen(QPen(Qt::white, 2));
  p.drawLine(QPointF(width() - 12 - bar, height() - 12), QPointF(width() - 12, height() - 12));
  p.drawText(QPointF(width() - 12 - bar, height() - 16), QString::number(mm) + " mm");
  static const char* kNames[3] = {"Axial", "Sagittal", "Coronal"};
  p.drawText(QPointF(6, fm.height()), QString("%1  %2/%3").arg(kNames[int(orientation_)]).arg(slice() + 1).arg(sliceCount()));
}

void SliceView::mousePressEvent(QMouseEvent* e) {
  drag_ = e->button() == Qt::LeftButton    ? Drag::Cursor
          : e->button() == Qt::RightButton ? Drag::WindowLevel
          : e->button() == Qt::MiddleButton ? Drag::Pan
                                            : Drag::None;
  dragStart_ = e->position();
  dragWindow_ = window_;
  dragLevel_ = level_;
  dragPan_ = pan_;
  if (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier)) {
    drag_ = Drag::Roi;
    Index3 v;
    if (!voxelAt(e->position(), v)) return;
    roiEdge_ = -1;
    roiAnchor_ = v;
    if (roi_) {
      // Starting on an edge of the box (within 6 px) moves that edge.
      roiStart_ = *roi_;
      const QPointF a = widgetPoint(roi_->lo[axisU()] - 0.5, roi_->lo[axisV()] - 0.5);
      const QPointF b = widgetPoint(roi_->hi[axisU()] + 0.5, roi_->hi[axisV()] + 0.5);
      const QRectF r = QRectF(a, b).normalized();
      const QPointF q = e->position();
      const bool inY = q.y() > r.top() - 6 && q.y() < r.bottom() + 6, inX = q.x() > r.left() - 6 && q.x() < r.right() + 6;
      if (inY && std::abs(q.x() - r.left()) < 6) roiEdge_ = 0;
      else if (inY && std::abs(q.x() - r.right()) < 6) roiEdge_ = 1;
      else if (inX && std::abs(q.y() - r.top()) < 6) roiEdge_ = 2;
      else if (inX && std::abs(q.y() - r.bottom()) < 6) roiEdge_ = 3;
    }
    dragRoi(e->position());
    return;
  }
  if (e->button() == Qt::LeftButton && tool_ != SliceTool::Navigate) {
    drag_ = Drag::Tool;
    Index3 v;
    if (voxelAt(e->position(), v)) emit toolPressed(v, inPlane(e->position()), e->modifiers());
    return;
  }
  if (e->button() == Qt::LeftButton) {
    Index3 v;
    if (voxelAt(e->position(), v)) state_->setCursor(v);
  }
}

void SliceView::mouseDoubleClickEvent(QMouseEvent* e) {
  if (tool_ != SliceTool::Navigate && e->button() == Qt::LeftButton && volume_) {
    emit toolDoubleClicked(inPlane(e->position()));
    return;
  }
  QWidget::mouseDoubleClickEvent(e);
}

void SliceView::leaveEvent(QEvent*) {
  mouse_.reset();
  update();
}

void SliceView::mouseMoveEvent(QMouseEvent* e) {
  Index3 v;
  if (!volume_) return;
  if (voxelAt(e->position(), v)) emit hovered(v, volume_->at(v[0], v[1], v[2]));
  if (tool_ == SliceTool::Brush) {
    mouse_ = e->position();
    update();
  }
  if (drag_ == Drag::Tool) {
    if (voxelAt(e->position(), v)) emit toolMoved(v, inPlane(e->position()));
    return;
  }
  const QPointF d = e->position() - dragStart_;
  if (drag_ == Drag::Roi) {
    dragRoi(e->position());
    return;
  }
  if (drag_ == Drag::Cursor && voxelAt(e->position(), v)) {
    state_->setCursor(v);
  } else if (drag_ == Drag::WindowLevel) {
    // Window widens to the right, level rises upwards; 4 HU per pixel.
    state_->setWindowLevel(dragWindow_ + 4 * d.x(), dragLevel_ - 4 * d.y());
  } else if (drag_ == Drag::Pan) {
    pan_ = dragPan_ + d;
    update();
  }
}

void SliceView::mouseReleaseEvent(QMouseEvent*) {
  if (drag_ == Drag::Tool) emit toolReleased();
  drag_ = Drag::None;
}

void SliceView::dragRoi(const QPointF& p) {
  Index3 v;
  if (!voxelAt(p, v)) return;
  image::Box b;
  if (roiEdge_ < 0) {
    b = roi_ ? *roi_ : image::Box{{0, 0, 0}, {volume_->geom.dims[0] - 1, volume_->geom.dims[1] - 1, volume_->geom.dims[2] - 1}};
    for (int a : {axisU(), axisV()}) {
      b.lo[a] = std::min(roiAnchor_[a], v[a]);
      b.hi[a] = std::max(roiAnchor_[a], v[a]);
    }
  } else {
    b = roiStart_;
    // Edges as drawn: left/right along u; top/bottom along v (top is the high v when flipped).
    const int a = roiEdge_ < 2 ? axisU() : axisV();
    const bool low = roiEdge_ == 0 || (roiEdge_ == 2) != flipV();
    if (low) b.lo[a] = std::min(v[a], b.hi[a]);
    else b.hi[a] = std::max(v[a], b.lo[a]);
  }
  state_->setRoi(b);
}

void SliceView::stepSlice(int delta) {
  if (!volume_) return;
  Index3 v = cursor_;
  v[normal()] = std::clamp<int64_t>(v[normal()] + delta, 0, sliceCount() - 1);
  state_->setCursor(v);
}

void SliceView::wheelEvent(QWheelEvent* e) {
  const int steps = e->angleDelta().y() / 120;
  if (tool_ != SliceTool::Navigate && (e->modifiers() & Qt::ShiftModifier)) {
    emit toolWheel(steps != 0 ? steps : e->angleDelta().x() / 120);  // some systems turn Shift+wheel sideways
    return;
  }
  if (e->modifiers() & Qt::ControlModifier) {
    zoom_ = std::clamp(zoom_ * std::pow(1.15, steps), 0.25, 32.0);
    update();
  } else {
    stepSlice(steps);
  }
}

void SliceView::keyPressEvent(QKeyEvent* e) {
  switch (e->key()) {
    case Qt::Key_Up: stepSlice(1); break;
    case Qt::Key_Down: stepSlice(-1); break;
    case Qt::Key_PageUp: stepSlice(10); break;
    case Qt::Key_PageDown: stepSlice(-10); break;
    case Qt::Key_Return:
    case Qt::Key_Enter:
    case Qt::Key_Escape:
    case Qt::Key_Delete:
    case Qt::Key_Backspace:
      if (tool_ != SliceTool::Navigate) {
        emit toolKey(e->key());
        break;
      }
      [[fallthrough]];
    default: QWidget::keyPressEvent(e);
  }
}

}  // namespace osteo::widgets
