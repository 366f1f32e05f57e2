// The workstation's interactive segmentation: the filter chain and its live preview, the stretch
// curve, bubbles and the snake, the brush and polygon tools, label clean-up, and how all of it is
// journalled and restored. The computing is the core's; this file wires panels, views and jobs.
#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <algorithm>
#include <cmath>
#include <map>

#include "ClassifierPanel.h"
#include "EditCommands.h"
#include "FilterPanel.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "PanelScroll.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "SpinBoxLetterKeys.h"
#include "ToolPanel.h"
#include "tools/PolygonTool.h"
#include "VolumeView3D.h"
#include "base/JsonInteger.h"
#include "base/ParamsJson.h"
#include "document/Project.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/BubbleSuggestions.h"
#include "segmentation/EdgeTrim.h"
#include "segmentation/JointSplit.h"
#include "segmentation/Brush.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/HoleFill.h"
#include "segmentation/LabelCompetition.h"

namespace osteo::app {

using widgets::SliceTool;
using widgets::SliceView;

namespace {

// The view showing slices normal to voxel axis `axis` (axial: k, sagittal: i, coronal: j).
int viewOfAxis(int axis) { return axis == 2 ? 0 : axis == 0 ? 1 : 2; }

QDockWidget* dock(QMainWindow* w, const QString& title, const char* name, QWidget* content) {
  auto* d = new QDockWidget(title, w);
  d->setObjectName(name);
  d->setWidget(content);
  w->addDockWidget(Qt::LeftDockWidgetArea, d);
  return d;
}

}  // namespace

void MainWindow::buildSegmentationDocks() {
  settingsTimer_ = new QTimer(this);
  settingsTimer_->setSingleShot(true);
  settingsTimer_->setInterval(400);
  connect(settingsTimer_, &QTimer::timeout, this, &MainWindow::journalSettings);
  previewTimer_ = new QTimer(this);
  previewTimer_->setSingleShot(true);
  previewTimer_->setInterval(50);  // debounce: a spin box held down asks for few previews, not dozens
  connect(previewTimer_, &QTimer::timeout, this, &MainWindow::updatePreview);

  filterPanel_ = new FilterPanel;
  connect(filterPanel_, &FilterPanel::chainChanged, this, [this] {
    schedulePreview();
    settingsTimer_->start();
  });
  connect(filterPanel_, &FilterPanel::previewModeChanged, this, &MainWindow::schedulePreview);
  connect(filterPanel_, &FilterPanel::applyRequested, this, &MainWindow::applyFilterChain);
  filterPanel_->setChain({image::AnisoParams{}});

  tools_ = labelTools(*this);
  polygonTool_ = static_cast<PolygonTool*>(tools_[size_t(SliceTool::Polygon)].get());
  toolPanel_ = new ToolPanel(tools_);
  labelPanel_ = new LabelPanel;
  auto* labelsAndTools = new QWidget;
  auto* lt = new QVBoxLayout(labelsAndTools);
  lt->setContentsMargins(0, 0, 0, 0);
  lt->addWidget(labelPanel_, 2);
  lt->addWidget(toolPanel_, 3);
  // The label table is the document's: the panel's edit is journalled first, or taken back.
  connect(labelPanel_, &LabelPanel::tableChanged, this, [this] {
    if (!changeSettings([this](document::Settings& s) { s.labels = labelPanel_->table(); }))
      labelPanel_->setTable(doc_.settings().labels);
    updateLabelColours();
  });
  connect(labelPanel_, &LabelPanel::activeChanged, this, [this] { settingsTimer_->start(); });
  connect(labelPanel_, &LabelPanel::drawRuleChanged, this, [this] { settingsTimer_->start(); });
  connect(labelPanel_, &LabelPanel::mergeRequested, this, &MainWindow::mergeActiveLabelInto);
  connect(toolPanel_, &ToolPanel::toolChanged, this, &MainWindow::showActiveTool);
  connect(toolPanel_, &ToolPanel::brushChanged, this, &MainWindow::updateBrushOutline);
  // Tool keys wherever the focus is (a spin box included), except while typing in a text field.
  QList<QAction*> toolKeys;
  for (const auto& tool : tools_) {
    auto* a = new QAction(this);
    a->setShortcut(QKeySequence(tool->key()));
    a->setShortcutContext(Qt::WindowShortcut);
    a->setText(tr("Tool: %1").arg(tool->name()));
    addAction(a);
    toolKeys.push_back(a);
    connect(a, &QAction::triggered, this, [this, id = tool->id()] { toolPanel_->setTool(id); });
  }
  qApp->installEventFilter(new SpinBoxLetterKeys(toolKeys, this));
  connect(toolPanel_, &ToolPanel::polygonFill, this, &MainWindow::fillPolygon);
  connect(toolPanel_, &ToolPanel::polygonPaste, this, &MainWindow::pastePolygonOnNextSlice);
  connect(toolPanel_, &ToolPanel::polygonClear, this, [this] { polygonTool_->clear(); });
  connect(toolPanel_, &ToolPanel::polygonSplit, this, [this] { polygonTool_->splitThrough(); });
  connect(toolPanel_, &ToolPanel::fillHoles, this, &MainWindow::fillHolesOfLabels);
  connect(toolPanel_, &ToolPanel::keepLargest, this, &MainWindow::keepLargestOfLabels);
  connect(toolPanel_, &ToolPanel::solidify, this, &MainWindow::solidifyLabels);
  connect(toolPanel_, &ToolPanel::presetCleanup, this, &MainWindow::cleanUpAsThePreset);
  connect(toolPanel_, &ToolPanel::splitAbove, this, &MainWindow::splitActiveLabelAbove);
  connect(toolPanel_, &ToolPanel::splitJoints, this, &MainWindow::splitJoints);
  connect(toolPanel_, &ToolPanel::trimEdges, this, &MainWindow::trimEdges);

  snakePanel_ = new SnakePanel;
  runner_ = new SnakeRunner(this);
  showActiveTool();
  connect(snakePanel_, &SnakePanel::paramsChanged, this, [this] {
    // A new maximum of iterations keeps the contour (the status says to raise it); other forces restart it.
    if (!runner_->setMaximum(snakePanel_->params())) snakeSettingsChanged();
    settingsTimer_->start();
  });
  connect(snakePanel_, &SnakePanel::bubbleSelected, this, [this](int i) { setBubbles(bubbles_, i); });
  connect(snakePanel_, &SnakePanel::radiusChanged, this, [this](double mm) {
    if (selectedBubble_ < 0) return;
    auto b = bubbles_;
    b[size_t(selectedBubble_)].radiusMm = mm;
    setBubbles(std::move(b), selectedBubble_);
  });
  connect(snakePanel_, &SnakePanel::addBubbleRequested, this, [this] {
    if (!doc_.volume()) return;
    newBubbleGesture();
    auto b = bubbles_;
    b.push_back({viewState_->cursor(), snakePanel_->radius(), labelPanel_->activeLabel()});
    setBubbles(std::move(b), int(bubbles_.size()));
  });
  connect(snakePanel_, &SnakePanel::suggestBubblesRequested, this, &MainWindow::suggestBubbles);
  connect(snakePanel_, &SnakePanel::deleteBubbleRequested, this, [this] {
    if (selectedBubble_ < 0) return;
    newBubbleGesture();
    auto b = bubbles_;
    b.erase(b.begin() + selectedBubble_);
    setBubbles(std::move(b), std::min(selectedBubble_, int(b.size()) - 1));
  });
  connect(snakePanel_, &SnakePanel::relabelBubbleRequested, this, [this] {
    const uint8_t active = labelPanel_->activeLabel();
    if (selectedBubble_ < 0 || !active || bubbles_[size_t(selectedBubble_)].label == active) return;
    newBubbleGesture();
    auto b = bubbles_;
    b[size_t(selectedBubble_)].label = active;
    setBubbles(std::move(b), selectedBubble_);
  });
  connect(snakePanel_, &SnakePanel::stepRequested, this, [this](int n) {
    ensureSnakeSession();
    runner_->step(n);
  });
  connect(snakePanel_, &SnakePanel::playToggled, this, [this](bool on) {
    if (!on) return runner_->pause();
    ensureSnakeSession();
    runner_->play();
  });
  connect(snakePanel_, &SnakePanel::rewindRequested, runner_, &SnakeRunner::rewind);
  connect(snakePanel_, &SnakePanel::finishRequested, this, &MainWindow::finishSnake);
  connect(runner_, &SnakeRunner::frame, this, &MainWindow::showSnakeFrame);
  connect(runner_, &SnakeRunner::stopped, this, [this] { snakePanel_->setStatus(runner_->latest().status, false, snakeNotes()); });
  connect(runner_, &SnakeRunner::failed, this, [this](const QString& m) {
    snakePanel_->setStatus(runner_->latest().status, false);
    QMessageBox::warning(this, tr("Snake"), m);
  });

  QDockWidget* filters = dock(this, tr("Filters"), "filters", filterPanel_);
  QDockWidget* snake = dock(this, tr("Snake"), "snake", snakePanel_);
  QDockWidget* labels = dock(this, tr("Labels and tools"), "labels", verticalScroller(labelsAndTools));
  tabifyDockWidget(filters, snake);
  tabifyDockWidget(snake, labels);
  // The metadata joins them on the left, so the right keeps the histogram and the thresholds.
  auto* metadata = findChild<QDockWidget*>("metadata");
  removeDockWidget(metadata);
  addDockWidget(Qt::LeftDockWidgetArea, metadata);
  tabifyDockWidget(labels, metadata);
  metadata->show();
  filters->raise();

  // Stretch-curve shortcuts under the histogram.
  connect(histogram_, &widgets::HistogramView::stretchChanged, this, &MainWindow::setStretch);
  auto* row = new QHBoxLayout;
  auto* identity = new QPushButton(tr("Identity curve"));
  identity->setToolTip(tr("Reset the stretch curve to output = input"));
  auto* fromWindow = new QPushButton(tr("Stretch the window"));
  fromWindow->setToolTip(tr("A curve that stretches the current window [L - W/2, L + W/2] over the whole range "
                            "(reference Fig. 5.1), then shows the whole range"));
  row->addWidget(identity);
  row->addWidget(fromWindow);
  static_cast<QVBoxLayout*>(histogram_->parentWidget()->layout())->addLayout(row);
  connect(identity, &QPushButton::clicked, this, [this] { setStretch({}); });
  connect(fromWindow, &QPushButton::clicked, this, [this] {
    stretchWindow(viewState_->level() - viewState_->window() / 2, viewState_->level() + viewState_->window() / 2);
  });

  for (int i = 0; i < 3; ++i) {
    SliceView* v = views_[i];
    // The view's events go to its tool (no scan open: there is nothing to edit).
    connect(v, &SliceView::toolPressed, this, [this, i](const Index3& x, const QPointF& uv, Qt::KeyboardModifiers) {
      if (doc_.labels()) toolOf(i).press({i, x, uv});
    });
    connect(v, &SliceView::toolMoved, this, [this, i](const Index3& x, const QPointF& uv) {
      if (doc_.labels()) toolOf(i).move({i, x, uv});
    });
    connect(v, &SliceView::toolReleased, this, [this, i] { toolOf(i).release(i); });
    connect(v, &SliceView::toolDoubleClicked, this, [this, i](const QPointF& uv) { toolOf(i).doubleClick(i, uv); });
    connect(v, &SliceView::toolWheel, this, [this, i](int steps) { toolOf(i).wheel(i, steps); });
    connect(v, &SliceView::toolKey, this, [this, i](int key) { toolOf(i).key(i, key); });
  }
  updateBrushOutline();
}

int MainWindow::viewIndex(const QObject* view) const {
  for (int i = 0; i < 3; ++i)
    if (view == views_[i]) return i;
  return -1;
}

// ---- edits ----

void MainWindow::labelsEdited() {
  for (SliceView* v : views_) v->labelsEdited();
}

void MainWindow::updateLabelColours() {
  classifierPanel_->setTable(doc_.settings().labels);  // the labels strokes may be painted in
  widgets::LabelColours c;
  for (const auto& l : doc_.settings().labels.labels) {
    c.rgb[l.value] = qRgb(l.color[0], l.color[1], l.color[2]);
    c.alpha[l.value] = l.visible ? float(std::clamp(l.opacity, 0.0, 1.0)) * 0.6f : 0.0f;
  }
  for (SliceView* v : views_) v->setLabels(doc_.labels(), c);
}

void MainWindow::commitLabelEdit(segmentation::LabelDelta delta, bool painted, const QString& what,
                                 const nlohmann::json& from) {
  if (delta.empty()) return;
  if (painted) performed(doc_.performPainted(std::move(delta), what.toStdString(), from), what);
  else perform(std::make_unique<document::LabelMapEdit>(std::move(delta), what.toStdString(), from));
}

void MainWindow::applyFilterChain(bool roiOnly) {
  if (!doc_.volume() || busy()) return;
  const pipeline::FilterChain chain = filterPanel_->chain();
  if (chain.empty()) {
    statusBar()->showMessage(tr("Add a filter to the chain first"), 4000);
    return;
  }
  if (roiOnly && !viewState_->roi()) {
    statusBar()->showMessage(tr("Draw a box ROI first (Shift + drag in a slice view)"), 4000);
    return;
  }
  const std::optional<image::Box> box = roiOnly ? viewState_->roi() : std::nullopt;
  const nlohmann::json record = {{"op", "filter"}, {"chain", pipeline::chainToJson(chain)},
                                 {"box", box ? document::boxJson(*box) : nlohmann::json()}};
  auto out = std::make_shared<image::ScanVolume>();
  auto volume = doc_.volume();
  startJob(
      tr("Filtering..."),
      [volume, chain, box, out](TaskContext& ctx) -> QString {
        auto r = pipeline::filterScan(*volume, chain, box, ctx);
        if (!r) return QString::fromStdString(r.error().message);
        *out = std::move(r).value();
        return {};
      },
      [this, record, out] {
        if (perform(document::filterEdit(doc_.layers(), std::make_shared<const image::ScanVolume>(std::move(*out)), record)))
          statusBar()->showMessage(tr("Filtered"), 3000);
      });
}

// ---- live filter preview ----

void MainWindow::schedulePreview() {
  if (previewTimer_ && doc_.volume()) previewTimer_->start();
}

void MainWindow::updatePreview() {
  const widgets::PreviewMode mode = filterPanel_->previewMode();
  const pipeline::FilterChain chain = filterPanel_->chain();
  if (!doc_.volume() || mode == widgets::PreviewMode::Off || chain.empty()) {
    ++previewGeneration_;
    for (SliceView* v : views_) v->setPreview(nullptr, -1, widgets::PreviewMode::Off);
    return;
  }
  const int stageAxis = image::normalAxis(pipeline::planeOf(chain.front()));
  const int previewAxis = stageAxis < 0 ? 2 : stageAxis;  // a 3D chain previews axially
  const int shown = viewOfAxis(previewAxis);
  const int64_t index = views_[shown]->slice();
  const int generation = ++previewGeneration_;
  auto volume = doc_.volume();
  using Slice = std::shared_ptr<const image::FloatVolume>;
  auto* watcher = new QFutureWatcher<Slice>(this);
  connect(watcher, &QFutureWatcher<Slice>::finished, this, [this, watcher, generation, shown, index] {
    Slice s = watcher->result();
    watcher->deleteLater();
    if (generation != previewGeneration_ || !s) return;  // a newer request is on its way
    for (int i = 0; i < 3; ++i)
      views_[i]->setPreview(i == shown ? s : nullptr, index, i == shown ? filterPanel_->previewMode() : widgets::PreviewMode::Off);
  });
  watcher->setFuture(QtConcurrent::run([volume, chain, previewAxis, index]() -> Slice {
    TaskContext ctx;
    auto r = pipeline::previewSlice(*volume, chain, previewAxis, index, ctx);
    return r ? std::make_shared<const image::FloatVolume>(std::move(r).value()) : nullptr;
  }));
}

// ---- stretch ----

void MainWindow::setStretch(const image::StretchParams& s) {
  stretch_ = s;
  for (SliceView* v : views_) v->setStretch(s);
  view3d_->setDisplay(s, viewState_->window(), viewState_->level());
  if (histogram_->stretch().points != s.points) histogram_->setStretch(s);
  if (settingsTimer_) settingsTimer_->start();
}

void MainWindow::stretchWindow(double lo, double hi) {
  if (!doc_.volume()) return;
  const auto [mn, mx] = std::minmax_element(doc_.volume()->data.begin(), doc_.volume()->data.end());
  const double a = std::min<double>(*mn, lo - 1), b = std::max<double>(*mx, hi + 1);
  if (!(lo < hi)) return;
  setStretch({{{a, a}, {lo, a}, {hi, b}, {b, b}}});
  setWindowLevel(b - a, (a + b) / 2);
}

// ---- bubbles and the snake ----

void MainWindow::setBubbles(std::vector<segmentation::Bubble> bubbles, int selected, std::vector<segmentation::Label> labelsAdded) {
  const bool changed = bubbles != bubbles_;
  if (changed && !restoringBubbles_ && !replaying_ && doc_.volume()) {
    // The snake this change restarts is parked in the command; only the newest keeps one.
    auto snake = runner_->park();
    if (snake) {
      if (auto older = parkedSnake_.lock()) *older = {};
      parkedSnake_ = snake;
    }
    undo_->push(new BubbleCommand(this, bubbles_, selectedBubble_, bubbles, selected, std::move(snake), bubbleGesture_,
                                 std::move(labelsAdded)));
  }
  bubbles_ = std::move(bubbles);
  selectedBubble_ = selected >= 0 && selected < int(bubbles_.size()) ? selected : -1;
  for (SliceView* v : views_) v->setBubbles(bubbles_, selectedBubble_);
  snakePanel_->setBubbles(bubbles_, selectedBubble_);
  if (changed) {
    snakeSettingsChanged();
    settingsTimer_->start();
    const std::vector<size_t>& off = snakePanel_->bubblesOffBone();  // as snakeSettingsChanged found them
    if (!off.empty() && selectedBubble_ >= 0 && std::count(off.begin(), off.end(), size_t(selectedBubble_)))
      statusBar()->showMessage(tr("Bubble %1 lies on no bone: it would shrink away (drag it onto the bone or make it larger)")
                                   .arg(selectedBubble_ + 1), 5000);
  }
}

std::vector<size_t> MainWindow::bubblesOffBone() const {
  if (doc_.settings().classifier.use) return runner_->bubblesOffBone();
  const auto volume = doc_.volume();
  if (!volume || bubbles_.empty()) return {};
  const Index3 d = volume->geom.dims;
  const segmentation::SpeedField f(segmentation::ScanRegion{volume, {{0, 0, 0}, {d[0] - 1, d[1] - 1, d[2] - 1}}, doc_.settings().region},
                                   snakePanel_->params());
  return segmentation::bubblesOffBone(f, bubbles_, {0, 0, 0});
}

std::vector<size_t> MainWindow::showBubblesOffBone() {
  const std::vector<size_t> off = bubblesOffBone();
  snakePanel_->setBubblesOffBone(off);
  for (SliceView* v : views_) v->setBubblesOffBone(off);
  return off;
}

void MainWindow::restoreBubbles(std::vector<segmentation::Bubble> bubbles, int selected, const ParkedSnake* snake) {
  restoringBubbles_ = true;
  setBubbles(std::move(bubbles), selected);
  restoringBubbles_ = false;
  if (snake && snake->session) {
    runner_->unpark(*snake);
    statusBar()->showMessage(tr("The snake is back at iteration %1").arg(snake->latest.status.iterations), 4000);
  }
}

void MainWindow::setLabelLines(const std::vector<segmentation::Label>& lines, bool present) {
  segmentation::LabelTable t = labelPanel_->table();
  for (const segmentation::Label& l : lines) {
    const bool has = t.find(l.value).has_value();
    if (present && !has) t.labels.push_back(l);
    if (!present) std::erase_if(t.labels, [&](const segmentation::Label& m) { return m.value == l.value; });
  }
  const uint8_t active = labelPanel_->activeLabel();
  if (!changeSettings([&](document::Settings& s) { s.labels = t; })) return;
  labelPanel_->setTable(t);
  labelPanel_->setActiveLabel(active);
  updateLabelColours();
}

void MainWindow::snakeSettingsChanged() {
  if (!runner_ || !snakePanel_) return;
  if (runner_->hasSession()) {
    runner_->reset();
    for (SliceView* v : views_) v->setSnake(nullptr, {0, 0, 0});
    view3d_->setContour(nullptr);
    snakePanel_->setStatus({}, false);
    statusBar()->showMessage(tr("The snake restarts from the bubbles"), 3000);
  }
  showBubblesOffBone();  // the bubbles or the thresholds may have moved one off or onto the bone
}

void MainWindow::ensureSnakeSession() {
  if (!doc_.volume() || runner_->hasSession()) return;
  if (bubbles_.empty()) {
    statusBar()->showMessage(tr("Place at least one bubble first (bubble tool, or Add at cursor)"), 5000);
    return;
  }
  const image::Box box = roiOrScan();
  auto speed = snakeSpeed(box);
  if (!speed) {
    statusBar()->showMessage(QString::fromStdString(speed.error().message), 5000);
    return;
  }
  segmentation::SnakeParams p = snakePanel_->params();
  p.bubbles = bubbles_;
  snakeFrom_ = {{"roi", document::boxJson(box)}, {"stages", {speed->stage, pipeline::stageToJson(p)}}};
  runner_->start(speed->make, box, p, labelPanel_->activeLabel());
}

void MainWindow::showSnakeFrame(const SnakeFrame& f) {
  for (SliceView* v : views_) v->setSnake(f.mask, f.shift);
  if (f.surface) {
    // With a ROI the first contour of a session frames it: the bone, not the whole scan, fills the
    // 3D view (without one, Finish frames the grown bone; the first contour is only the bubbles).
    const bool first = !view3d_->showsContour();
    view3d_->setContour(f.surface.get());
    if (first && viewState_->roi()) view3d_->frameContent();
  }
  // With the thresholds the marks were set when the bubbles or the thresholds last changed (either
  // restarts the snake); a classifier's map is the session's, made before its first frame.
  if (doc_.settings().classifier.use) showBubblesOffBone();
  snakePanel_->setStatus(f.status, runner_->running(), snakeNotes());
}

QString MainWindow::snakeNotes() const {
  QStringList notes;
  if (!runner_->running() && runner_->reachedMaximum())
    notes << tr("Stopped at the maximum of %1 iterations (Iterations, under Advanced); Play runs %1 more").arg(runner_->maximum());
  const std::vector<size_t>& off = snakePanel_->bubblesOffBone();
  if (!off.empty()) {
    QStringList numbers;
    for (size_t b : off) numbers << QString::number(b + 1);
    notes << (off.size() == 1 ? tr("Bubble %1 lies on no bone: it shrinks away (drag it onto the bone or make it larger)")
                              : tr("Bubbles %1 lie on no bone: they shrink away (drag them onto the bone or make them larger)"))
                 .arg(numbers.join(", "));
  }
  return notes.join("\n");
}

void MainWindow::finishSnake() {
  const SnakeFrame f = runner_->latest();
  if (!f.mask || !doc_.labels()) {
    statusBar()->showMessage(tr("No contour to finish: Step or Play the snake first"), 4000);
    return;
  }
  const uint8_t label = labelPanel_->activeLabel();
  if (label == 0) return;
  runner_->pause();
  // Each bone the snake grew into its bubbles' label (the active one for bubbles of older projects).
  image::LabelVolume& labels = *doc_.labels();
  const segmentation::DrawRule rule = labelPanel_->drawRule();
  std::vector<segmentation::LabelDelta::Change> painted;
  const Index3 d = f.mask->geom.dims;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        const uint8_t value = f.mask->at(i, j, k);
        const int64_t o = labels.geom.offset(i + f.shift[0], j + f.shift[1], k + f.shift[2]);
        uint8_t& v = labels.data[size_t(o)];
        if (!value || v == value || !rule.allows(v)) continue;
        painted.push_back({o, v, value});
        v = value;
      }
  const int64_t n = int64_t(painted.size());
  nlohmann::json from = snakeFrom_;  // the snake as it ran: its parameters and the iterations it made
  from["label"] = label;
  from["stages"][1]["params"]["iterations"] = f.status.iterations;
  commitLabelEdit(segmentation::LabelDelta::fromChanges(std::move(painted)), true, tr("Snake result"), from);
  view3d_->frameContent();  // the grown bone (or its ROI), while its contour is still shown
  // The contour is now the label: its overlay and surface go (the bubbles stay for another run).
  snakeSettingsChanged();
  QStringList vanished;
  for (uint8_t v : segmentation::labelsGrownNothing(*f.mask, bubbles_, snakePanel_->bubblesOffBone(), label))
    vanished << labelName(v);
  statusBar()->showMessage(
      vanished.isEmpty()
          ? tr("The contour set %1 voxels of its bubbles' labels").arg(n)
          : tr("The contour set %1 voxels of its bubbles' labels; %2 grew nothing: its contour shrank away "
               "(place its bubbles where the bone is thickest, or lower the curvature weight)")
                .arg(n)
                .arg(vanished.join(", ")),
      vanished.isEmpty() ? 4000 : 10000);
}

