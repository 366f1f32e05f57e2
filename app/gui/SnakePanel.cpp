#include "SnakePanel.h"

#include <QCheckBox>
#include <QColor>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSpinBox>
#include <QStackedWidget>
#include <QVBoxLayout>

#include <algorithm>

#include "ParamForm.h"

namespace osteo::app {

SnakePanel::SnakePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  bubbles_ = new QListWidget;
  bubbles_->setObjectName("bubbles");
  bubbles_->setMaximumHeight(90);
  bubbles_->setToolTip(tr("Bubbles: spherical seeds of the snake. With the bubble tool, click to add one, drag one to "
                          "move it, Shift+wheel resizes, Delete removes it"));
  layout->addWidget(bubbles_);
  activeTool_ = new QLabel;
  activeTool_->setObjectName("snake-active-tool");
  activeTool_->setWordWrap(true);
  layout->addWidget(activeTool_);
  auto* bubbleRow = new QHBoxLayout;
  radius_ = new QDoubleSpinBox;
  radius_->setObjectName("bubble-radius");
  radius_->setRange(0.5, 100);
  radius_->setValue(5);
  radius_->setSuffix(" mm");
  radius_->setToolTip(tr("Radius of the selected bubble, or of the next one placed (mm)"));
  auto* add = new QPushButton(tr("Add at cursor"));
  add->setToolTip(tr("A bubble at the crosshair"));
  auto* del = new QPushButton(tr("Delete"));
  auto* relabel = new QPushButton(tr("Use active label"));
  relabel->setObjectName("bubble-active-label");
  relabel->setToolTip(tr("The selected bubble grows the active label (the label list's current line): a suggestion "
                         "that landed in a bone seeded with another label joins it"));
  bubbleRow->addWidget(new QLabel(tr("Radius")));
  bubbleRow->addWidget(radius_);
  bubbleRow->addWidget(add);
  bubbleRow->addWidget(del);
  layout->addLayout(bubbleRow);
  auto* suggestRow = new QHBoxLayout;
  auto* suggest = new QPushButton(tr("Suggest bubbles"));
  suggest->setObjectName("suggest-bubbles");
  suggest->setToolTip(tr("A bubble in each bone of the bone probability map (the thresholds), in the ROI: the bright "
                         "voxels split where bones meet at a narrow neck (a joint, a facet); bones that hold a bubble "
                         "already get none. Keep them, or select one and Delete it"));
  labelPerBone_ = new QCheckBox(tr("A label per bone"));
  labelPerBone_->setObjectName("suggest-label-per-bone");
  labelPerBone_->setChecked(true);
  labelPerBone_->setToolTip(tr("Each suggested bone gets a label of its own, so that the bones compete: the bone under "
                               "the crosshair (or the largest) the active label, if no bubble has it yet, the others new "
                               "labels; unticked, all get the active label"));
  suggestRow->addWidget(suggest);
  suggestRow->addWidget(labelPerBone_);
  suggestRow->addWidget(relabel);
  layout->addLayout(suggestRow);
  connect(suggest, &QPushButton::clicked, this, [this] { emit suggestBubblesRequested(); });
  connect(bubbles_, &QListWidget::currentRowChanged, this, [this](int row) { emit bubbleSelected(row); });
  connect(radius_, &QDoubleSpinBox::valueChanged, this, [this](double v) { emit radiusChanged(v); });
  connect(add, &QPushButton::clicked, this, [this] { emit addBubbleRequested(); });
  connect(del, &QPushButton::clicked, this, [this] { emit deleteBubbleRequested(); });
  connect(relabel, &QPushButton::clicked, this, [this] { emit relabelBubbleRequested(); });

  mode_ = new QComboBox;
  mode_->setObjectName("snake-mode");
  mode_->addItems({tr("Intuitive"), tr("Advanced")});
  mode_->setToolTip(tr("Intuitive: balloon and curvature only; advanced: every weight and exponent"));
  layout->addWidget(mode_);
  modes_ = new QStackedWidget;
  auto* intuitive = new QWidget;
  auto* form = new QFormLayout(intuitive);
  form->setContentsMargins(0, 0, 0, 0);
  balloon_ = new QDoubleSpinBox;
  balloon_->setObjectName("balloon");
  balloon_->setRange(-100, 100);
  balloon_->setSingleStep(0.1);
  balloon_->setToolTip(tr("Balloon (propagation) weight alpha: how fast the contour grows where bone is likely "
                          "(reference Table 9.7: 1; femur and patella 3)"));
  curvature_ = new QDoubleSpinBox;
  curvature_->setObjectName("curvature");
  curvature_->setRange(0, 100);
  curvature_->setSingleStep(0.05);
  curvature_->setToolTip(tr("Curvature (smoothing) weight beta: keeps the contour smooth (Table 9.7: 0.2)"));
  form->addRow(tr("Balloon force"), balloon_);
  form->addRow(tr("Curvature force"), curvature_);
  modes_->addWidget(intuitive);
  advanced_ = new ParamForm;
  modes_->addWidget(advanced_);
  layout->addWidget(modes_);
  connect(mode_, &QComboBox::currentIndexChanged, this, [this](int i) {
    modes_->setCurrentIndex(i);
    setParams(params_);
  });
  auto changed = [this] {
    params_.propagation = balloon_->value();
    params_.curvature = curvature_->value();
    emit paramsChanged();
  };
  connect(balloon_, &QDoubleSpinBox::valueChanged, this, changed);
  connect(curvature_, &QDoubleSpinBox::valueChanged, this, changed);
  connect(advanced_, &ParamForm::changed, this, [this] {
    auto p = advanced_->value<segmentation::SnakeParams>();
    p.bubbles = params_.bubbles;
    params_ = p;
    emit paramsChanged();
  });

