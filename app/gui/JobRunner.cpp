#include "JobRunner.h"

#include <QFutureWatcher>
#include <QProgressBar>
#include <QPushButton>
#include <QtConcurrent/QtConcurrentRun>
#include <atomic>

#include "Guarded.h"

namespace osteo::app {

JobRunner::JobRunner(QProgressBar* progress, QPushButton* cancel, QObject* parent)
    : QObject(parent), progress_(progress), cancel_(cancel) {
  connect(cancel_, &QPushButton::clicked, this, &JobRunner::cancel);
}

JobRunner::~JobRunner() { cancelAndWait(); }

void JobRunner::enqueue(const QString& what, Work work, Finished finished, std::function<void()> always,
                        std::function<void()> prepare) {
  const bool wasBusy = busy();
  queue_.push_back({what, std::move(work), std::move(finished), std::move(always), std::move(prepare)});
  if (!wasBusy) emit busyChanged(true);
  if (!running_ && !finishing_) startNext();
}

std::shared_ptr<TaskContext> JobRunner::progressContext() {
  // Workers report often; the bar is told only in 10% steps. Under a QOpenGLWidget every repaint
  // recomposes the whole window through OpenGL, which on software GL costs tens of milliseconds.
  auto shown = std::make_shared<std::atomic<int>>(-1);
  const int generation = ++generation_;
  return std::make_shared<TaskContext>([this, shown, generation](double f, const std::string&) {
    const int percent = int(f * 10) * 10;
    if (f < 0 || shown->exchange(percent) == percent) return;
    QMetaObject::invokeMethod(
        this, [this, generation, percent] {
          if (generation == generation_ && running_) progress_->setValue(percent);  // not a cancelled job's
        },
        Qt::QueuedConnection);
  });
}

void JobRunner::startNext() {
  if (queue_.empty()) {
    progress_->hide();
    cancel_->hide();
    emit busyChanged(false);
    return;
  }
  current_ = std::move(queue_.front());
  queue_.pop_front();
  context_ = progressContext();
  progress_->setValue(0);
  progress_->show();
  cancel_->show();
  emit started(current_.what);
  if (current_.prepare) current_.prepare();
  running_ = new QFutureWatcher<QString>(this);
  connect(running_, &QFutureWatcher<QString>::finished, this, [this] {
    const QString error = running_->result();
    running_->deleteLater();
    running_ = nullptr;
    Job job = std::move(current_);
    current_ = {};
    finishing_ = true;  // a job its callbacks queue waits for them to return
    if (job.finished) job.finished(error);
    if (job.always) job.always();
    finishing_ = false;
    startNext();
  });
  auto ctx = context_;
  Work work = current_.work;
  running_->setFuture(QtConcurrent::run([ctx, work] { return guarded([&] { return work(*ctx); }); }));
}

void JobRunner::cancel() {
  if (!running_ && queue_.empty()) return;
  std::vector<std::function<void()>> always;
  if (running_) {
    context_->cancel();
    // The thread ends at its next check; nothing waits for it.
    disconnect(running_, nullptr, this, nullptr);
    auto* ending = running_;
    cancelledRunning_.push_back(ending);
    connect(ending, &QFutureWatcher<QString>::finished, this, [this, ending] {
      std::erase(cancelledRunning_, ending);
      ending->deleteLater();
    });
    running_ = nullptr;
    context_.reset();
    always.push_back(std::move(current_.always));
    current_ = {};
  }
  for (auto& j : queue_) always.push_back(std::move(j.always));
  queue_.clear();
  if (!finishing_) {
    progress_->hide();
    cancel_->hide();
    emit busyChanged(false);
  }
  emit cancelled();
  for (auto& a : always)
    if (a) a();
}

void JobRunner::cancelAndWait() {
  if (running_) {
    context_->cancel();
    running_->waitForFinished();
  }
  for (auto* w : cancelledRunning_) w->waitForFinished();
}

}  // namespace osteo::app
