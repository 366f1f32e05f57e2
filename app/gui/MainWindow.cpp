// The icons are compiled into the static osteo_gui library: its resources need registering by hand
// (Q_INIT_RESOURCE must be called outside any namespace).
#include "MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStackedWidget>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTimer>
#include <QActionGroup>
#include <QUndoStack>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>
#include <atomic>

#include "FilterPanel.h"
#include "Guarded.h"
#include "HelpDialogs.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SliceView.h"
#include "SnakePanel.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "WelcomePage.h"
#include "base/Parallel.h"
#include "base/ParamsJson.h"
#include "image/Histogram.h"
#include "io/SliceCheck.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/Presets.h"
#include "pipeline/Recipe.h"

static void initResources() { Q_INIT_RESOURCE(osteomesh); }

namespace osteo::app {
namespace {

QString sessionFolder() {
  const QByteArray env = qgetenv("OSTEO_SESSION");
  const QString dir = env.isEmpty() ? QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/session"
                                    : QString::fromLocal8Bit(env);
  QDir().mkpath(dir);
  return dir;
}

}  // namespace

using widgets::SliceOrientation;
using widgets::SliceView;

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent), doc_((sessionFolder() + "/journal.jsonl").toStdString()) {
  doc_.setListener([this](const document::Change& c) { documentChanged(c); });
  initResources();
  setWindowTitle("OsteoMesh[*]");  // [*]: Qt shows the unsaved-changes mark there
  setWorkerNiceness(5);  // jobs yield to the GUI thread and the GL compositor (2-core machines)
  auto* central = new QWidget;
  grid_ = new QGridLayout(central);
  grid_->setSpacing(2);
  grid_->setContentsMargins(2, 2, 2, 2);
  views_[0] = new SliceView(SliceOrientation::Axial);
  views_[1] = new SliceView(SliceOrientation::Sagittal);
  views_[2] = new SliceView(SliceOrientation::Coronal);
  view3d_ = new widgets::VolumeView3D;
  // One view state links the views; what else follows it is told here.
  viewState_ = new widgets::ViewState(this);
  connect(viewState_, &widgets::ViewState::cursorChanged, this, [this](const Index3& voxel) {
    schedulePreview();
    view3d_->setCursor3(voxel);
  });
  connect(viewState_, &widgets::ViewState::windowLevelChanged, this, [this] {
    if (!replaying_ && doc_.volume()) viewStateTimer_->start();
    showWindowLevel();
  });
  connect(viewState_, &widgets::ViewState::roiChanged, this, [this] {
    view3d_->setRoi(viewState_->roi());
    if (!replaying_) viewStateTimer_->start();
    if (histogramScope_->currentIndex() == 1) updateHistogram();
  });
  for (SliceView* v : views_) {
    v->setViewState(viewState_);
    connect(v, &SliceView::hovered, this, [this](const Index3& ix, int hu) {
      if (!doc_.volume()) return;
      const Vec3 w = doc_.volume()->geom.toWorld({double(ix[0]), double(ix[1]), double(ix[2])});
      readout_->setText(QString("voxel %1, %2, %3   %4 HU   (%5, %6, %7) mm")
                            .arg(ix[0]).arg(ix[1]).arg(ix[2]).arg(hu)
                            .arg(w[0], 0, 'f', 1).arg(w[1], 0, 'f', 1).arg(w[2], 0, 'f', 1));
    });
  }
  // Before a scan is open the centre shows the welcome page; afterwards the views.
  stack_ = new QStackedWidget;
  welcome_ = new WelcomePage;
  stack_->addWidget(welcome_);
  stack_->addWidget(central);
  setCentralWidget(stack_);
  connect(welcome_, &WelcomePage::phantomRequested, this, &MainWindow::openPhantom);
  connect(welcome_, &WelcomePage::dicomFolderRequested, this, &MainWindow::openDicomFolderDialog);
  connect(welcome_, &WelcomePage::scanFileRequested, this, &MainWindow::openScanFileDialog);
  connect(welcome_, &WelcomePage::projectRequested, this, &MainWindow::openProjectDialog);
  connect(welcome_, &WelcomePage::recentChosen, this, [this](const QString& path, bool project) {
    if (!project) return openScan(path);
    if (auto st = openProject(path); !st) QMessageBox::warning(this, tr("Cannot open project"), QString::fromStdString(st.error().message));
  });
  setLayoutMode(Layout::Grid2x2);
  for (QWidget* w : {static_cast<QWidget*>(views_[0]), static_cast<QWidget*>(views_[1]), static_cast<QWidget*>(views_[2]),
                     static_cast<QWidget*>(view3d_)})
    w->installEventFilter(this);

  infoTable_ = new QTableWidget(0, 2);
  infoTable_->setHorizontalHeaderLabels({tr("Field"), tr("Value")});
  infoTable_->horizontalHeader()->setStretchLastSection(true);
  infoTable_->verticalHeader()->hide();
  auto* dock = new QDockWidget(tr("Scan metadata"), this);
  dock->setObjectName("metadata");
  dock->setWidget(infoTable_);
  addDockWidget(Qt::RightDockWidgetArea, dock);

  undo_ = new QUndoStack(this);
  histogram_ = new widgets::HistogramView;
  histogramScope_ = new QComboBox;
  histogramScope_->addItems({tr("Whole volume"), tr("ROI")});
  histogramScope_->setToolTip(tr("Histogram of the whole volume or of the box ROI (counts on a log scale, HU)"));
  connect(histogramScope_, &QComboBox::currentIndexChanged, this, [this] { updateHistogram(); });
  auto* histPanel = new QWidget;
  auto* histLayout = new QVBoxLayout(histPanel);
  histLayout->setContentsMargins(2, 2, 2, 2);
  histLayout->addWidget(histogramScope_);
  histLayout->addWidget(histogram_);
  auto* histDock = new QDockWidget(tr("Histogram"), this);
  histDock->setObjectName("histogram");
  histDock->setWidget(histPanel);
  addDockWidget(Qt::RightDockWidgetArea, histDock);

  // Intensity region (reference ch. 6): thresholds and smoothness, previewed live.
  auto* regionPanel = new QWidget;
  auto* form = new QFormLayout(regionPanel);
  auto spin = [](double lo, double hi, double value, const QString& tip) {
    auto* b = new QDoubleSpinBox;
    b->setRange(lo, hi);
    b->setDecimals(1);
    b->setValue(value);
    b->setToolTip(tip);
    return b;
  };
  const segmentation::IntensityRegionParams defaults;
  lower_ = spin(-4096, 65535, defaults.lower, tr("Lower threshold (HU): P = 0 there"));
  upper_ = spin(-4096, 65535, defaults.upper, tr("Upper threshold (HU): P = 0 there"));
  smoothness_ = spin(0.1, 10000, defaults.smoothness, tr("Width of the sigmoid transitions (HU)"));
  showRegion_ = new QCheckBox(tr("Show the bone probability overlay"));
  showRegion_->setObjectName("region-show");
  showRegion_->setToolTip(tr("Red over the slices where the bone probability P > 0 (alpha = 0.6 P)"));
  lower_->setObjectName("region-lower");
  upper_->setObjectName("region-upper");
  smoothness_->setObjectName("region-smoothness");
  preset_ = new QComboBox;
  preset_->addItem(tr("(choose a bone)"));
  for (const auto& name : pipeline::presetNames()) preset_->addItem(QString::fromStdString(name));
  preset_->setToolTip(tr("Per-bone parameters of the reference (Tables 9.5-9.7)"));
  connect(preset_, &QComboBox::activated, this, [this](int index) {
    if (index > 0)
      if (auto st = applyPreset(preset_->itemText(index)); !st)
        QMessageBox::warning(this, tr("Preset"), QString::fromStdString(st.error().message));
  });
  form->addRow(tr("Preset"), preset_);
  form->addRow(tr("Lower (HU)"), lower_);
  form->addRow(tr("Upper (HU)"), upper_);
  form->addRow(tr("Smoothness (HU)"), smoothness_);
  form->addRow(showRegion_);
  form->addRow(buildClassifierPanel());
  // The thresholds are the document's: a change is journalled first, then shown.
  auto regionChanged = [this] {
    setRegionPanel({lower_->value(), upper_->value(), smoothness_->value()}, showRegion_->isChecked());
  };
  for (QDoubleSpinBox* b : {lower_, upper_, smoothness_}) connect(b, &QDoubleSpinBox::valueChanged, this, regionChanged);
  connect(showRegion_, &QCheckBox::toggled, this, regionChanged);
  auto* regionDock = new QDockWidget(tr("Intensity region"), this);
  regionDock->setObjectName("intensity-region");
  regionDock->setWidget(regionPanel);
  addDockWidget(Qt::RightDockWidgetArea, regionDock);

  readout_ = new QLabel;
  progress_ = new QProgressBar;
  progress_->setMaximumWidth(200);
  progress_->hide();
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->hide();
  // Permanent, so a message (a tool's hint, an error) never hides the voxel readout.
  readout_->setObjectName("voxel-readout");
  toolIndicator_ = new QLabel;
  toolIndicator_->setObjectName("tool-indicator");
  statusBar()->addPermanentWidget(readout_);
  statusBar()->addPermanentWidget(toolIndicator_);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
  jobs_ = new JobRunner(progress_, cancel_, this);
  connect(jobs_, &JobRunner::started, this, [this](const QString& what) { statusBar()->showMessage(what); });
  connect(jobs_, &JobRunner::cancelled, this, [this] { statusBar()->showMessage(tr("Cancelled"), 3000); });
  connect(jobs_, &JobRunner::busyChanged, this, [this](bool busy) {
    meshPanel_->setBusy(busy);
    filterPanel_->setBusy(busy);
  });
  buildSegmentationDocks();
  buildMeshDock();
  buildGuideDock();
  exportParams_.directory = QDir::currentPath().toStdString();
  viewStateTimer_ = new QTimer(this);
  viewStateTimer_->setSingleShot(true);
  viewStateTimer_->setInterval(300);
  connect(viewStateTimer_, &QTimer::timeout, this, [this] {
    if (!doc_.volume()) return;
    if (viewState_->roi() != doc_.state().roi) journal(document::roiRecord(viewState_->roi()));
    if (viewState_->window() != doc_.state().window || viewState_->level() != doc_.state().level)
      journal({{"op", "window_level"}, {"window", viewState_->window()}, {"level", viewState_->level()}});
  });
  auto* autosaveTimer = new QTimer(this);
  connect(autosaveTimer, &QTimer::timeout, this, &MainWindow::autosave);
  autosaveTimer->start(30000);
  buildMenus();
  setAcceptDrops(true);
  resize(1400, 950);
}