  auto* controls = new QGridLayout;
  stepSize_ = new QSpinBox;
  stepSize_->setObjectName("step-size");
  stepSize_->setRange(1, 10000);
  stepSize_->setValue(10);
  stepSize_->setToolTip(tr("Iterations per Step"));
  step_ = new QPushButton(tr("Step"));
  step_->setToolTip(tr("Evolve the contour by the given number of iterations"));
  play_ = new QPushButton(tr("Play"));
  play_->setCheckable(true);
  play_->setToolTip(tr("Evolve until paused or the maximum number of iterations"));
  rewind_ = new QPushButton(tr("Rewind"));
  rewind_->setToolTip(tr("Back to the bubbles"));
  finish_ = new QPushButton(tr("Finish"));
  finish_->setToolTip(tr("Write the contour's inside into the active label (one undoable edit, draw-over rule applies)"));
  controls->addWidget(stepSize_, 0, 0);
  controls->addWidget(step_, 0, 1);
  controls->addWidget(play_, 0, 2);
  controls->addWidget(rewind_, 1, 0);
  controls->addWidget(finish_, 1, 1, 1, 2);
  layout->addLayout(controls);
  status_ = new QLabel(tr("No contour yet: place bubbles, then Step or Play"));
  status_->setObjectName("snake-status");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addStretch(1);
  connect(step_, &QPushButton::clicked, this, [this] { emit stepRequested(stepSize_->value()); });
  connect(play_, &QPushButton::toggled, this, [this](bool on) {
    play_->setText(on ? tr("Pause") : tr("Play"));
    emit playToggled(on);
  });
  connect(rewind_, &QPushButton::clicked, this, [this] { emit rewindRequested(); });
  connect(finish_, &QPushButton::clicked, this, [this] { emit finishRequested(); });
  setParams(params_);
}

void SnakePanel::setParams(const segmentation::SnakeParams& p) {
  params_ = p;
  const QSignalBlocker b1(balloon_), b2(curvature_);
  balloon_->setValue(p.propagation);
  curvature_->setValue(p.curvature);
  if (mode_->currentIndex() == 1) advanced_->edit(p, {"bubbles"});
}

void SnakePanel::setBubbles(const std::vector<segmentation::Bubble>& bubbles, int selected) {
  if (bubbles != params_.bubbles) offBone_.clear();  // found for other bubbles
  params_.bubbles = bubbles;
  const QSignalBlocker block(bubbles_);
  bubbles_->clear();
  for (size_t i = 0; i < bubbles.size(); ++i) {
    const auto& b = bubbles[i];
    const bool off = std::find(offBone_.begin(), offBone_.end(), i) != offBone_.end();
    auto* item = new QListWidgetItem(QString("%1: voxel %2, %3, %4   r %5 mm   label %6%7").arg(i + 1).arg(b.center[0])
                                         .arg(b.center[1]).arg(b.center[2]).arg(b.radiusMm, 0, 'f', 1).arg(b.label)
                                         .arg(off ? tr("   on no bone") : QString()));
    if (off) {
      item->setForeground(QColor(200, 40, 40));
      item->setToolTip(tr("The bone map is at or below 0 throughout this bubble: it shrinks away and grows nothing. "
                          "Drag it onto the bone or make it larger."));
    }
    bubbles_->addItem(item);
  }
  bubbles_->setCurrentRow(selected);
  if (selected >= 0 && selected < int(bubbles.size())) {
    const QSignalBlocker b2(radius_);
    radius_->setValue(bubbles[size_t(selected)].radiusMm);
  }
}

void SnakePanel::setBubblesOffBone(const std::vector<size_t>& offBone) {
  if (offBone == offBone_) return;
  offBone_ = offBone;
  setBubbles(params_.bubbles, bubbles_->currentRow());
}

bool SnakePanel::labelPerBone() const { return labelPerBone_->isChecked(); }

double SnakePanel::radius() const { return radius_->value(); }
int SnakePanel::stepSize() const { return stepSize_->value(); }

void SnakePanel::setActiveTool(const QString& text) { activeTool_->setText(text); }

void SnakePanel::setStatus(const segmentation::SnakeStatus& s, bool running, const QString& why) {
  status_->setText(tr("Iteration %1   RMS change %2%3%4%5")
                       .arg(s.iterations)
                       .arg(s.rmsChange, 0, 'g', 3)
                       .arg(s.converged ? tr("   converged") : QString())
                       .arg(running ? tr("   running") : QString())
                       .arg(why.isEmpty() ? QString() : "\n" + why));
  if (!running && play_->isChecked()) {
    const QSignalBlocker block(play_);
    play_->setChecked(false);
    play_->setText(tr("Play"));
  }
}

}  // namespace osteo::app