QString MainWindow::labelName(uint8_t value) const {
  const auto l = labelPanel_->table().find(value);
  return l ? QString::fromStdString(l->name) : tr("label %1").arg(value);
}

// ---- label clean-up ----

void MainWindow::fillHolesOfLabels() {
  segmentation::HoleFillParams p;
  p.labels = toolPanel_->cleanupLabels(labelPanel_->activeLabel());
  editAllLabels(
      tr("Filling holes..."), tr("Fill holes"), nlohmann::json::array({pipeline::stageToJson(p)}),
      [p](image::LabelVolume& l, TaskContext&) { return segmentation::fillHoles(l, p); },
      [](int64_t n) { return tr("Filled %1 voxels").arg(n); });
}

void MainWindow::keepLargestOfLabels() {
  // The bubbles' components are kept too, as the recipe's clean-up does with the snake's bubbles
  // (so that a replay of the session gives the same voxels).
  segmentation::ComponentsParams p;
  p.labels = toolPanel_->cleanupLabels(labelPanel_->activeLabel());
  editAllLabels(
      tr("Keeping the largest components..."), tr("Keep largest component"), nlohmann::json::array({pipeline::stageToJson(p)}),
      [p, bubbles = bubbles_, active = labelPanel_->activeLabel()](image::LabelVolume& l, TaskContext&) {
        return segmentation::cleanLabels(l, p, [&](uint8_t label) {
          std::vector<int64_t> seeds;
          for (const auto& b : bubbles)
            if ((b.label ? b.label : active) == label && l.geom.contains(b.center))
              seeds.push_back(l.geom.offset(b.center[0], b.center[1], b.center[2]));
          return seeds;
        });
      },
      [](int64_t n) { return tr("Removed %1 voxels of smaller components").arg(n); });
}

