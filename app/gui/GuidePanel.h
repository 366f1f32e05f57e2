#pragma once
// The guided path for a first session: the workflow's steps (open, mend the defective slices the
// slice check found, ROI, preset, bubbles, snake, finish, surface, tetrahedra, export) as a strip that ticks off what is done, and for the next one
// what to do, why, and what waits on it; "Show me" brings up the tool or panel for it.
#include <QWidget>

class QLabel;
class QPushButton;

namespace osteo::app {

struct GuideState {
  bool scan = false, defective = false;  // defective: slices the check flagged, not yet replaced
  bool roi = false, preset = false, bubbles = false, snakeRan = false, labelled = false;
  bool surfaces = false, tets = false, exported = false;
  bool surfaceFailed = false;  // the last Make surfaces failed
};

class GuidePanel : public QWidget {
  Q_OBJECT
 public:
  enum Step { Open, Mend, Roi, Preset, Bubbles, Snake, Finish, Surface, Tets, Export, Done };
  static Step nextStep(const GuideState& s);

  explicit GuidePanel(QWidget* parent = nullptr);
  void setState(const GuideState& s);
  Step step() const { return step_; }
  QString hint() const;

 signals:
  void showMe(int step);

 private:
  QLabel* strip_ = nullptr;
  QLabel* hint_ = nullptr;
  QPushButton* showMe_ = nullptr;
  Step step_ = Done;  // before the first setState
};

}  // namespace osteo::app
