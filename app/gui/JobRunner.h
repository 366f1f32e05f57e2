#pragma once
// The workstation's one job queue: long work (loading a scan, filters, surfaces, TetGen, exports,
// replaying a project) runs off the GUI thread, one job at a time in the order asked, with one
// progress bar and one Cancel button in the status bar. Cancel returns the window to idle at once:
// the running job is told to stop and its result, if any, is dropped; queued jobs are dropped too.
#include <QObject>
#include <QString>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "base/TaskContext.h"

class QProgressBar;
class QPushButton;
template <class T>
class QFutureWatcher;

namespace osteo::app {

class JobRunner : public QObject {
  Q_OBJECT
 public:
  using Work = std::function<QString(TaskContext&)>;        // off the GUI thread: "" or what went wrong
  using Finished = std::function<void(const QString& error)>;  // on it, once the work ran to its end
  JobRunner(QProgressBar* progress, QPushButton* cancel, QObject* parent);
  ~JobRunner() override;
  // `always` runs however the job ends, after `finished` or when it is cancelled or dropped.
  // `prepare` runs on the GUI thread when the job starts, after every job queued before it has
  // finished: a job that works on a copy of the document takes its copy there.
  void enqueue(const QString& what, Work work, Finished finished, std::function<void()> always = {},
               std::function<void()> prepare = {});
  void cancel();
  void cancelAndWait();  // for the window's destructor: no job thread outlives it
  bool busy() const { return running_ != nullptr || finishing_ || !queue_.empty(); }

 signals:
  void started(const QString& what);
  void busyChanged(bool busy);
  void cancelled();

 private:
  struct Job {
    QString what;
    Work work;
    Finished finished;
    std::function<void()> always;
    std::function<void()> prepare;
  };
  void startNext();
  std::shared_ptr<TaskContext> progressContext();

  QProgressBar* progress_;
  QPushButton* cancel_;
  std::deque<Job> queue_;
  QFutureWatcher<QString>* running_ = nullptr;
  Job current_;
  std::shared_ptr<TaskContext> context_;
  bool finishing_ = false;  // the last job's callbacks are running
  int generation_ = 0;  // of the running job's context: progress of a cancelled one is not shown
  std::vector<QFutureWatcher<QString>*> cancelledRunning_;  // threads still ending after a cancel
};

}  // namespace osteo::app