void MainWindow::splitActiveLabelAbove() {
  if (!doc_.labels()) return;
  const uint8_t label = labelPanel_->activeLabel();
  const int64_t plane = viewState_->cursor()[2];
  const image::LabelVolume& l = *doc_.labels();
  const auto above = l.data.begin() + (plane + 1) * l.geom.dims[0] * l.geom.dims[1];
  if (std::find(above, l.data.end(), label) == l.data.end()) {
    statusBar()->showMessage(tr("The active label has no voxel above the crosshair's axial plane"), 4000);
    return;
  }
  std::vector<int64_t> voxels;
  for (auto it = above; it != l.data.end(); ++it)
    if (*it == label) voxels.push_back(int64_t(it - l.data.begin()));
  const int64_t n = int64_t(voxels.size());
  if (const uint8_t next = moveToNewLabel(voxels, label, tr("Split above slice %1").arg(plane)))
    statusBar()->showMessage(tr("%1 voxels above slice %2 are now label %3").arg(n).arg(plane).arg(next), 5000);
}

void MainWindow::mergeActiveLabelInto(uint8_t into) {
  const uint8_t from = labelPanel_->activeLabel();
  if (!doc_.volume() || from == 0 || into == 0 || from == into) return;
  const segmentation::LabelDelta delta =
      doc_.labels() ? segmentation::LabelDelta::relabel(*doc_.labels(), from, into) : segmentation::LabelDelta{};
  auto bubbles = bubbles_;
  int moved = 0;
  for (auto& b : bubbles)
    if (b.label == from) b.label = into, ++moved;
  const QString name = labelName(from), target = labelName(into);
  if (delta.empty() && moved == 0) {
    statusBar()->showMessage(tr("%1 has no voxel and no bubble to merge").arg(name), 4000);
    return;
  }
  // One undo step: the voxels (an edit of the document) and the bubbles (settings) together.
  const QString what = tr("Merge %1 into %2").arg(name, target);
  undo_->beginMacro(what);
  commitLabelEdit(delta, false, what);
  if (moved) {
    newBubbleGesture();
    setBubbles(std::move(bubbles), selectedBubble_);
  }
  undo_->endMacro();
  labelPanel_->setActiveLabel(into);
  statusBar()->showMessage(tr("%1 merged into %2: %3 voxels, bubbles: %4").arg(name, target).arg(delta.voxels()).arg(moved), 5000);
}

