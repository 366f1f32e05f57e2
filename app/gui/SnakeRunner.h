#pragma once
// Runs the region-competition snake on a worker thread for the workstation: step N iterations, play
// until paused (or the maximum), rewind to the bubbles. While it runs it hands the GUI the newest
// inside mask about every 50 ms and a surface of it about once a second; the GUI never waits for it.
// Commands given while a run is going (rewind, a new session) are carried out when it stops.
#include <QFutureWatcher>
#include <QObject>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "image/Crop.h"
#include "segmentation/LabelCompetition.h"
#include "surface/Surface.h"

namespace osteo::app {

struct SnakeFrame {
  std::shared_ptr<const image::LabelVolume> mask;  // each bone's label, on a box around the bones
  Index3 shift{0, 0, 0};                           // the box's first voxel in the scan
  segmentation::SnakeStatus status;
  std::shared_ptr<const surface::Surface> surface;  // set on some frames only
};

// A session put aside with its contour (a bubble change restarts the snake; undoing the change
// brings this back).
struct ParkedSnake {
  std::shared_ptr<segmentation::LabelCompetition> session;
  SnakeFrame latest;
  segmentation::SnakeParams params;
  Index3 shift{0, 0, 0};
};

class SnakeRunner : public QObject {
  Q_OBJECT
 public:
  explicit SnakeRunner(QObject* parent = nullptr);
  ~SnakeRunner() override;

  // Makes the speed of the ROI (the scan's intensity region or the classifier's map), off the GUI thread.
  using SpeedMaker = std::function<Result<segmentation::SpeedSource>()>;
  // A new session on the ROI `box`, whose speed `speed` makes; bubbles without a label grow `label`.
  void start(SpeedMaker speed, const image::Box& box, const segmentation::SnakeParams& params, uint8_t label);
  bool hasSession() const { return session_ != nullptr || starting_; }
  void step(int iterations);
  void play();  // up to the parameters' maximum iterations (past it: the maximum once more)
  void pause();
  void rewind();
  void reset();  // drops the session
  // Takes p's maximum iterations when p differs from the session's parameters in nothing else
  // (the contour is kept); false otherwise (the session must restart).
  bool setMaximum(const segmentation::SnakeParams& p);
  // The session with its contour, when it has run (null otherwise); and one taken back (replacing
  // the current session, once a run going on has stopped).
  std::shared_ptr<ParkedSnake> park() const;
  void unpark(const ParkedSnake& p);
  bool running() const { return watcher_ != nullptr; }
  const SnakeFrame& latest() const { return latest_; }
  // The session's bubbles on no bone (indices into its bubbles; none before a session).
  std::vector<size_t> bubblesOffBone() const { return session_ ? session_->bubblesOffBone() : std::vector<size_t>{}; }
  // The last run was a Play that stopped because it reached the maximum iterations.
  bool reachedMaximum() const { return reachedMaximum_; }
  int maximum() const { return params_.iterations; }
  // Milliseconds between published frames (tests and benchmarks read how many arrived).
  static constexpr int kFrameMs = 50, kSurfaceMs = 1000;

 signals:
  void frame(const osteo::app::SnakeFrame& f);
  void stopped();  // a run ended (paused, done or converged)
  void failed(const QString& message);

 private:
  void launch(int iterations);
  void finished();
  void publish(const segmentation::LabelCompetition* source, segmentation::LabelCompetition::Around labels, bool withSurface,
               const segmentation::SnakeStatus& status);

  std::shared_ptr<segmentation::LabelCompetition> session_;
  Index3 shift_{0, 0, 0};
  segmentation::SnakeParams params_;
  bool starting_ = false;
  std::atomic<bool> pause_{false};
  std::atomic<bool> surfacing_{false};  // a surface job is running
  QFuture<void> surfaceJob_;
  bool rewindPending_ = false;
  int playUntil_ = 0;  // the iteration the running Play ends at (0: not a Play)
  bool reachedMaximum_ = false;
  std::vector<std::function<void()>> pending_;  // commands given while a job ran, in order
  SnakeFrame latest_;
  QFutureWatcher<QString>* watcher_ = nullptr;  // the running job; its result is an error message or ""
};

}  // namespace osteo::app

Q_DECLARE_METATYPE(osteo::app::SnakeFrame)
