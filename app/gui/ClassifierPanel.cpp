#include "ClassifierPanel.h"

#include <QComboBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>

namespace osteo::app {

ClassifierPanel::ClassifierPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  form->setContentsMargins(0, 0, 0, 0);
  source_ = new QComboBox;
  source_->setObjectName("speed-source");
  source_->addItems({tr("Thresholds"), tr("Classifier (strokes)")});
  source_->setToolTip(tr("Where the snake's speed and the red overlay come from: the thresholds above, or a forest "
                         "trained on your strokes (for contrast-filled vessels, enamel or metal as bright as bone)"));
  bone_ = new QComboBox;
  bone_->setObjectName("classifier-bone-label");
  bone_->setToolTip(tr("The label the bone strokes are painted in (the bone being segmented)"));
  notBone_ = new QComboBox;
  notBone_->setObjectName("classifier-not-bone-label");
  notBone_->setToolTip(tr("The label the not-bone strokes are painted in (made by the first Paint not bone)"));
  auto spin = [](int lo, int hi, int value, const QString& tip) {
    auto* b = new QSpinBox;
    b->setRange(lo, hi);
    b->setValue(value);
    b->setToolTip(tip);
    return b;
  };
  const document::ClassifierSettings defaults;
  trees_ = spin(1, 200, defaults.trees, tr("Trees in the forest: more are smoother and slower"));
  depth_ = spin(1, 20, defaults.depth, tr("Largest depth of a tree: deeper learns finer texture, and overfits sooner"));
  auto button = [this](const QString& text, const char* name, const QString& tip) {
    auto* b = new QPushButton(text);
    b->setObjectName(name);
    b->setToolTip(tip);
    return b;
  };
  auto* paintBone = button(tr("Paint bone"), "paint-bone", tr("The brush, in the bone strokes' label: paint a few lines on bone"));
  auto* paintNot = button(tr("Paint not bone"), "paint-not-bone",
                          tr("The brush, in the not-bone label: paint a few lines on what the thresholds mistake for bone"));
  auto* train = button(tr("Train"), "classifier-train", tr("Learn the strokes inside the ROI and show the bone probability"));
  auto* clear = button(tr("Clear not-bone strokes"), "classifier-clear", tr("Erase the not-bone label (undoable)"));
  status_ = new QLabel(tr("Not trained"));
  status_->setWordWrap(true);
  auto* paints = new QHBoxLayout;
  paints->addWidget(paintBone);
  paints->addWidget(paintNot);
  auto* actions = new QHBoxLayout;
  actions->addWidget(train);
  actions->addWidget(clear);
  form->addRow(tr("Speed from"), source_);
  form->addRow(tr("Bone strokes"), bone_);
  form->addRow(tr("Not bone"), notBone_);
  form->addRow(paints);
  form->addRow(tr("Trees"), trees_);
  form->addRow(tr("Depth"), depth_);
  form->addRow(actions);
  form->addRow(status_);
  for (QComboBox* b : {source_, bone_, notBone_}) connect(b, &QComboBox::currentIndexChanged, this, &ClassifierPanel::changed);
  for (QSpinBox* b : {trees_, depth_}) connect(b, &QSpinBox::valueChanged, this, &ClassifierPanel::changed);
  connect(paintBone, &QPushButton::clicked, this, [this] { emit paintRequested(true); });
  connect(paintNot, &QPushButton::clicked, this, [this] { emit paintRequested(false); });
  connect(train, &QPushButton::clicked, this, &ClassifierPanel::trainRequested);
  connect(clear, &QPushButton::clicked, this, &ClassifierPanel::clearStrokesRequested);
}

void ClassifierPanel::fillLabels(QComboBox* box, int value) {
  const QSignalBlocker block(box);
  box->clear();
  if (box == notBone_) box->addItem(tr("(none yet)"), 0);
  for (const auto& l : table_.labels) box->addItem(QString("%1  %2").arg(l.value).arg(QString::fromStdString(l.name)), int(l.value));
  const int at = box->findData(value);
  box->setCurrentIndex(at >= 0 ? at : 0);
}

void ClassifierPanel::setTable(const segmentation::LabelTable& t) {
  table_ = t;
  const int bone = bone_->currentData().toInt(), notBone = notBone_->currentData().toInt();
  fillLabels(bone_, bone);
  fillLabels(notBone_, notBone);
}

document::ClassifierSettings ClassifierPanel::settings(const document::ClassifierSettings& base) const {
  document::ClassifierSettings s = base;
  s.use = source_->currentIndex() == 1;
  if (bone_->count()) s.boneLabel = bone_->currentData().toInt();
  s.notBoneLabel = notBone_->currentData().toInt();
  s.trees = trees_->value();
  s.depth = depth_->value();
  return s;
}

void ClassifierPanel::setSettings(const document::ClassifierSettings& s) {
  {
    const QSignalBlocker b1(source_), b2(trees_), b3(depth_);
    source_->setCurrentIndex(s.use ? 1 : 0);
    trees_->setValue(s.trees);
    depth_->setValue(s.depth);
  }
  fillLabels(bone_, s.boneLabel);
  fillLabels(notBone_, s.notBoneLabel);
}

void ClassifierPanel::setStatus(const QString& text) { status_->setText(text); }

QPushButton* ClassifierPanel::button(const QString& name) const { return findChild<QPushButton*>(name); }

}  // namespace osteo::app
