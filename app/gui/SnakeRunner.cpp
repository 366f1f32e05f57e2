#include "SnakeRunner.h"

#include <QtConcurrent/QtConcurrentRun>
#include <chrono>

#include "Guarded.h"
#include "base/ParamsJson.h"
#include "surface/IsoSurface.h"

namespace osteo::app {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
}  // namespace

SnakeRunner::SnakeRunner(QObject* parent) : QObject(parent) { qRegisterMetaType<SnakeFrame>(); }

SnakeRunner::~SnakeRunner() {
  if (watcher_) {
    pause_ = true;
    watcher_->waitForFinished();
  }
  surfaceJob_.waitForFinished();  // it reports to this object
}

void SnakeRunner::publish(const segmentation::LabelCompetition* source, segmentation::LabelCompetition::Around labels,
                          bool withSurface, const segmentation::SnakeStatus& status) {
  SnakeFrame f;
  f.mask = std::make_shared<const image::LabelVolume>(std::move(labels.map));
  f.shift = {shift_[0] + labels.first[0], shift_[1] + labels.first[1], shift_[2] + labels.first[2]};
  f.status = status;
  // Frames of a session dropped meanwhile (new bubbles or forces) are stale: not shown.
  QMetaObject::invokeMethod(this, [this, f, source] {
    if (session_.get() != source) return;
    SnakeFrame shown = f;
    shown.surface = latest_.surface;  // the last surface until a newer one is ready
    latest_ = shown;
    emit frame(shown);
  }, Qt::QueuedConnection);
  // The surface takes a few hundred milliseconds on a large ROI: made beside the evolution, one at a
  // time, so that neither the contour nor the iterations wait for it.
  if (!withSurface || surfacing_.exchange(true)) return;
  surfaceJob_ = QtConcurrent::run([this, mask = f.mask, source] {
    TaskContext ctx;
    std::shared_ptr<const surface::Surface> made;
    try {  // a failed surface only leaves the last one shown
      auto s = surface::boneSurface(*mask, ctx);  // the preview shows every bone as one surface
      if (s) made = std::make_shared<const surface::Surface>(std::move(s).value());
    } catch (...) {
    }
    QMetaObject::invokeMethod(this, [this, made, source] {
      surfacing_ = false;
      if (!made || session_.get() != source) return;
      latest_.surface = made;
      emit frame(latest_);
    }, Qt::QueuedConnection);
  });
}

void SnakeRunner::start(SpeedMaker speed, const image::Box& box, const segmentation::SnakeParams& params, uint8_t label) {
  if (watcher_) {  // once the current run has stopped
    pause_ = true;
    pending_.push_back([=, this] { start(speed, box, params, label); });
    return;
  }
  session_.reset();
  latest_ = {};
  params_ = params;
  shift_ = box.lo;
  starting_ = true;
  watcher_ = new QFutureWatcher<QString>(this);
  connect(watcher_, &QFutureWatcher<QString>::finished, this, &SnakeRunner::finished);
  watcher_->setFuture(QtConcurrent::run([this, speed, box, params, label] { return guarded([&]() -> QString {
    auto made = speed();
    if (!made) return QString::fromStdString(made.error().message);
    auto rc = segmentation::LabelCompetition::create(std::move(made).value(), params, box.lo, label);
    if (!rc) return QString::fromStdString(rc.error().message);
    std::shared_ptr<segmentation::LabelCompetition> s(std::move(rc).value());
    QMetaObject::invokeMethod(this, [this, s] { session_ = s; }, Qt::QueuedConnection);  // before its first frame
    publish(s.get(), s->labelsAround(), true, s->status());
    return {};
  }); }));
}

