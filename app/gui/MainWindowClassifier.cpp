// The classification presegmentation in the workstation: strokes painted with the brush in a "bone"
// and a "not bone" label, a forest trained on them off the GUI thread, its bone probability shown
// as the thresholds' overlay is, and the snake run on it. The computing is the core's
// (segmentation/Classifier); this file wires the panel, the document and the jobs.
#include <QGroupBox>
#include <QStatusBar>
#include <QVBoxLayout>
#include <chrono>

#include "ClassifierPanel.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MainWindow.h"
#include "ToolPanel.h"
#include "base/ParamsJson.h"

namespace osteo::app {

QWidget* MainWindow::buildClassifierPanel() {
  classifierPanel_ = new ClassifierPanel;
  classifierPanel_->setTable(doc_.settings().labels);
  classifierPanel_->setSettings(doc_.settings().classifier);
  // Journalled at once, not when the panels settle: the source decides the overlay and the snake's speed.
  connect(classifierPanel_, &ClassifierPanel::changed, this, [this] {
    const document::ClassifierSettings before = doc_.settings().classifier;
    const document::ClassifierSettings now = classifierPanel_->settings(before);
    if (!changeSettings([&](document::Settings& s) { s.classifier = now; })) return classifierPanel_->setSettings(before);
    if (now.use != before.use) {
      snakeSettingsChanged();  // the snake's speed is another map now
      showSpeedOverlay();
    }
  });
  connect(classifierPanel_, &ClassifierPanel::paintRequested, this, &MainWindow::paintStrokes);
  connect(classifierPanel_, &ClassifierPanel::trainRequested, this, &MainWindow::trainClassifier);
  connect(classifierPanel_, &ClassifierPanel::clearStrokesRequested, this, &MainWindow::clearNotBoneStrokes);
  auto* group = new QGroupBox(tr("Classifier"));
  auto* layout = new QVBoxLayout(group);
  layout->addWidget(classifierPanel_);
  return group;
}

image::Box MainWindow::roiOrScan() const {
  const auto& d = doc_.volume()->geom.dims;
  return viewState_->roi().value_or(image::Box{{0, 0, 0}, {d[0] - 1, d[1] - 1, d[2] - 1}});
}

void MainWindow::paintStrokes(bool bone) {
  if (!doc_.labels()) return;
  document::ClassifierSettings c = doc_.settings().classifier;
  int label = bone ? c.boneLabel : c.notBoneLabel;
  if (!bone && (label == 0 || !doc_.settings().labels.find(uint8_t(label)))) {
    // The not-bone label is made on first use, grey so that it reads as "not this".
    const uint8_t made = labelPanel_->addLabel();
    if (made == 0) return refused(badInput("all 255 label values are used"));
    segmentation::LabelTable t = labelPanel_->table();
    for (auto& l : t.labels)
      if (l.value == made) {
        l.name = "not bone";
        l.color = {150, 150, 150};
      }
    c.notBoneLabel = made;
    if (!changeSettings([&](document::Settings& s) {
          s.labels = t;
          s.classifier = c;
        }))
      return;
    labelPanel_->setTable(t);
    updateLabelColours();
    classifierPanel_->setSettings(c);
    label = made;
  }
  labelPanel_->setActiveLabel(uint8_t(label));
  toolPanel_->setErasing(false);
  toolPanel_->setTool(widgets::SliceTool::Brush);
  statusBar()->showMessage(bone ? tr("Paint a few strokes on bone (label %1), then Train").arg(label)
                                : tr("Paint a few strokes on what is not bone (label %1), then Train").arg(label),
                           6000);
}

void MainWindow::trainClassifier() {
  if (!doc_.volume() || !doc_.labels()) return;
  const document::ClassifierSettings c = doc_.settings().classifier;
  const image::Box box = roiOrScan();
  auto strokes = std::make_shared<image::LabelVolume>(
      segmentation::strokesFrom(*doc_.labels(), box, uint8_t(c.boneLabel), uint8_t(c.notBoneLabel)));
  const int64_t boneVoxels = std::count(strokes->data.begin(), strokes->data.end(), 1);
  const int64_t notBoneVoxels = std::count(strokes->data.begin(), strokes->data.end(), 2);
  if (!boneVoxels || !notBoneVoxels) {
    statusBar()->showMessage(tr("Paint strokes of both bone and not bone inside the ROI first (Paint bone, Paint not bone)"), 6000);
    return;
  }
  struct Trained {
    segmentation::Forest forest;
    image::FloatVolume map;
    double seconds = 0;
  };
  auto out = std::make_shared<Trained>();
  auto volume = doc_.volume();
  startJob(
      tr("Training the classifier..."),
      [volume, box, strokes, c, out](TaskContext& ctx) -> QString {
        const auto t0 = std::chrono::steady_clock::now();
        const image::FloatVolume image = image::cropAs<float>(*volume, box);
        auto forest = segmentation::trainForest(image, *strokes, c.stage(), ctx);
        if (!forest) return QString::fromStdString(forest.error().message);
        auto map = segmentation::classify(image, *forest, ctx);
        if (!map) return QString::fromStdString(map.error().message);
        out->forest = std::move(forest).value();
        out->map = std::move(map).value();
        out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return {};
      },
      [this, out, box, volume, boneVoxels, notBoneVoxels] {
        document::ClassifierSettings trained = doc_.settings().classifier;
        trained.model = out->forest;
        trained.use = true;
        if (!changeSettings([&](document::Settings& s) { s.classifier = trained; })) return;
        classifierPanel_->setSettings(trained);
        keepClassifiedMap(std::move(out->map), box, volume);
        const QString what = tr("Trained on %1 bone and %2 not-bone voxels: %3 trees, %4 s")
                                 .arg(boneVoxels)
                                 .arg(notBoneVoxels)
                                 .arg(trained.trees)
                                 .arg(out->seconds, 0, 'f', 1);
        classifierPanel_->setStatus(what);
        statusBar()->showMessage(what + tr(": the snake now runs on its map"), 6000);
        snakeSettingsChanged();
        showSpeedOverlay();
      });
}

void MainWindow::clearNotBoneStrokes() {
  const uint8_t label = uint8_t(doc_.settings().classifier.notBoneLabel);
  if (!doc_.labels() || label == 0) return;
  std::vector<segmentation::LabelDelta::Change> erased;
  const auto& l = doc_.labels()->data;
  for (size_t o = 0; o < l.size(); ++o)
    if (l[o] == label) erased.push_back({int64_t(o), label, 0});
  const int64_t n = int64_t(erased.size());
  commitLabelEdit(segmentation::LabelDelta::fromChanges(std::move(erased)), false, tr("Clear not-bone strokes"));
  statusBar()->showMessage(tr("Erased %1 not-bone stroke voxels").arg(n), 4000);
}

void MainWindow::keepClassifiedMap(image::FloatVolume map, const image::Box& box, std::shared_ptr<const image::ScanVolume> scan) {
  classified_ = std::make_shared<const image::FloatVolume>(std::move(map));
  classifiedBox_ = box;
  classifiedScan_ = scan;
}

bool MainWindow::classifiedMapIsCurrent(const image::Box& box) const {
  return classified_ && classifiedBox_ == box && classifiedScan_.lock() == doc_.volume();
}

void MainWindow::showSpeedOverlay() {
  const auto& s = doc_.settings();
  const bool classifier = s.classifier.use;
  const bool region = s.regionShown && !classifier && s.region.lower < s.region.upper;
  if (s.regionShown && !classifier && !region) statusBar()->showMessage(tr("The lower threshold must be below the upper one"), 3000);
  if (s.regionShown && classifier && !s.classifier.model.empty() && doc_.volume() && !classifiedMapIsCurrent(roiOrScan()))
    classifyForOverlay();
  for (widgets::SliceView* v : views_) {
    v->setIntensityRegion(region ? std::optional(s.region) : std::nullopt);
    v->setProbability(s.regionShown && classifier ? classified_ : nullptr, classifiedBox_.lo);
  }
  histogram_->setIntensityRegion(region ? std::optional(s.region) : std::nullopt);
}

void MainWindow::classifyForOverlay() {
  if (classifying_) return;
  classifying_ = true;
  auto volume = doc_.volume();
  const image::Box box = roiOrScan();
  const segmentation::Forest forest = doc_.settings().classifier.model;
  auto map = std::make_shared<image::FloatVolume>();
  startJob(
      tr("Classifying..."),
      [volume, box, forest, map](TaskContext& ctx) -> QString {
        auto r = segmentation::classifyIn(*volume, box, forest, ctx);
        if (!r) return QString::fromStdString(r.error().message);
        *map = std::move(r).value();
        return {};
      },
      [this, volume, box, map] {
        keepClassifiedMap(std::move(*map), box, volume);
        showSpeedOverlay();
      },
      [this] { classifying_ = false; });
}

Result<MainWindow::SnakeSpeed> MainWindow::snakeSpeed(const image::Box& box) const {
  const auto& s = doc_.settings();
  auto volume = doc_.volume();
  if (!s.classifier.use) {
    const segmentation::IntensityRegionParams region = s.region;
    // The scan's HU through the region's function: no probability volume beside the scan.
    return SnakeSpeed{[volume, box, region]() -> Result<segmentation::SpeedSource> {
                        return segmentation::SpeedSource(segmentation::ScanRegion{volume, box, region});
                      },
                      pipeline::stageToJson(region)};
  }
  if (s.classifier.model.empty()) return badInput("train the classifier first (or take the speed from the thresholds)");
  const nlohmann::json stage = pipeline::stageToJson(s.classifier.stage());
  if (classifiedMapIsCurrent(box))  // the map the training showed: not made twice
    return SnakeSpeed{[map = classified_]() -> Result<segmentation::SpeedSource> { return segmentation::SpeedSource(*map); }, stage};
  return SnakeSpeed{[volume, box, forest = s.classifier.model]() -> Result<segmentation::SpeedSource> {
                      TaskContext ctx;
                      auto map = segmentation::classifyIn(*volume, box, forest, ctx);
                      if (!map) return map.error();
                      return segmentation::SpeedSource(std::move(map).value());
                    },
                    stage};
}

}  // namespace osteo::app