MainWindow::~MainWindow() { jobs_->cancelAndWait(); }

QString MainWindow::statusText() const { return readout_->text(); }

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Open DICOM &folder..."), QKeySequence("Ctrl+Shift+O"), this, &MainWindow::openDicomFolderDialog);
  file->addAction(tr("&Open scan file..."), QKeySequence::Open, this, &MainWindow::openScanFileDialog);
  file->addAction(tr("Open &project..."), QKeySequence("Ctrl+Alt+O"), this, &MainWindow::openProjectDialog);
  file->addAction(tr("&Save project"), QKeySequence::Save, this, [this] { saveInteractively(); });
  file->addAction(tr("Save r&ecipe..."), QKeySequence("Ctrl+Alt+S"), this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, tr("Save the session as a recipe"), "recipe.json", tr("Recipes (*.json)"));
    if (path.isEmpty()) return;
    if (auto st = saveRecipe(path); !st) QMessageBox::warning(this, tr("Cannot save the recipe"), QString::fromStdString(st.error().message));
  });
  file->addAction(tr("Load reference &labels..."), this, &MainWindow::loadReferenceLabelsDialog);
  file->addAction(tr("Open the bundled &phantom"), this, &MainWindow::openPhantom);
  QMenu* recent = file->addMenu(tr("Open &recent"));
  connect(recent, &QMenu::aboutToShow, this, [this, recent] {
    recent->clear();
    for (const QString& p : QSettings().value("recent").toStringList()) recent->addAction(p, this, [this, p] { openScan(p); });
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  QAction* undoAction = undo_->createUndoAction(this);
  undoAction->setShortcut(QKeySequence::Undo);
  QAction* redoAction = undo_->createRedoAction(this);
  redoAction->setShortcut(QKeySequence::Redo);
  edit->addAction(undoAction);
  edit->addAction(redoAction);
  edit->addSeparator();
  edit->addAction(tr("&Crop to ROI"), QKeySequence("Ctrl+Shift+C"), this, &MainWindow::cropToRoi);
  edit->addAction(tr("Clear ROI"), this, [this] { setRoi(std::nullopt); });
  edit->addAction(tr("Replace defective slices by interpolation"), this, &MainWindow::replaceDefectiveSlices);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  view->addAction(tr("2 x 2 layout"), QKeySequence("Ctrl+1"), this, [this] { setLayoutMode(Layout::Grid2x2); });
  view->addAction(tr("One large, three small"), QKeySequence("Ctrl+2"), this, [this] { setLayoutMode(Layout::OneLargeThreeSmall); });
  view->addAction(tr("Full screen"), QKeySequence(Qt::Key_F11), this, [this] {
    isFullScreen() ? showNormal() : showFullScreen();
  });
  for (int i = 0; i < 4; ++i) {
    static const char* kNames[4] = {"Axial only", "Sagittal only", "Coronal only", "3D only"};
    view->addAction(tr(kNames[i]), QKeySequence(QString("Ctrl+%1").arg(i + 3)), this, [this, i] { setLayoutMode(Layout::Single, i); });
  }
  view->addAction(tr("3D view: anterior"), QKeySequence("Ctrl+Shift+A"), this, [this] { view3d_->viewFrom(widgets::VolumeView3D::Direction::Anterior); });
  view->addAction(tr("3D view: lateral"), QKeySequence("Ctrl+Shift+L"), this, [this] { view3d_->viewFrom(widgets::VolumeView3D::Direction::Lateral); });
  view->addAction(tr("3D view: superior"), QKeySequence("Ctrl+Shift+S"), this, [this] { view3d_->viewFrom(widgets::VolumeView3D::Direction::Superior); });
  view->addAction(tr("3D view: frame the bone"), QKeySequence("Ctrl+Shift+F"), this, [this] { view3d_->frameContent(); });
  // The slice planes in the 3D view hide the snake's surface behind them: translucent or hidden on demand.
  view->addSeparator();
  auto* planes = new QActionGroup(this);
  for (const auto& [text, opacity] : {std::pair{"3D slice planes: opaque", 1.0}, std::pair{"3D slice planes: translucent", 0.3},
                                      std::pair{"3D slice planes: hidden", 0.0}}) {
    QAction* a = view->addAction(tr(text), this, [this, opacity] { view3d_->setSliceOpacity(opacity); });
    a->setCheckable(true);
    a->setChecked(opacity == 1.0);
    planes->addAction(a);
  }
  QMenu* wl = menuBar()->addMenu(tr("&Window/Level"));
  wl->addAction(tr("Bone (W 2000, L 300)"), this, [this] { setWindowLevel(2000, 300); });
  wl->addAction(tr("Soft tissue (W 400, L 40)"), this, [this] { setWindowLevel(400, 40); });
  wl->addAction(tr("Full range"), this, [this] {
    if (!doc_.volume()) return;
    const auto [lo, hi] = std::minmax_element(doc_.volume()->data.begin(), doc_.volume()->data.end());
    setWindowLevel(double(*hi - *lo), (double(*hi) + double(*lo)) / 2);
  });
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  help->addAction(tr("Keyboard &shortcuts..."), QKeySequence(Qt::Key_F1), this, [this] {
    ShortcutsDialog d(actionsWithShortcuts(menuBar()->actions(), actions()), this);
    d.exec();
  });
  help->addAction(tr("&About OsteoMesh"), this, [this] { QMessageBox::about(this, tr("About OsteoMesh"), aboutText()); });
}

bool MainWindow::showsWelcome() const { return stack_->currentIndex() == 0; }

bool MainWindow::eventFilter(QObject* watched, QEvent* e) {
  // Double-click toggles the single-view layout, except where a tool uses it (closing a polygon).
  const bool toolView = viewIndex(watched) >= 0 && views_[viewIndex(watched)]->tool() != widgets::SliceTool::Navigate;
  // The first click of a double-click moved the crosshair: where it was is put back.
  if (e->type() == QEvent::MouseButtonPress && viewIndex(watched) >= 0) {
    // Not on the second press of a double-click: that one comes after the first moved the crosshair.
    if (!lastViewPress_.isValid() || lastViewPress_.elapsed() > QApplication::doubleClickInterval())
      cursorBeforeClick_ = viewState_->cursor();
    lastViewPress_.start();
  }
  if (e->type() == QEvent::MouseButtonDblClick && !toolView) {
    if (viewIndex(watched) >= 0 && lastViewPress_.isValid() && lastViewPress_.elapsed() <= 2 * QApplication::doubleClickInterval())
      viewState_->setCursor(cursorBeforeClick_);
    QWidget* all[4] = {views_[0], views_[1], views_[2], view3d_};
    for (int i = 0; i < 4; ++i)
      if (watched == all[i]) {
        if (layout_ == Layout::Single) setLayoutMode(layoutBeforeSingle_, layoutView_);
        else {
          layoutBeforeSingle_ = layout_;
          setLayoutMode(Layout::Single, i);
        }
        return true;
      }
  }
  return QMainWindow::eventFilter(watched, e);
}

void MainWindow::setLayoutMode(Layout l, int single) {
  layout_ = l;
  layoutView_ = single;
  QWidget* all[4] = {views_[0], views_[1], views_[2], view3d_};
  for (QWidget* w : all) {
    grid_->removeWidget(w);
    w->hide();
  }
  for (int r = 0; r < 3; ++r) grid_->setRowStretch(r, 0);
  for (int c = 0; c < 3; ++c) grid_->setColumnStretch(c, 0);
  if (l == Layout::Grid2x2) {
    grid_->addWidget(all[0], 0, 0);
    grid_->addWidget(all[1], 0, 1);
    grid_->addWidget(all[2], 1, 0);
    grid_->addWidget(all[3], 1, 1);
    for (QWidget* w : all) w->show();
  } else if (l == Layout::OneLargeThreeSmall) {
    grid_->addWidget(all[single], 0, 0, 3, 1);
    int row = 0;
    for (int i = 0; i < 4; ++i)
      if (i != single) grid_->addWidget(all[i], row++, 1);
    grid_->setColumnStretch(0, 3);
    grid_->setColumnStretch(1, 1);
    for (QWidget* w : all) w->show();
  } else {
    grid_->addWidget(all[single], 0, 0);
    all[single]->show();
  }
}

void MainWindow::setWindowLevel(double window, double level) {
  if (!viewState_->setWindowLevel(window, level)) showWindowLevel();  // unchanged: shown again all the same
}

void MainWindow::showWindowLevel() {
  view3d_->setDisplay(stretch_, viewState_->window(), viewState_->level());
  histogram_->setWindowLevel(viewState_->window(), viewState_->level());
}

segmentation::IntensityRegionParams MainWindow::regionParams() const { return doc_.settings().region; }

void MainWindow::setRegionPanel(const segmentation::IntensityRegionParams& p, bool shown) {
  const bool regionMoved = !(p == doc_.settings().region);
  changeSettings([&](document::Settings& s) {
    s.region = p;
    s.regionShown = shown;
  });
  const auto& s = doc_.settings();  // as journalled (unchanged if refused)
  {
    const QSignalBlocker b1(lower_), b2(upper_), b3(smoothness_), b4(showRegion_);
    lower_->setValue(s.region.lower);
    upper_->setValue(s.region.upper);
    smoothness_->setValue(s.region.smoothness);
    showRegion_->setChecked(s.regionShown);
  }
  if (regionMoved) snakeSettingsChanged();  // the snake's speed is this region
  showSpeedOverlay();
}

bool MainWindow::changeSettings(const std::function<void(document::Settings&)>& change) {
  document::Settings s = doc_.settings();
  change(s);
  auto changed = doc_.changeSettings(s);
  if (!changed) {
    refused(Status(changed.error()));
    return false;
  }
  if (*changed > 0) setWindowModified(true);
  return true;
}

Status MainWindow::applyPreset(const QString& bone) {
  auto preset = pipeline::loadPresetFile(bone.toStdString());
  if (!preset) return preset.error();
  const pipeline::Recipe* recipe = &preset->recipe;
  if (const int at = preset_->findText(bone); at > 0) preset_->setCurrentIndex(at);  // as chosen there (activated is not emitted)
  // Table 9.5's filter chain, Table 9.7's snake forces (the bubbles stay: they belong to this scan).
  pipeline::FilterChain chain;
  for (const auto& stage : recipe->stages)
    std::visit(
        [&](const auto& p) {
          if constexpr (std::is_constructible_v<pipeline::FilterStage, std::decay_t<decltype(p)>>) chain.push_back(p);
        },
        stage);
  filterPanel_->setChain(chain);
  if (const auto* sp = recipe->find<segmentation::SnakeParams>()) {
    segmentation::SnakeParams p = *sp;
    p.bubbles = bubbles_;
    snakePanel_->setParams(p);
  }
  // The preset's bones join the label table (journalled): a value the table lacks is added, and one
  // no voxel or bubble carries yet takes the preset's name and colour (the neck's 1 is the left
  // clavicle, not the humerus); a value in use keeps the name the user knows it by.
  segmentation::LabelTable table = doc_.settings().labels;
  std::array<bool, 256> used{};
  if (doc_.labels())
    for (uint8_t v : segmentation::labelsIn(*doc_.labels())) used[v] = true;
  for (const auto& b : bubbles_) used[b.label] = true;
  bool changed = false;
  const segmentation::LabelTable named = recipe->namedLabels();
  for (const auto& l : named.labels) {
    auto it = std::find_if(table.labels.begin(), table.labels.end(), [&](const auto& t) { return t.value == l.value; });
    if (it == table.labels.end()) {
      table.labels.push_back(l);
      changed = true;
    } else if (!used[l.value] && (it->name != l.name || it->color != l.color)) {
      it->name = l.name;
      it->color = l.color;
      changed = true;
    }
  }
  // In value order, as the bones' table and Add label keep it (the preset's own label came first).
  std::stable_sort(table.labels.begin(), table.labels.end(), [](const auto& a, const auto& b) { return a.value < b.value; });
  if (changed && changeSettings([&](document::Settings& s) { s.labels = table; })) {
    labelPanel_->setTable(doc_.settings().labels);
    updateLabelColours();
  }
  labelPanel_->setActiveLabel(recipe->label.value);
  // Its clean-up as its recipe runs it (the neck's solidify without the per-slice fill, which would
  // fill the spinal canal); a preset without such a stage leaves the defaults.
  const auto* solid = recipe->find<segmentation::SolidifyParams>();
  const auto* trim = recipe->find<segmentation::EdgeTrimParams>();
  toolPanel_->setCleanupParams(solid ? *solid : segmentation::SolidifyParams{}, trim ? *trim : segmentation::EdgeTrimParams{});
  presetCleanup_.clear();
  QStringList cleanup;
  for (const auto& stage : recipe->stages)
    if (pipeline::isCleanup(stage)) {
      presetCleanup_.push_back(stage);
      cleanup << pipeline::stageId(stage);
    }
  toolPanel_->setPresetCleanup(cleanup);
  snakeSettingsChanged();
  schedulePreview();
  settingsTimer_->start();
  const auto* ir = recipe->find<segmentation::IntensityRegionParams>();
  setRegionPanel(ir ? *ir : regionParams(), true);
  meshPanel_->setSurfaceParams(preset->surfaceFor(meshPanel_->surfaceParams()));  // Tables 9.6, 9.7
  if (preset->contrast) stretchWindow(preset->contrast->level, preset->contrast->level + preset->contrast->window);
  return ok();
}

void MainWindow::setRoi(const std::optional<image::Box>& roi) {
  viewState_->setRoi(roi);
}

void MainWindow::cropToRoi() {
  if (!doc_.volume() || !viewState_->roi()) {
    statusBar()->showMessage(tr("Draw a box ROI first (Shift + drag in a slice view)"), 4000);
    return;
  }
  const image::Box box = *viewState_->roi();
  for (int a = 0; a < 3; ++a)
    if (box.lo[a] < 0 || box.hi[a] >= doc_.volume()->geom.dims[a] || box.lo[a] > box.hi[a]) {
      statusBar()->showMessage(tr("The ROI does not fit the volume"), 4000);
      return;
    }
  perform(document::cropEdit(doc_.layers(), box, document::cropRecord(box)));
}

void MainWindow::replaceDefectiveSlices() {
  const auto slices = io::defectiveSlices(info_);
  if (!doc_.volume() || slices.empty()) {
    statusBar()->showMessage(tr("The slice check found no defective slice"), 4000);
    return;
  }
  if (doc_.state().cropCount() > 0) {
    statusBar()->showMessage(tr("Replace defective slices before cropping (undo the crops first)"), 5000);
    return;
  }
  image::ScanVolume repaired = *doc_.volume();
  if (auto st = io::replaceSlices(repaired, slices); !st) return refused(st);
  const nlohmann::json record = replaying_ ? nlohmann::json() : nlohmann::json{{"op", "replace_defective"}};
  if (auto st = doc_.replaceVolume(std::make_shared<const image::ScanVolume>(std::move(repaired)), record); !st)
    return refused(st);
  setWindowModified(true);
  std::erase_if(info_.issues, [](const io::SliceIssue& i) { return i.kind == io::SliceIssueKind::Defective; });
  showLayers();
  showInfo(info_);
  statusBar()->showMessage(tr("Replaced %1 defective slice(s) by interpolation").arg(slices.size()), 4000);
}

void MainWindow::showLayers() {
  // A filter or a mended slice keeps the grid, and so the ROI and the crosshair the user set; a
  // crop or another scan starts them afresh.
  const bool sameGrid = doc_.volume() && shownGrid_ && doc_.volume()->geom.dims == shownGrid_->dims &&
                        doc_.volume()->geom.origin == shownGrid_->origin;
  stack_->setCurrentIndex(doc_.volume() ? 1 : 0);
  const Index3 cursor = viewState_->cursor();
  for (SliceView* view : views_) view->setVolume(doc_.volume());
  view3d_->setVolume(doc_.volume());
  if (const auto& v = doc_.volume())
    viewState_->setCursor(sameGrid ? cursor : Index3{v->geom.dims[0] / 2, v->geom.dims[1] / 2, v->geom.dims[2] / 2});
  shownGrid_ = doc_.volume() ? std::optional<Geometry>(doc_.volume()->geom) : std::nullopt;
  updateLabelColours();
  updateBrushOutline();
  snakeSettingsChanged();  // a snake session belongs to the grid it started on
  if (!sameGrid) setRoi(std::nullopt);
  else view3d_->setRoi(viewState_->roi());
  showWindowLevel();
  updateHistogram();
  schedulePreview();
}

void MainWindow::updateHistogram() {
  if (!doc_.volume()) return;
  const bool ofRoi = histogramScope_->currentIndex() == 1 && viewState_->roi();
  // Whole-volume histograms of large scans take ~0.1 s: computed off the GUI thread.
  auto volume = doc_.volume();
  const std::optional<image::Box> box = ofRoi ? viewState_->roi() : std::nullopt;
  histogram_->setHistogram({}, tr("Computing the histogram..."));
  // Only the newest request is shown: an older one finishing later (after an undo, say) is stale.
  const int generation = ++histogramGeneration_;
  auto* watcher = new QFutureWatcher<image::IntensityHistogram>(this);
  connect(watcher, &QFutureWatcher<image::IntensityHistogram>::finished, this, [this, watcher, ofRoi, generation] {
    if (generation == histogramGeneration_) histogram_->setHistogram(watcher->result(), ofRoi ? tr("ROI") : tr("Whole volume"));
    watcher->deleteLater();
  });
  watcher->setFuture(QtConcurrent::run([volume, box] { return image::intensityHistogram(*volume, 8, box ? &*box : nullptr); }));
}

void MainWindow::moveCursor(const Index3& voxel) { viewState_->setCursor(voxel); }

bool MainWindow::startJob(const QString& what, std::function<QString(TaskContext&)> work, std::function<void()> done,
                          std::function<void()> always, std::function<void()> prepare) {
  if (!doc_.volume()) {
    if (always) always();
    return false;
  }
  jobs_->enqueue(
      what, std::move(work),
      [this, what, done](const QString& error) {
        if (!error.isEmpty()) {
          statusBar()->showMessage(error, 8000);
          QMessageBox::warning(this, what, error);
          return;
        }
        done();
      },
      std::move(always), std::move(prepare));
  return true;
}

}  // namespace osteo::app
