// The panels' parameters as the document's settings: journalled when they settle, restored from a project.
#include "MainWindow.h"

#include <QCheckBox>
#include <QStatusBar>
#include <algorithm>
#include <cmath>

#include "FilterPanel.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "base/JsonInteger.h"
#include "base/ParamsJson.h"
#include "document/Project.h"
#include "segmentation/Brush.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/HoleFill.h"

namespace osteo::app {

nlohmann::json MainWindow::currentSettings() const {
  const segmentation::DrawRule rule = labelPanel_->drawRule();
  segmentation::SnakeParams snake = snakePanel_->params();
  snake.bubbles = bubbles_;
  nlohmann::json region = osteo::paramsToJson(regionParams());
  region["shown"] = showRegion_->isChecked();
  // The labels ticked in the mesh panel are what a replay meshes.
  surface::SurfaceParams surface = meshPanel_->surfaceParams();
  const std::vector<uint8_t> meshed = meshPanel_->checkedLabels();
  if (!meshed.empty()) surface.label = meshed.front();
  surface.labels.assign(meshed.size() > 1 ? meshed.begin() : meshed.end(), meshed.end());
  return {{"filters", pipeline::chainToJson(filterPanel_->chain())},
          {"stretch", osteo::paramsToJson(stretch_)},
          {"region", region},
          {"snake", osteo::paramsToJson(snake)},
          {"labels", labelPanel_->table()},
          {"active_label", labelPanel_->activeLabel()},
          {"draw_over", {{"mode", rule.mode}, {"label", rule.only}}},
          {"surface", osteo::paramsToJson(surface)},
          {"tetgen", osteo::paramsToJson(meshPanel_->tetParams())},
          {"export", osteo::paramsToJson(exportParams_)},
          {"meshed", meshedWith_}};
}

void MainWindow::journalSettings() {
  if (!doc_.volume() || replaying_) return;
  const nlohmann::json now = currentSettings();
  for (const auto& [key, value] : now.items())
    if (!doc_.state().settings.contains(key) || doc_.state().settings[key] != value) journal({{"op", "set"}, {"key", key}, {"value", value}});
}

void MainWindow::restoreSettings(const nlohmann::json& s) {
  auto warn = [this](const std::string& m) { statusBar()->showMessage(tr("Project settings: ") + QString::fromStdString(m), 6000); };
  if (s.contains("filters")) {
    if (auto chain = pipeline::chainFromJson(s["filters"])) filterPanel_->setChain(*chain);
    else warn(chain.error().message);
  }
  if (s.contains("stretch")) {
    if (auto st = osteo::paramsFromJson<image::StretchParams>(s["stretch"]); st && image::validateStretch(*st)) setStretch(*st);
  }
  if (s.contains("region")) {
    const auto& r = s["region"];
    const auto now = regionParams();
    setRegionPanel({r.value("lower", now.lower), r.value("upper", now.upper), r.value("smoothness", now.smoothness)},
                   r.value("shown", false));
  }
  try {
    if (s.contains("labels")) labelPanel_->setTable(s["labels"].get<segmentation::LabelTable>());
    if (s.contains("active_label")) labelPanel_->setActiveLabel(jsonInteger<uint8_t>(s["active_label"]));
    if (s.contains("draw_over"))
      labelPanel_->setDrawRule({s["draw_over"].at("mode").get<segmentation::DrawOver>(), jsonInteger<uint8_t>(s["draw_over"].at("label"))});
  } catch (const std::exception& e) {
    warn(e.what());
  }
  if (s.contains("snake")) {
    if (auto p = osteo::paramsFromJson<segmentation::SnakeParams>(s["snake"])) {
      snakePanel_->setParams(*p);
      setBubbles(p->bubbles, p->bubbles.empty() ? -1 : 0);
    } else {
      warn(p.error().message);
    }
  }
  if (s.contains("surface")) {
    if (auto p = osteo::paramsFromJson<surface::SurfaceParams>(s["surface"])) meshPanel_->setSurfaceParams(*p);
    else warn(p.error().message);
  }
  if (s.contains("tetgen")) {
    if (auto p = osteo::paramsFromJson<volmesh::TetParams>(s["tetgen"])) meshPanel_->setTetParams(*p);
    else warn(p.error().message);
  }
  if (s.contains("export")) {
    if (auto p = osteo::paramsFromJson<pipeline::ExportParams>(s["export"])) exportParams_ = *p;
    else warn(p.error().message);
  }
  updateLabelColours();
}

}  // namespace osteo::app
