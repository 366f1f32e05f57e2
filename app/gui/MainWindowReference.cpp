// Reference labels (File > Load reference labels): an expert's label map of the same scan, cropped as
// the document was; the Dice of every label against it is shown in the label panel and computed
// again, off the GUI thread, after each edit.
#include "MainWindow.h"

#include <QFileDialog>
#include <QFutureWatcher>
#include <QMessageBox>
#include <QStatusBar>
#include <QtConcurrent/QtConcurrentRun>

#include "LabelPanel.h"
#include "image/Crop.h"
#include "io/LabelMapFile.h"
#include "pipeline/SegmentPipeline.h"

namespace osteo::app {

void MainWindow::loadReferenceLabelsDialog() {
  const QString path =
      QFileDialog::getOpenFileName(this, tr("Load reference labels"), {}, tr("Label maps (*.nii.gz *.nii *.nrrd *.mha);;All files (*)"));
  if (!path.isEmpty()) loadReferenceLabels(path);
}

bool MainWindow::loadReferenceLabels(const QString& path) {
  auto read = std::make_shared<Result<io::LabelMap>>(badInput(""));
  const std::string file = path.toStdString();
  return startJob(
      tr("Reading the reference labels..."),
      [read, file](TaskContext&) -> QString {
        *read = io::readLabelMap(file);
        return *read ? QString() : QString::fromStdString(read->error().message);
      },
      [this, read, path] {
        auto asRead = std::make_shared<const image::LabelVolume>(std::move((*read)->labels));
        auto fitted = referenceOnTheDocumentsGrid(*asRead);
        if (!fitted) {
          QMessageBox::warning(this, tr("Cannot use the reference labels"), QString::fromStdString(fitted.error().message));
          return;
        }
        referenceAsRead_ = std::move(asRead);
        reference_ = std::make_shared<const image::LabelVolume>(std::move(fitted).value());
        statusBar()->showMessage(tr("Reference labels: %1").arg(path), 5000);
        updateReferenceDice();
      });
}

Result<image::LabelVolume> MainWindow::referenceOnTheDocumentsGrid(image::LabelVolume ref) const {
  const Index3 want = doc_.labels()->geom.dims;
  if (ref.geom.dims != want) {
    // On the scan's grid as read: cropped as the document's crops did.
    if (ref.geom.dims != scanGrid_.dims)
      return badInput("the reference labels are " + std::to_string(ref.geom.dims[0]) + " x " + std::to_string(ref.geom.dims[1]) +
                      " x " + std::to_string(ref.geom.dims[2]) + " voxels, the scan " + std::to_string(scanGrid_.dims[0]) +
                      " x " + std::to_string(scanGrid_.dims[1]) + " x " + std::to_string(scanGrid_.dims[2]));
    for (const auto& e : doc_.state().edits)
      if (e.value("op", "") == "crop") {
        auto box = document::boxInGrid(e.at("box"), ref.geom);
        if (!box) return box.error();
        ref = image::crop(ref, *box);
      }
  }
  ref.geom = doc_.labels()->geom;  // the same voxels: the document's position in space
  return ref;
}

void MainWindow::updateReferenceDice() {
  if (referenceAsRead_ && doc_.labels() && (!reference_ || reference_->geom.dims != doc_.labels()->geom.dims)) {
    auto fitted = referenceOnTheDocumentsGrid(*referenceAsRead_);  // a crop, or its undo
    reference_ = fitted ? std::make_shared<const image::LabelVolume>(std::move(fitted).value()) : nullptr;
  }
  if (!reference_) {
    labelPanel_->setDice({});
    return;
  }
  // A snapshot: the label map changes on the GUI thread while the overlap is counted.
  auto labels = std::make_shared<const image::LabelVolume>(*doc_.labels());
  auto reference = reference_;
  const int generation = ++diceGeneration_;
  auto* watcher = new QFutureWatcher<std::map<uint8_t, double>>(this);
  connect(watcher, &QFutureWatcher<std::map<uint8_t, double>>::finished, this, [this, watcher, generation] {
    if (generation == diceGeneration_) labelPanel_->setDice(watcher->result());
    watcher->deleteLater();
  });
  watcher->setFuture(QtConcurrent::run([labels, reference] {
    std::map<uint8_t, double> dice;
    if (auto all = pipeline::dicePerLabel(*labels, *reference))
      for (const auto& o : *all)
        if (o.voxelsB > 0) dice[o.label] = o.dice();  // the labels the reference holds
    return dice;
  }));
}

}  // namespace osteo::app
