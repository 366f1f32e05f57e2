// The workstation's meshing: surfaces per label with a recipe, TetGen, the quality histogram and its
// selection, colouring, clipping planes, picking, standard views and export, each long step a job
// with progress and cancel. The computing is the core's (surface/, volmesh/, export/, pipeline/).
#include <QComboBox>
#include <QCoreApplication>
#include <QDockWidget>
#include <QFileInfo>
#include <QMessageBox>
#include <cctype>
#include <QProgressBar>
#include <QPushButton>
#include <QStatusBar>
#include <QTimer>
#include <QtConcurrent/QtConcurrentRun>

#include "ExportDialog.h"
#include "LabelPanel.h"
#include "MainWindow.h"
#include "MeshPanel.h"
#include "PanelScroll.h"
#include "QualityHistogramView.h"
#include "VolumeView3D.h"
#include "base/JsonText.h"
#include "export/Materials.h"
#include "base/ParamsJson.h"
#include "surface/Validation.h"

namespace osteo::app {

namespace {

const char* kMeasureNames[] = {"rho", "minimum dihedral (deg)", "radius-edge ratio", "volume"};

// The surface shown for a label in the chosen mode; side by side shifts the stages along x.
std::shared_ptr<const surface::Surface> shownSurface(const surface::SurfaceResult& r, SurfaceShown mode, int stage) {
  const surface::Surface& s = mode == SurfaceShown::Iso ? r.iso : mode == SurfaceShown::Smoothed ? r.smoothed
                              : mode == SurfaceShown::Final ? r.final
                              : stage == 0 ? r.iso : stage == 1 ? r.smoothed : r.final;
  return std::make_shared<const surface::Surface>(s);
}

}  // namespace

QString MainWindow::tetgenWorker() const {
  // The CLI beside this program (build tree and installed alike), or OSTEOMESH_CLI (the tests):
  // the TetGen worker, osteomesh-tetgen, is beside it.
  const QByteArray env = qgetenv("OSTEOMESH_CLI");
  if (!env.isEmpty()) return QString::fromLocal8Bit(env);
  const QString beside = QCoreApplication::applicationDirPath() + "/osteomesh-cli";
  return QFileInfo::exists(beside) ? beside : QString("osteomesh-cli");
}

void MainWindow::buildMeshDock() {
  meshPanel_ = new MeshPanel;
  auto* d = new QDockWidget(tr("Mesh"), this);
  d->setObjectName("mesh");
  auto* scroll = verticalScroller(meshPanel_);  // a tall panel: it scrolls rather than stretching the window
  d->setWidget(scroll);
  connect(meshPanel_, &MeshPanel::becameStale, this, [this, scroll] {
    statusBar()->showMessage(tr("The meshes no longer show the labels: Make surfaces again (Mesh panel)"), 6000);
    scroll->ensureWidgetVisible(meshPanel_->staleNotice());
  });
  addDockWidget(Qt::LeftDockWidgetArea, d);
  tabifyDockWidget(findChild<QDockWidget*>("labels"), d);
  findChild<QDockWidget*>("filters")->raise();
  connect(meshPanel_, &MeshPanel::runSurface, this, &MainWindow::makeSurfaces);
  connect(meshPanel_, &MeshPanel::runTets, this, &MainWindow::makeTets);
  connect(meshPanel_, &MeshPanel::exportRequested, this, [this] { exportMeshesInteractively(); });
  connect(meshPanel_, &MeshPanel::surfaceShownChanged, this, &MainWindow::showMeshSurfaces);
  connect(meshPanel_, &MeshPanel::colouringChanged, this, [this] {
    view3d_->scene().setColouring(meshPanel_->colouring());
    updateQualityHistogram(true);  // the selected elements stay selected
    view3d_->update();
    settingsTimer_->start();
  });
  connect(meshPanel_, &MeshPanel::planesChanged, this, [this] {
    view3d_->setClipPlanes(meshPanel_->planes(), meshPanel_->activePlane());
  });
  connect(view3d_, &widgets::VolumeView3D::clipPlanesChanged, this, [this](const std::vector<volmesh::Plane>& p) {
    meshPanel_->setPlanes(p);
  });
  connect(meshPanel_, &MeshPanel::viewFrom, this, [this](int d) { view3d_->viewFrom(widgets::VolumeView3D::Direction(d)); });
  connect(meshPanel_->histogram(), &widgets::QualityHistogramView::rangeSelected, this, &MainWindow::selectElementsByQuality);
  connect(meshPanel_->histogram(), &widgets::QualityHistogramView::selectionCleared, this, [this] {
    view3d_->scene().setSelection(std::nullopt);
    view3d_->update();
  });
  connect(view3d_, &widgets::VolumeView3D::elementPicked, this, &MainWindow::showPickedElement);
  connect(labelPanel_, &LabelPanel::tableChanged, this, [this] {
    meshPanel_->setLabels(doc_.settings().labels, labelPanel_->activeLabel());
    showMeshSurfaces();
  });
  connect(labelPanel_, &LabelPanel::activeChanged, this, [this] { meshPanel_->setLabels(doc_.settings().labels, labelPanel_->activeLabel()); });
  meshPanel_->setLabels(doc_.settings().labels, labelPanel_->activeLabel());
}

void MainWindow::makeSurfaces() {
  const std::vector<uint8_t> chosen = meshPanel_->checkedLabels();
  if (chosen.empty()) {
    statusBar()->showMessage(tr("Tick the labels to mesh first"), 4000);
    return;
  }
  for (uint8_t l : chosen)
    if (std::find(doc_.labels()->data.begin(), doc_.labels()->data.end(), l) == doc_.labels()->data.end()) {
      statusBar()->showMessage(tr("Label %1 has no voxels: segment it first").arg(l), 5000);
      return;
    }
  makeSurfacesWith(chosen, meshPanel_->surfaceParams(), meshPanel_->tetParams().sizeMm);  // the tet size: the remeshing target
}

void MainWindow::makeSurfacesWith(const std::vector<uint8_t>& chosen, const surface::SurfaceParams& params,
                                  double tetSize, std::function<void()> then) {
  auto labels = std::make_shared<const image::LabelVolume>(*doc_.labels());  // the job reads a snapshot
  auto out = std::make_shared<surface::LabelSurfaces>();
  auto error = std::make_shared<QString>();  // a recipe that failed: `out` holds how far it got
  settingsTimer_->start();
  startJob(
      tr("Making surfaces..."),
      [labels, params, tetSize, chosen, out, error](TaskContext& ctx) -> QString {
        // One body per label, kept apart where they touch (core: runSurfaceRecipes).
        surface::SurfaceParams p = params;
        p.labels.assign(chosen.begin(), chosen.end());
        auto r = surface::runSurfaceRecipes(*labels, p, ctx, tetSize, nullptr, out.get());
        if (r) *out = std::move(r).value();
        else if (out->empty()) return QString::fromStdString(r.error().message);  // nothing to show
        else *error = QString::fromStdString(r.error().message);
        return {};
      },
      [this, out, error, params, tetSize, chosen, then] {
        if (!error->isEmpty()) {
          showFailedSurfaces(std::move(*out), *error);
          return;
        }
        surface::SurfaceParams made = params;
        made.labels.assign(chosen.begin(), chosen.end());
        if (made.remesh.edgeMm == 0) made.remesh.edgeMm = tetSize;  // what 0 stood for when it was made
        meshedWith_ = {made, std::nullopt};
        doc_.meshes().madeFrom(chosen);
        meshPanel_->setStale(false);
        settingsTimer_->start();
        surfaces_ = std::move(*out);
        failedSurfaces_.clear();
        dropTets();
        meshPanel_->showSurfaceStages(surfaces_, doc_.settings().labels);
        showMeshSurfaces();
        view3d_->viewFrom(widgets::VolumeView3D::Direction::Anterior);
        statusBar()->showMessage(tr("Surfaces made"), 4000);
        if (then) then();
      });
}

void MainWindow::dropTets() {
  tets_.reset();
  tetMesh_.reset();
  quality_.reset();
  pickedElement_ = -1;
  view3d_->scene().setMesh(nullptr, nullptr, {});
  meshPanel_->clearTets();
  updateQualityHistogram();
}

void MainWindow::showFailedSurfaces(surface::LabelSurfaces failed, const QString& error) {
  // The meshes shown before were made with other settings: what failed replaces them, and the
  // tetrahedra wait for surfaces that passed.
  surfaces_.clear();
  failedSurfaces_ = std::move(failed);
  dropTets();
  meshPanel_->showSurfaceStages(failedSurfaces_, doc_.settings().labels);
  showMeshSurfaces();
  view3d_->viewFrom(widgets::VolumeView3D::Direction::Anterior);
  const QString message = tr("%1. The surface it failed on is shown with its offending triangles in red.").arg(error);
  statusBar()->showMessage(message, 8000);
  QMessageBox::warning(this, tr("Making surfaces..."), message);
}

void MainWindow::remakeMeshes(const document::Meshed& meshed) {
  if (!meshed.surface) return;
  const surface::SurfaceParams& surface = *meshed.surface;
  std::vector<uint8_t> chosen;
  for (int l : surface.labels.empty() ? std::vector<int>{surface.label} : surface.labels)
    if (l >= 1 && l <= 255 && std::find(doc_.labels()->data.begin(), doc_.labels()->data.end(), uint8_t(l)) != doc_.labels()->data.end())
      chosen.push_back(uint8_t(l));
  if (chosen.empty()) return;
  // The remeshing target was resolved when they were made: the tet size passed here is not used.
  makeSurfacesWith(chosen, surface, surface.remesh.edgeMm, [this, tets = meshed.tetgen] {
    if (tets) makeTetsWith(*tets);
  });
}

void MainWindow::showMeshSurfaces() {
  std::vector<widgets::LabelSurface> shown;
  const SurfaceShown mode = meshPanel_->surfaceShown();
  const bool sideBySide = mode == SurfaceShown::SideBySide;
  for (const auto& [label, r] : surfaces_.empty() ? failedSurfaces_ : surfaces_) {
    const auto l = doc_.settings().labels.find(label);
    for (int stage = 0; stage < (sideBySide ? 3 : 1); ++stage) {
      auto s = shownSurface(r, mode, stage);
      if (sideBySide && stage > 0) {  // side by side: each stage shifted by 1.2 widths along x
        double lo = 1e300, hi = -1e300;
        for (const Vec3& p : r.iso.points) {
          lo = std::min(lo, p[0]);
          hi = std::max(hi, p[0]);
        }
        auto shifted = std::make_shared<surface::Surface>(*s);
        for (Vec3& p : shifted->points) p[0] += 1.2 * (hi - lo) * stage;
        s = shifted;
      }
      const bool final = mode == SurfaceShown::Final || (sideBySide && stage == 2);
      shown.push_back({uint8_t(label), s, l ? l->color : std::array<uint8_t, 3>{230, 230, 230}, l ? l->opacity : 1.0,
                       l ? l->visible : true, final ? r.offending : std::vector<int32_t>{}});
    }
  }
  view3d_->scene().setSurfaces(shown);
  view3d_->setSlicesVisible(shown.empty() && !tetMesh_);
  view3d_->update();
}

void MainWindow::makeTets() {
  if (surfaces_.empty()) {
    statusBar()->showMessage(tr("Make the surfaces first"), 4000);
    return;
  }
  makeTetsWith(meshPanel_->tetParams());
}

void MainWindow::makeTetsWith(const volmesh::TetParams& params) {
  auto surfaces = std::make_shared<const surface::LabelSurfaces>(surfaces_);
  auto merged = std::make_shared<pipeline::TetResult>();
  const std::string worker = tetgenWorker().toStdString();
  settingsTimer_->start();
  startJob(
      tr("Meshing with TetGen..."),
      [surfaces, params, merged, worker](TaskContext& ctx) -> QString {
        nlohmann::json report;
        auto t = pipeline::meshBodies(*surfaces, params, worker, ctx, report);
        if (!t) return QString::fromStdString(t.error().message);
        *merged = std::move(t).value();
        return {};
      },
      [this, merged, params] {
        meshedWith_.tetgen = params;
        settingsTimer_->start();
        tets_ = merged;
        tetMesh_ = std::shared_ptr<const volmesh::TetMesh>(merged, &merged->mesh);
        quality_ = std::shared_ptr<const std::vector<volmesh::ElementQuality>>(merged, &merged->quality);
        std::array<std::array<uint8_t, 3>, 256> colours{};
        for (auto& c : colours) c = {200, 200, 200};
        for (const auto& l : doc_.settings().labels.labels) colours[l.value] = l.color;
        view3d_->scene().setMesh(tetMesh_, quality_, colours);
        view3d_->scene().setColouring(meshPanel_->colouring());
        const auto b = view3d_->scene().meshBounds();
        meshPanel_->setDefaultPlane({0, 0, 1, -(b[4] + b[5]) / 2});
        view3d_->setClipPlanes(meshPanel_->planes(), meshPanel_->activePlane());
        meshPanel_->showTetSummary(merged->summary, merged->improvement, merged->retried);
        // The FE-ready bounds (and the user's own dihedral bound, if stricter) not met: a warning
        // with the count of offending elements, not a figure to be noticed in a sentence.
        const double bound = std::max(volmesh::kFeReadyDihedral, meshPanel_->tetParams().minDihedral);
        int64_t offending = 0;
        for (const auto& q : *quality_) offending += q.minDihedralDeg < bound || q.rho < volmesh::kFeReadyRho || q.volume <= 0;
        meshPanel_->showQualityWarning(offending, bound);
        updateQualityHistogram();
        showMeshSurfaces();
        view3d_->scene().setSurfaces({});  // the mesh replaces the surfaces in the view
        view3d_->viewFrom(widgets::VolumeView3D::Direction::Anterior);
        statusBar()->showMessage(tr("%1 tetrahedra").arg(merged->summary.elements), 4000);
      });
}

void MainWindow::updateQualityHistogram(bool keepSelection) {
  if (!quality_) return meshPanel_->histogram()->setHistogram({}, {});
  const auto m = meshPanel_->histogramMeasure();
  const double hi = m == volmesh::QualityMeasure::Rho ? 1 : m == volmesh::QualityMeasure::MinDihedral ? 75 : 3;
  const double lo = m == volmesh::QualityMeasure::RadiusEdge ? 0.5 : 0;
  volmesh::Histogram before;  // the summary keeps these two measures' bins from before the sliver removal
  if (tets_ && m == volmesh::QualityMeasure::Rho) before = tets_->improvement.before.rhoHistogram;
  if (tets_ && m == volmesh::QualityMeasure::MinDihedral) before = tets_->improvement.before.dihedralHistogram;
  meshPanel_->histogram()->setHistogram(volmesh::histogram(*quality_, m, 20, lo, hi), kMeasureNames[int(m)], before);
  if (!keepSelection) view3d_->scene().setSelection(std::nullopt);
}

void MainWindow::selectElementsByQuality(double lo, double hi) {
  if (!quality_) return;
  auto sel = volmesh::selectByQuality(*quality_, meshPanel_->histogramMeasure(), lo, hi);
  statusBar()->showMessage(tr("%1 elements with %2 in [%3, %4]").arg(sel.size()).arg(kMeasureNames[int(meshPanel_->histogramMeasure())])
                               .arg(lo, 0, 'g', 3).arg(hi, 0, 'g', 3), 5000);
  view3d_->scene().setSelection(std::move(sel));
  view3d_->update();
}

void MainWindow::showPickedElement(int32_t e) {
  if (!tetMesh_ || e < 0 || e >= int32_t(tetMesh_->tets.size())) {
    meshPanel_->showPicked(tr("No element under the pointer"));
    return;
  }
  const auto& q = (*quality_)[size_t(e)];
  const int region = tetMesh_->region.empty() ? 0 : tetMesh_->region[size_t(e)];
  const auto l = doc_.settings().labels.find(uint8_t(region));
  // The material the deck would give it, with the export settings.
  QString material;
  auto mats = exporter::assignMaterials(*tetMesh_, exportParams_.materials, doc_.volume().get());
  if (mats) material = tr("E = %1 MPa").arg(mats->youngMpa[size_t(mats->material[size_t(e)])], 0, 'f', 0);
  else material = QString::fromStdString(mats.error().message);
  meshPanel_->showPicked(tr("Element %1 (%2): rho %3, minimum dihedral %4 deg, radius-edge %5; %6")
                             .arg(e + 1).arg(l ? QString::fromStdString(l->name) : QString::number(region))
                             .arg(q.rho, 0, 'f', 3).arg(q.minDihedralDeg, 0, 'f', 1).arg(q.radiusEdge, 0, 'f', 2).arg(material));
  pickedElement_ = e;
}

void MainWindow::exportMeshesInteractively() {
  if (doc_.meshes().stale() &&
      QMessageBox::question(this, tr("Export stale meshes?"),
                            tr("The labels changed since these meshes were made: the files would not show the label "
                               "map as it is now. Export them anyway?")) != QMessageBox::Yes)
    return;
  if (surfaces_.empty()) {
    statusBar()->showMessage(tr("Make the surfaces (and the tetrahedra for volume formats) first"), 4000);
    return;
  }
  // Until the user names the files, they are named after the bones meshed ("tibia", "femur-patella").
  pipeline::ExportParams proposed = exportParams_;
  if (proposed.name == pipeline::ExportParams{}.name) {
    std::string name;
    for (const auto& [label, result] : surfaces_) {
      const auto l = doc_.settings().labels.find(uint8_t(label));
      std::string part = l && !l->name.empty() ? l->name : "label" + std::to_string(label);
      for (char& c : part)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
      name += (name.empty() ? "" : "-") + part;
    }
    if (!name.empty()) proposed.name = name;
  }
  ExportDialog dialog(proposed, this);
  if (dialog.exec() != QDialog::Accepted) return;
  exportParams_ = dialog.params();
  settingsTimer_->start();
  exportMeshesTo(exportParams_);
}

bool MainWindow::exportMeshesTo(const pipeline::ExportParams& params) {
  auto surfaces = std::make_shared<const surface::LabelSurfaces>(surfaces_);
  auto tets = tets_;
  auto volume = doc_.volume();
  const segmentation::LabelTable table = doc_.settings().labels;
  exporter::Provenance prov;
  // The recipe that remakes these meshes from the scan; a session without a snake result has none,
  // and its settings stand in.
  const auto recipe = sessionRecipe();
  prov.recipeJson = recipe ? jsonText(pipeline::recipeToJson(recipe->recipe)) : jsonText(document::settingsToJson(currentSettings()));
  auto written = std::make_shared<nlohmann::json>();
  return startJob(
      tr("Exporting..."),
      [surfaces, tets, volume, table, params, prov, written](TaskContext&) -> QString {
        // Volume formats once for all labels; surface formats once per label (NAME_label.stl when several),
        // all committed together.
        FileSet staged;
        const auto surfaceFormat = [](const std::string& f) {
          const auto* format = exporter::findExportFormat(f);
          return format && !format->volume;
        };
        pipeline::ExportParams volumeOnly = params;
        std::erase_if(volumeOnly.formats, surfaceFormat);
        if (!volumeOnly.formats.empty()) {
          auto r = pipeline::exportMeshes(surfaces->front().second.final, tets.get(), table, volume.get(), volumeOnly, prov, staged);
          if (!r) return QString::fromStdString(r.error().message);
          (*written)["volume"] = *r;
        }
        for (const auto& [label, s] : *surfaces) {
          pipeline::ExportParams p = params;
          std::erase_if(p.formats, [&](const std::string& f) { return !surfaceFormat(f); });
          if (p.formats.empty()) break;
          if (surfaces->size() > 1) p.name += "_" + std::to_string(label);
          auto r = pipeline::exportMeshes(s.final, nullptr, table, nullptr, p, prov, staged);
          if (!r) return QString::fromStdString(r.error().message);
          (*written)[std::to_string(label)] = *r;
        }
        if (auto c = staged.commit(); !c) return QString::fromStdString(c.error().message);
        return {};
      },
      [this, params] {
        lastExport_ = params;
        statusBar()->showMessage(tr("Exported to %1").arg(QString::fromStdString(params.directory)), 6000);
      });
}

}  // namespace osteo::app
