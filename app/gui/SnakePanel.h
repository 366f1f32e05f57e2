#pragma once
// The snake panel (reference ch. 6; ITK-SNAP's region competition): the bubbles as a list with the
// radius of the selected one (or of the next one placed), the forces in an intuitive mode (balloon
// and curvature) or an advanced one (every weight and exponent), and the evolution controls: Step N,
// Play/Pause, Rewind, Finish, with the iteration count and the RMS change.
#include <QWidget>

#include "segmentation/RegionCompetition.h"

class QListWidget;
class QDoubleSpinBox;
class QSpinBox;
class QPushButton;
class QLabel;
class QComboBox;
class QStackedWidget;
class QCheckBox;

namespace osteo::app {

class ParamForm;

class SnakePanel : public QWidget {
  Q_OBJECT
 public:
  explicit SnakePanel(QWidget* parent = nullptr);
  // The forces (bubbles are kept by the window and shown with setBubbles).
  segmentation::SnakeParams params() const { return params_; }
  void setParams(const segmentation::SnakeParams& p);  // does not emit paramsChanged
  void setBubbles(const std::vector<segmentation::Bubble>& bubbles, int selected);
  // Marks the bubbles (indices) on no bone, until the bubbles change.
  void setBubblesOffBone(const std::vector<size_t>& offBone);
  const std::vector<size_t>& bubblesOffBone() const { return offBone_; }
  double radius() const;
  bool labelPerBone() const;  // suggestions: each bone a label of its own
  void setActiveTool(const QString& text);  // the tool a click in a view uses
  // `why`: the reason a run stopped, when it is not obvious (the maximum reached)
  void setStatus(const segmentation::SnakeStatus& s, bool running, const QString& why = {});
  int stepSize() const;
  QPushButton* stepButton() const { return step_; }
  QPushButton* playButton() const { return play_; }
  QPushButton* rewindButton() const { return rewind_; }
  QPushButton* finishButton() const { return finish_; }
  QListWidget* bubbleList() const { return bubbles_; }
  QComboBox* modeBox() const { return mode_; }
  ParamForm* advancedForm() const { return advanced_; }
  QDoubleSpinBox* balloonBox() const { return balloon_; }

 signals:
  void paramsChanged();
  void bubbleSelected(int index);
  void radiusChanged(double mm);  // for the selected bubble
  void addBubbleRequested();      // at the crosshair
  void suggestBubblesRequested();  // one per bone (segmentation::suggestBubbles)
  void deleteBubbleRequested();
  void relabelBubbleRequested();  // the selected bubble to the active label
  void stepRequested(int iterations);
  void playToggled(bool play);
  void rewindRequested();
  void finishRequested();

 private:
  segmentation::SnakeParams params_;
  std::vector<size_t> offBone_;
  QListWidget* bubbles_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QCheckBox* labelPerBone_ = nullptr;
  QComboBox* mode_ = nullptr;
  QStackedWidget* modes_ = nullptr;
  QDoubleSpinBox* balloon_ = nullptr;
  QDoubleSpinBox* curvature_ = nullptr;
  ParamForm* advanced_ = nullptr;
  QSpinBox* stepSize_ = nullptr;
  QPushButton* step_ = nullptr;
  QPushButton* play_ = nullptr;
  QPushButton* rewind_ = nullptr;
  QPushButton* finish_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* activeTool_ = nullptr;
};

}  // namespace osteo::app
