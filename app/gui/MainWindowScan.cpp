// Opening a scan: a DICOM folder, a file, the bundled phantom or a dropped file, read off the GUI thread; its series chosen; its metadata shown.
#include "MainWindow.h"

#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QMessageBox>
#include <QStatusBar>
#include <QUndoStack>
#include <QMimeData>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QTableWidget>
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

void MainWindow::openDicomFolderDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open DICOM folder"));
  if (!dir.isEmpty()) openScan(dir);
}

void MainWindow::openScanFileDialog() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Open scan"), {},
                                                 tr("Scans (*.dcm *.nii *.nii.gz *.nrrd *.nhdr *.mha *.mhd *.hdr);;All files (*)"));
  if (!f.isEmpty()) openScan(f);
}

void MainWindow::openProjectDialog() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Open project (.osteo folder)"));
  if (dir.isEmpty()) return;
  if (auto st = openProject(dir); !st) QMessageBox::warning(this, tr("Cannot open project"), QString::fromStdString(st.error().message));
}

void MainWindow::setScan(io::Scan scan) {
  info_ = scan.info;
  scanGrid_ = scan.volume.geom;
  const nlohmann::json record =
      replaying_ ? nlohmann::json() : document::openRecord(info_.source, info_.seriesUid, scan.volume.geom);
  if (auto st = doc_.open(std::make_shared<const image::ScanVolume>(std::move(scan.volume)), record); !st)
    statusBar()->showMessage(tr("Crash recovery is off: ") + QString::fromStdString(st.error().message));
  undo_->clear();
  surfaces_.clear();  // meshes belong to the scan they were made from
  failedSurfaces_.clear();
  meshedWith_ = {};
  referenceAsRead_.reset();  // it was of the scan closed
  reference_.reset();
  labelPanel_->setDice({});
  meshPanel_->setStale(false);
  tets_.reset();
  tetMesh_.reset();
  quality_.reset();
  view3d_->scene().setMesh(nullptr, nullptr, {});
  view3d_->scene().setSurfaces({});
  showLayers();
  showInfo(info_);
  if (afterLoad_) {  // a project or a recovered session: replay its edits on the scan
    const document::ProjectState s = *afterLoad_;
    afterLoad_.reset();
    restoreProject(s);
  }
  updateTitle();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (e->mimeData()->hasUrls()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  const auto urls = e->mimeData()->urls();
  if (!urls.isEmpty() && urls.front().isLocalFile()) openScan(urls.front().toLocalFile());
}

std::optional<std::string> MainWindow::chooseSeries(const std::vector<io::DicomSeriesSummary>& list) {
  QStringList items;
  for (const auto& s : list)
    items << QString("%1 - %2 files - %3 %4").arg(QString::fromStdString(s.uid)).arg(s.files)
                 .arg(QString::fromStdString(s.modality), QString::fromStdString(s.description));
  bool ok = false;
  const QString picked = QInputDialog::getItem(this, tr("Choose a series"), tr("The folder holds several series:"),
                                               items, 0, false, &ok);
  if (!ok) return std::nullopt;
  return list[size_t(items.indexOf(picked))].uid;
}

void MainWindow::openPhantom() {
  io::Scan s = phantom::phantomScan();
  s.info.source = "phantom";
  setScan(std::move(s));
}

void MainWindow::openScan(const QString& path, const std::string& seriesUid) {
  if (loadingScan_) return;
  loadingScan_ = true;
  auto out = std::make_shared<ScanJobResult>();
  const std::string p = path.toStdString();
  const bool folder = QFileInfo(path).isDir();
  jobs_->enqueue(
      tr("Opening %1...").arg(QFileInfo(path).fileName()),
      [out, p, seriesUid, folder](TaskContext& ctx) -> QString {
        try {
          out->scan = io::readScan(p, seriesUid, ctx);
        } catch (...) {
          out->scan = ioError(p + ": " + currentExceptionMessage());
          return {};
        }
        if (!out->scan && folder && seriesUid.empty()) {  // several series? then the GUI asks which
          auto list = io::listDicomSeries(p);
          if (list && list->size() > 1) out->series = std::move(list).value();
        }
        return {};
      },
      [this, path, out](const QString&) {
        loadingScan_ = false;
        if (!out->series.empty()) {
          if (auto uid = chooseSeries(out->series)) openScan(path, *uid);
          return;
        }
        Result<io::Scan> r = std::move(out->scan);
        if (r)  // as segment and convert do: a series with a gap cannot be placed on a regular grid
          if (auto gaps = io::refuseGaps(r->info); !gaps) r = gaps.error();
        if (!r) {
          if (r.error().kind != ErrorKind::Cancelled)
            QMessageBox::warning(this, tr("Cannot open scan"), QString::fromStdString(r.error().message));
          return;
        }
        QSettings s;
        QStringList recent = s.value("recent").toStringList();
        recent.removeAll(path);
        recent.prepend(path);
        s.setValue("recent", recent.mid(0, 10));
        setScan(std::move(r).value());
      },
      [this] { loadingScan_ = false; });
}

void MainWindow::showInfo(const io::ScanInfo& i) {
  std::vector<std::pair<QString, QString>> rows{
      {"Format", QString::fromStdString(i.format)},
      {"Modality", QString::fromStdString(i.modality)},
      {"Manufacturer", QString::fromStdString(i.manufacturer)},
      {"Model", QString::fromStdString(i.model)},
      {"KVP", i.kvp ? QString::number(i.kvp) : QString()},
      {"Tube current (mA)", i.tubeCurrentMa ? QString::number(i.tubeCurrentMa) : QString()},
      {"Exposure (mAs)", i.exposureMas ? QString::number(i.exposureMas) : QString()},
      {"Scan options", QString::fromStdString(i.scanOptions)},
      {"Slice spacing (mm)", QString::number(i.sliceSpacingMm)},
      {"Slice thickness (mm)", QString::number(i.sliceThicknessMm)},
      {"Pixel spacing (mm)", QString("%1 x %2").arg(i.pixelSpacingMm[0]).arg(i.pixelSpacingMm[1])},
      {"Rows x columns x slices", QString("%1 x %2 x %3").arg(i.rows).arg(i.columns).arg(i.slices)},
      {"Bits stored", QString::number(i.bitsStored)},
      {"Memory (MB)", QString::number(double(i.memoryBytes) / 1048576.0, 'f', 1)}};
  for (const auto& issue : i.issues)
    rows.push_back({QString("Warning: ") + io::toString(issue.kind),
                    QString::fromStdString(issue.file + " " + issue.detail)});
  infoTable_->setRowCount(int(rows.size()));
  for (int r = 0; r < int(rows.size()); ++r) {
    infoTable_->setItem(r, 0, new QTableWidgetItem(rows[r].first));
    infoTable_->setItem(r, 1, new QTableWidgetItem(rows[r].second.isEmpty() ? tr("(not recorded)") : rows[r].second));
  }
}

}  // namespace osteo::app