void SnakeRunner::launch(int iterations) {
  if (watcher_) {  // a session being built: run once it is there
    if (starting_) pending_.push_back([this, iterations] { launch(iterations); });
    return;
  }
  if (!session_ || iterations <= 0) {
    QMetaObject::invokeMethod(this, &SnakeRunner::stopped, Qt::QueuedConnection);  // the panel's Play comes back
    return;
  }
  pause_ = false;
  watcher_ = new QFutureWatcher<QString>(this);
  connect(watcher_, &QFutureWatcher<QString>::finished, this, &SnakeRunner::finished);
  auto rc = session_;
  watcher_->setFuture(QtConcurrent::run([this, rc, iterations] { return guarded([&]() -> QString {
    TaskContext ctx;
    auto lastFrame = Clock::now(), lastSurface = Clock::now();
    auto r = rc->run(iterations, ctx, [&](const segmentation::SnakeStatus& running, const auto& labels) {
      if (pause_) return false;
      if (msSince(lastFrame) >= kFrameMs) {
        const bool surface = msSince(lastSurface) >= kSurfaceMs;
        publish(rc.get(), labels(), surface, running);
        lastFrame = Clock::now();
        if (surface) lastSurface = lastFrame;
      }
      return true;
    });
    if (!r) return QString::fromStdString(r.error().message);
    publish(rc.get(), rc->labelsAround(), true, rc->status());
    return {};
  }); }));
}

void SnakeRunner::finished() {
  const QString error = watcher_->result();
  watcher_->deleteLater();
  watcher_ = nullptr;
  starting_ = false;
  if (!error.isEmpty()) emit failed(error);
  reachedMaximum_ = error.isEmpty() && session_ && playUntil_ > 0 && session_->status().iterations >= playUntil_ &&
                    !session_->status().converged;
  playUntil_ = 0;
  if (rewindPending_) {
    rewindPending_ = false;
    rewind();
  }
  emit stopped();
  if (!pending_.empty()) {
    auto next = pending_.front();
    pending_.erase(pending_.begin());
    next();
  }
}

void SnakeRunner::step(int iterations) { launch(iterations); }

void SnakeRunner::play() {
  if (starting_) {
    pending_.push_back([this] { play(); });
    return;
  }
  if (!session_) return;
  // At (or past) the maximum, Play runs the maximum once more: pressing it never does nothing.
  const int done = session_->status().iterations, left = params_.iterations - done;
  const int run = left > 0 ? left : params_.iterations;
  launch(run);
  if (watcher_) playUntil_ = done + run;
}

void SnakeRunner::pause() {
  pause_ = true;
  pending_.clear();
}

void SnakeRunner::rewind() {
  if (watcher_) {
    pause_ = true;
    rewindPending_ = true;
    return;
  }
  if (!session_) return;
  session_->rewind();
  publish(session_.get(), session_->labelsAround(), true, session_->status());
}

bool SnakeRunner::setMaximum(const segmentation::SnakeParams& p) {
  if (!session_) return false;
  segmentation::SnakeParams same = p;
  same.iterations = params_.iterations;
  same.bubbles = params_.bubbles;  // the window's bubbles, not the panel's, are the session's seeds
  if (paramsToJson(same) != paramsToJson(params_)) return false;
  params_.iterations = p.iterations;
  return true;
}

std::shared_ptr<ParkedSnake> SnakeRunner::park() const {
  if (!session_ || latest_.status.iterations == 0) return nullptr;
  return std::make_shared<ParkedSnake>(ParkedSnake{session_, latest_, params_, shift_});
}

void SnakeRunner::unpark(const ParkedSnake& p) {
  if (watcher_) {
    pause_ = true;
    pending_.push_back([this, p] { unpark(p); });
    return;
  }
  session_ = p.session;
  latest_ = p.latest;
  params_ = p.params;
  shift_ = p.shift;
  emit frame(latest_);
  emit stopped();
}

void SnakeRunner::reset() {
  if (watcher_) pause_ = true;
  pending_.clear();
  rewindPending_ = false;
  session_.reset();
  latest_ = {};
}

}  // namespace osteo::app
