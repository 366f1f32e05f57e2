// The panels' parameters as the document's settings: journalled when they settle, restored from a project.
#include "MainWindow.h"

#include <QCheckBox>
#include <QStatusBar>

#include "ClassifierPanel.h"
#include "FilterPanel.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"

namespace osteo::app {

document::Settings MainWindow::currentSettings() const {
  // The document's own (the label table, the thresholds), with what the panels hold until it settles.
  document::Settings s = doc_.settings();
  s.filters = filterPanel_->chain();
  s.stretch = stretch_;
  s.snake = snakePanel_->params();
  s.snake.bubbles = bubbles_;
  s.activeLabel = labelPanel_->activeLabel();
  s.drawOver = labelPanel_->drawRule();
  // The labels ticked in the mesh panel are what a replay meshes.
  s.surface = meshPanel_->surfaceParams();
  const std::vector<uint8_t> meshed = meshPanel_->checkedLabels();
  if (!meshed.empty()) s.surface.label = meshed.front();
  s.surface.labels.assign(meshed.size() > 1 ? meshed.begin() : meshed.end(), meshed.end());
  s.tetgen = meshPanel_->tetParams();
  s.exports = exportParams_;
  s.meshed = meshedWith_;
  return s;
}

void MainWindow::journalSettings() {
  if (!doc_.volume() || replaying_) return;
  const document::Settings now = currentSettings();
  changeSettings([&](document::Settings& s) { s = now; });
}

document::Settings MainWindow::restoreSettings(const nlohmann::json& saved) {
  const auto read = document::settingsFromJson(saved, currentSettings());
  if (!read.problems.empty())
    statusBar()->showMessage(tr("Project settings: ") + QString::fromStdString(read.problems), 6000);
  const document::Settings& s = read.settings;
  filterPanel_->setChain(s.filters);
  setStretch(s.stretch);
  setRegionPanel(s.region, s.regionShown);
  labelPanel_->setTable(s.labels);
  labelPanel_->setActiveLabel(s.activeLabel);
  labelPanel_->setDrawRule(s.drawOver);
  snakePanel_->setParams(s.snake);
  setBubbles(s.snake.bubbles, s.snake.bubbles.empty() ? -1 : 0);
  meshPanel_->setSurfaceParams(s.surface);
  meshPanel_->setTetParams(s.tetgen);
  exportParams_ = s.exports;
  updateLabelColours();
  classifierPanel_->setSettings(s.classifier);  // after the label table its combo boxes list
  showSpeedOverlay();
  return s;
}

}  // namespace osteo::app
