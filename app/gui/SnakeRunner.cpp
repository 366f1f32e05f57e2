#include "SnakeRunner.h"

#include <QtConcurrent/QtConcurrentRun>
#include <chrono>

#include "Guarded.h"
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

void SnakeRunner::publish(const segmentation::RegionCompetition& rc, const float* phi, bool withSurface,
                          const segmentation::SnakeStatus& status) {
  SnakeFrame f;
  f.mask = std::make_shared<const image::LabelVolume>(rc.maskOf(phi));
  f.shift = shift_;
  f.status = status;
  // Frames of a session dropped meanwhile (new bubbles or forces) are stale: not shown.
  const segmentation::RegionCompetition* source = &rc;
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
      auto s = surface::isoSurface(*mask, {1}, ctx);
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

void SnakeRunner::start(std::shared_ptr<const image::ScanVolume> scan, const image::Box& box,
                        const segmentation::IntensityRegionParams& region, const segmentation::SnakeParams& params) {
  if (watcher_) {  // once the current run has stopped
    pause_ = true;
    pending_.push_back([=, this] { start(scan, box, region, params); });
    return;
  }
  session_.reset();
  latest_ = {};
  params_ = params;
  shift_ = box.lo;
  starting_ = true;
  watcher_ = new QFutureWatcher<QString>(this);
  connect(watcher_, &QFutureWatcher<QString>::finished, this, &SnakeRunner::finished);
  watcher_->setFuture(QtConcurrent::run([this, scan, box, region, params] { return guarded([&]() -> QString {
    auto speed = segmentation::intensityRegionIn(*scan, box, region);
    if (!speed) return QString::fromStdString(speed.error().message);
    auto rc = segmentation::RegionCompetition::create(std::move(speed).value(), params, box.lo);
    if (!rc) return QString::fromStdString(rc.error().message);
    std::shared_ptr<segmentation::RegionCompetition> s(std::move(rc).value());
    QMetaObject::invokeMethod(this, [this, s] { session_ = s; }, Qt::QueuedConnection);  // before its first frame
    publish(*s, s->levelSet().data.data(), true, s->status());
    return {};
  }); }));
}

void SnakeRunner::launch(int iterations) {
  if (watcher_) {  // a session being built: run once it is there
    if (starting_) pending_.push_back([this, iterations] { launch(iterations); });
    return;
  }
  if (!session_ || iterations <= 0) return;
  pause_ = false;
  watcher_ = new QFutureWatcher<QString>(this);
  connect(watcher_, &QFutureWatcher<QString>::finished, this, &SnakeRunner::finished);
  auto rc = session_;
  watcher_->setFuture(QtConcurrent::run([this, rc, iterations] { return guarded([&]() -> QString {
    TaskContext ctx;
    auto lastFrame = Clock::now(), lastSurface = Clock::now();
    auto r = rc->run(iterations, ctx, [&](int done, double rms, const float* phi) {
      if (pause_) return false;
      if (msSince(lastFrame) >= kFrameMs) {
        const bool surface = msSince(lastSurface) >= kSurfaceMs;
        segmentation::SnakeStatus running = rc->status();
        running.iterations = done;
        running.rmsChange = rms;
        publish(*rc, phi, surface, running);
        lastFrame = Clock::now();
        if (surface) lastSurface = lastFrame;
      }
      return true;
    });
    if (!r) return QString::fromStdString(r.error().message);
    publish(*rc, rc->levelSet().data.data(), true, rc->status());
    return {};
  }); }));
}

void SnakeRunner::finished() {
  const QString error = watcher_->result();
  watcher_->deleteLater();
  watcher_ = nullptr;
  starting_ = false;
  if (!error.isEmpty()) emit failed(error);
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
  if (session_) launch(params_.iterations - session_->status().iterations);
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
  publish(*session_, session_->levelSet().data.data(), true, session_->status());
}

void SnakeRunner::reset() {
  if (watcher_) pause_ = true;
  pending_.clear();
  rewindPending_ = false;
  session_.reset();
  latest_ = {};
}

}  // namespace osteo::app
