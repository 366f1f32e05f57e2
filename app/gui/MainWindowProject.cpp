// The workstation's document on disk: projects, the journal, recovery and autosave, replaying a project on its scan (off the GUI thread), and the session as a recipe.
#include "MainWindow.h"

#include <QCloseEvent>
#include <QDockWidget>
#include <QFileDialog>
#include <QFileInfo>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QStatusBar>
#include <atomic>

#include "EditCommands.h"
#include "FilterPanel.h"
#include "Guarded.h"
#include "HelpDialogs.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SliceView.h"
#include "SnakePanel.h"
#include "VolumeView3D.h"
#include "WelcomePage.h"
#include "base/Parallel.h"
#include "base/ParamsJson.h"
#include "image/Histogram.h"
#include "io/SliceCheck.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/Presets.h"
#include "pipeline/Recipe.h"

namespace osteo::app {

using widgets::SliceView;

void MainWindow::restoreProject(const document::ProjectState& s) {
  replaying_ = true;
  if (s.replaceDefective) replaceDefectiveSlices();
  replaying_ = false;
  // The filters are recomputed off the GUI thread first; the document then replays every edit and
  // the undone ones, so the undo stack is as it was (the rest is quick).
  auto results = std::make_shared<document::FilterResults>();
  auto scan = doc_.volume();
  const std::vector<nlohmann::json> all = document::replayedRecords(s, true);
  setInputEnabled(false);
  startJob(
      tr("Replaying the project..."),
      [scan, all, results](TaskContext& ctx) -> QString {
        *results = document::replayFilters(scan, all, ctx);
        return {};  // an edit that does not apply is told when the edits are applied, after those before it
      },
      [this, s, results] {
        replaying_ = true;
        if (auto st = doc_.replay(s, *results, true); !st)
          QMessageBox::warning(this, tr("Cannot replay an edit"), QString::fromStdString(st.error().message));
        mirrorHistory();
        setRoi(s.roi);
        setWindowLevel(s.window, s.level);
        const document::Settings settings = restoreSettings(s.settings);
        replaying_ = false;
        setWindowModified(!afterLoadIsSaved_);  // a recovered session still has to be saved
        updateTitle();
        remakeMeshes(settings.meshed);
      },
      [this] { setInputEnabled(true); });
}

void MainWindow::mirrorHistory() {
  mirroring_ = true;
  undo_->clear();
  const auto& done = doc_.done();
  const auto& undone = doc_.undone();
  for (const auto& e : done) undo_->push(new DocumentCommand(this, QString::fromStdString(e->what())));
  for (auto e = undone.rbegin(); e != undone.rend(); ++e) undo_->push(new DocumentCommand(this, QString::fromStdString((*e)->what())));
  for (size_t i = 0; i < undone.size(); ++i) undo_->undo();
  mirroring_ = false;
}

bool MainWindow::perform(std::unique_ptr<document::Edit> edit) {
  const QString what = QString::fromStdString(edit->what());
  return performed(doc_.perform(std::move(edit)), what);
}

bool MainWindow::performed(const Status& st, const QString& what) {
  if (!st) {
    refused(st);
    return false;
  }
  setWindowModified(true);
  undo_->push(new DocumentCommand(this, what));
  return true;
}

void MainWindow::undoEdit() {
  if (auto st = doc_.undo(); !st) return refused(st);
  setWindowModified(true);
}

void MainWindow::redoEdit() {
  if (auto st = doc_.redo(); !st) return refused(st);
  setWindowModified(true);
}

void MainWindow::refused(const Status& s) {
  statusBar()->showMessage(tr("Not done: ") + QString::fromStdString(s.error().message), 10000);
}

void MainWindow::documentChanged(const document::Change& c) {
  if (c.layersReplaced) showLayers();
  else labelsEdited();
  if (c.meshesBecameStale) meshPanel_->setStale(true);
  if (referenceAsRead_) updateReferenceDice();
}

void MainWindow::setInputEnabled(bool enabled) {
  // While a project replays, an edit made by hand would land among the replayed ones.
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->setEnabled(enabled);
  centralWidget()->setEnabled(enabled);
  menuBar()->setEnabled(enabled);
}

void MainWindow::journal(const nlohmann::json& record) {
  if (auto st = doc_.note(record); !st) return refused(st);
  setWindowModified(true);
}

void MainWindow::updateTitle() {
  const QString doc = projectPath_.isEmpty() ? QString::fromStdString(doc_.state().scan) : QFileInfo(projectPath_).fileName();
  setWindowTitle("OsteoMesh - " + doc + "[*]");
}

void MainWindow::rememberProject(const QString& folder) {
  QSettings s;
  QStringList recent = s.value("recentProjects").toStringList();
  recent.removeAll(folder);
  recent.prepend(folder);
  s.setValue("recentProjects", recent.mid(0, 10));
  welcome_->refreshRecent();
}

Status MainWindow::saveProjectAs(const QString& folder) {
  journalSettings();  // settings changed within the settle delay are saved too
  if (auto st = document::saveProject(doc_.state(), folder.toStdString()); !st) return st;
  projectPath_ = folder;
  rememberProject(folder);
  // The journal restarts from the saved state: recovery replays only what came after the save.
  if (auto st = doc_.restartJournal(); !st) refused(st);
  setWindowModified(false);
  updateTitle();
  return ok();
}

Result<document::SessionRecipe> MainWindow::sessionRecipe() const {
  auto r = document::recipeFromProject(doc_.state(), scanGrid_);
  if (!r) return r.error();
  // As the shown meshes were made, else as the panels say.
  const document::Settings settings = currentSettings();
  r->recipe.stages.push_back(settings.surfaceToMake());
  r->recipe.stages.push_back(settings.tetgenToMake());
  r->recipe.stages.push_back(exportParams_);
  return r;
}

Status MainWindow::saveRecipe(const QString& path) {
  journalSettings();
  auto r = sessionRecipe();
  if (!r) return r.error();
  if (auto st = pipeline::saveRecipe(r->recipe, path.toStdString()); !st) return st;
  statusBar()->showMessage(r->handEdits ? tr("Recipe saved; %1 hand edit(s) of the labels are not part of it").arg(r->handEdits)
                                        : tr("Recipe saved"),
                           6000);
  return ok();
}

Status MainWindow::openProject(const QString& folder) {
  auto p = document::loadProject(folder.toStdString());
  if (!p) return p.error();
  projectPath_ = folder;
  rememberProject(folder);
  restoreState(*p, true);
  return ok();
}

std::optional<MainWindow::Recovery> MainWindow::pendingRecovery() const {
  auto r = document::recover(doc_.journal());
  if (!r) return std::nullopt;
  return Recovery{std::move(r->state), QString::fromStdString(r->warning)};
}

void MainWindow::restoreState(const document::ProjectState& s, bool saved) {
  afterLoad_ = s;
  afterLoadIsSaved_ = saved;
  replaying_ = true;
  if (s.scan == "phantom") {
    openPhantom();
  } else {
    replaying_ = false;  // the load is asynchronous; setScan replays afterLoad_ when it arrives
    openScan(QString::fromStdString(s.scan), s.seriesUid);
    return;
  }
  replaying_ = false;
}

bool MainWindow::offerRecovery() {
  auto pending = pendingRecovery();
  if (!pending) return false;
  const document::ProjectState& s = pending->state;
  const auto answer = QMessageBox::question(
      this, tr("Recover the last session?"),
      tr("OsteoMesh did not close normally. Recover the last session (%1, %2 edit(s))?%3")
          .arg(QString::fromStdString(s.scan)).arg(s.edits.size())
          .arg(pending->warning.isEmpty() ? QString() : "\n\n" + pending->warning),
      QMessageBox::Yes | QMessageBox::No, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) {
    restoreState(s);
    return true;
  }
  if (auto st = doc_.clearJournal(); !st) refused(st);
  return false;
}

void MainWindow::autosave() {
  if (!isWindowModified() || doc_.state().scan.empty()) return;
  // Compact the journal to one state record, atomically: recovery stays quick however long the session.
  if (auto st = doc_.restartJournal(); !st) refused(st);
}

bool MainWindow::saveInteractively() {
  QString dir = projectPath_;
  if (dir.isEmpty()) dir = QFileDialog::getSaveFileName(this, tr("Save project"), "untitled.osteo");
  if (dir.isEmpty()) return false;
  if (!dir.endsWith(".osteo")) dir += ".osteo";
  if (auto st = saveProjectAs(dir); !st) {
    QMessageBox::warning(this, tr("Cannot save"), QString::fromStdString(st.error().message));
    return false;
  }
  return true;
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (isWindowModified()) {
    const auto answer = QMessageBox::question(this, tr("Unsaved changes"), tr("Save the project before closing?"),
                                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
    if (answer == QMessageBox::Cancel) {
      e->ignore();
      return;
    }
    if (answer == QMessageBox::Save && !saveInteractively()) {
      e->ignore();
      return;
    }
  }
  // A clean end: nothing to recover (a journal that cannot be removed is offered once more, harmlessly).
  static_cast<void>(doc_.clearJournal());
  e->accept();
}

}  // namespace osteo::app
