#pragma once
// Progress and cancellation for long stages. The GUI and the CLI pass one in; a stage calls
// progress() now and then and stops with ErrorKind::Cancelled when cancelled() turns true.
// progress() may be called from worker threads: the callback must be thread-safe. A negative
// fraction means the stage cannot tell how far it is (show a busy indicator).
#include <atomic>
#include <functional>
#include <string>

namespace osteo {

class TaskContext {
 public:
  using ProgressFn = std::function<void(double fraction, const std::string& text)>;
  TaskContext() = default;
  explicit TaskContext(ProgressFn fn) : progress_(std::move(fn)) {}

  void progress(double fraction, const std::string& text = {}) const {
    if (progress_) progress_(fraction, text);
  }
  bool cancelled() const { return cancel_.load(std::memory_order_relaxed); }
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }

 private:
  ProgressFn progress_;
  std::atomic<bool> cancel_{false};
};

}  // namespace osteo