uint8_t MainWindow::moveToNewLabel(const std::vector<int64_t>& voxels, uint8_t from, const QString& what) {
  // The new label (journalled in the table), which becomes the active one.
  const uint8_t next = labelPanel_->addLabel();
  if (next == 0) {
    refused(badInput("all 255 label values are used"));
    return 0;
  }
  std::vector<segmentation::LabelDelta::Change> moved;
  moved.reserve(voxels.size());
  for (int64_t o : voxels) moved.push_back({o, from, next});
  commitLabelEdit(segmentation::LabelDelta::fromChanges(std::move(moved)), false, what);
  return next;
}

void MainWindow::suggestBubbles() {
  if (!doc_.volume()) return;
  const image::Box box = roiOrScan();
  auto volume = doc_.volume();
  const auto region = regionParams();
  auto found = std::make_shared<std::vector<segmentation::Bubble>>();
  segmentation::SuggestBubblesParams params;
  params.eachLabel = snakePanel_->labelPerBone();
  startJob(
      tr("Suggesting bubbles..."),
      [volume, box, region, found, params, placed = bubbles_, focus = viewState_->cursor()](TaskContext& ctx) -> QString {
        auto p = segmentation::intensityRegionIn(*volume, box, region);
        if (!p) return QString::fromStdString(p.error().message);
        // The bone under the crosshair first: it takes the active label.
        auto bones = segmentation::suggestBubbles(*p, box.lo, volume->geom.dims, params, placed, ctx, focus);
        if (!bones) return QString::fromStdString(bones.error().message);
        *found = std::move(bones).value();
        return {};
      },
      [this, found, params] {
        const uint8_t active = labelPanel_->activeLabel();
        segmentation::labelSuggestions(*found, active, bubbles_, labelPanel_->table(), params.eachLabel);
        std::map<uint8_t, uint8_t> added;  // a value new to the label table -> its new line's
        for (auto& b : *found) {
          if (auto it = added.find(b.label); it != added.end()) {
            b.label = it->second;
          } else if (!labelPanel_->table().find(b.label)) {
            const uint8_t value = b.label;
            b.label = added[value] = labelPanel_->addLabel();
          }
        }
        std::erase_if(*found, [](const segmentation::Bubble& b) { return b.label == 0; });  // all 255 used
        std::vector<segmentation::Label> lines;
        for (const auto& [value, line] : added)
          if (auto l = labelPanel_->table().find(line)) lines.push_back(*l);
        labelPanel_->setActiveLabel(active);
        newBubbleGesture();
        auto b = bubbles_;
        const int first = int(b.size());
        b.insert(b.end(), found->begin(), found->end());
        setBubbles(std::move(b), found->empty() ? selectedBubble_ : first, std::move(lines));
        statusBar()->showMessage(found->empty() ? tr("No unseeded bone large enough for a bubble")
                                                : tr("%1 bubble(s) suggested: keep them, or select one and Delete it").arg(found->size()),
                                 6000);
      });
}

void MainWindow::solidifyLabels() {
  segmentation::SolidifyParams p = toolPanel_->solidifyParams(labelPanel_->activeLabel());
  p.rimHu = regionParams().lower;  // the rim: the scan's voxels as bright as the bone threshold
  std::shared_ptr<const image::ScanVolume> scan = doc_.volume();
  // Solidify only turns background into a label; what it added goes in where the map (which may
  // have been edited meanwhile) is still background.
  editAllLabels(
      tr("Solidifying..."), tr("Solidify"), nlohmann::json::array({pipeline::stageToJson(p)}),
      [p, scan](image::LabelVolume& l, TaskContext& ctx) {
        const bool sameGrid = scan && scan->geom.dims == l.geom.dims;
        return segmentation::solidifyLabels(l, p, ctx, sameGrid ? segmentation::brightIn(*scan, {0, 0, 0}, p.rimHu) : segmentation::RimTest{});
      },
      [](int64_t n) { return tr("Solidify filled %1 voxels of the bones").arg(n); });
}

void MainWindow::cleanUpAsThePreset() {
  if (presetCleanup_.empty()) return;
  std::vector<segmentation::Bubble> seeds = bubbles_;  // their components are kept, as the run keeps them
  for (auto& b : seeds)
    if (!b.label) b.label = labelPanel_->activeLabel();
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : presetCleanup_) stages.push_back(pipeline::stageToJson(s));
  std::shared_ptr<const image::ScanVolume> scan = doc_.volume();
  editAllLabels(
      tr("Cleaning up as the preset..."), tr("Clean up as the preset"), stages,
      [scan, cleanup = presetCleanup_, seeds](image::LabelVolume& l, TaskContext& ctx) -> Result<int64_t> {
        if (!scan) return badInput("the clean-up needs the scan under the label map");
        auto figures = pipeline::cleanUpLabels(l, *scan, cleanup, seeds, ctx);
        if (!figures) return figures.error();
        return int64_t(figures->size());
      },
      [](int64_t n) { return tr("The preset's clean-up changed %1 voxels").arg(n); });
}

void MainWindow::editAllLabels(const QString& running, const QString& what, const nlohmann::json& stages,
                               std::function<Result<int64_t>(image::LabelVolume&, TaskContext&)> edit,
                               std::function<QString(int64_t)> done) {
  if (!doc_.labels()) return;
  // The map as the jobs queued before this one leave it: Fill holes, Keep largest and Solidify
  // clicked in a row work one after the other, as a recipe's stages do.
  auto work = std::make_shared<image::LabelVolume>();
  auto before = std::make_shared<std::vector<uint8_t>>();
  startJob(
      running,
      [work, edit](TaskContext& ctx) -> QString {
        if (work->data.empty()) return {};  // the scan was closed meanwhile
        auto r = edit(*work, ctx);
        return r ? QString() : QString::fromStdString(r.error().message);
      },
      [this, work, before, what, stages, done] {
        // Only voxels that still hold what the job saw change: an edit made meanwhile is kept.
        if (!doc_.labels() || doc_.labels()->geom.dims != work->geom.dims) return;  // another scan, or cropped meanwhile
        const image::LabelVolume& now = *doc_.labels();
        std::vector<segmentation::LabelDelta::Change> changed;
        for (size_t o = 0; o < now.data.size(); ++o)
          if (work->data[o] != (*before)[o] && now.data[o] == (*before)[o]) changed.push_back({int64_t(o), now.data[o], work->data[o]});
        const int64_t n = int64_t(changed.size());
        commitLabelEdit(segmentation::LabelDelta::fromChanges(std::move(changed)), false, what, {{"stages", stages}});
        statusBar()->showMessage(done(n), 5000);
      },
      {},
      [this, work, before] {
        if (!doc_.labels()) return;
        *work = *doc_.labels();
        *before = work->data;
      });
}

void MainWindow::splitJoints() {
  const segmentation::JointSplitParams p;
  editAllLabels(
      tr("Splitting at joints..."), tr("Split at joints"), nlohmann::json::array({pipeline::stageToJson(p)}),
      [p](image::LabelVolume& l, TaskContext& ctx) { return segmentation::splitJoints(l, p, ctx); },
      [](int64_t n) {
        return n ? tr("%1 voxels moved to the bone on their side of the joint").arg(n) : tr("No two labels touch: nothing to split");
      });
}

void MainWindow::trimEdges() {
  const segmentation::EdgeTrimParams p = toolPanel_->trimParams(labelPanel_->activeLabel());
  std::shared_ptr<const image::ScanVolume> scan = doc_.volume();
  editAllLabels(
      tr("Trimming edges..."), tr("Trim edges"), nlohmann::json::array({pipeline::stageToJson(p)}),
      [p, scan](image::LabelVolume& l, TaskContext& ctx) -> Result<int64_t> {
        if (!scan) return badInput("trim edges needs the scan under the label map");
        return segmentation::trimEdges(l, *scan, p, ctx);
      },
      [](int64_t n) {
        return n ? tr("%1 voxels of partial volume trimmed off the bones' surfaces").arg(n)
                 : tr("No surface voxel below the fraction: nothing to trim");
      });
}

}  // namespace osteo::app
