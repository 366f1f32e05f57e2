#include "MeshPanel.h"

#include <array>

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "ParamForm.h"
#include "QualityHistogramView.h"

namespace osteo::app {

namespace {
QPushButton* makeButton(const char* name, const QString& text, const QString& tip) {
  auto* b = new QPushButton(text);
  b->setObjectName(name);
  b->setToolTip(tip);
  return b;
}
QString planeText(const volmesh::Plane& p) {
  return QString("%1 x %2 y %3 z %4 >= 0").arg(p.a, 0, 'g', 3).arg(p.b, 0, 'g', 3).arg(p.c, 0, 'g', 3).arg(p.d, 0, 'f', 1);
}
}  // namespace

MeshPanel::MeshPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);

  auto* surfaceBox = new QGroupBox(tr("Surface"));
  auto* sl = new QVBoxLayout(surfaceBox);
  labels_ = new QListWidget;
  labels_->setObjectName("mesh-labels");
  labels_->setMaximumHeight(70);
  labels_->setToolTip(tr("The labels to mesh, each into its own surface and region"));
  sl->addWidget(labels_);
  connect(labels_, &QListWidget::itemChanged, this, [this] { userTicked_ = true; });
  recipe_ = new QComboBox;
  recipe_->setObjectName("surface-recipe");
  recipe_->addItems({tr("SMOOTH (visualisation)"), tr("SDS: smooth, decimate, smooth"), tr("SQCS: smooth, cluster, smooth")});
  recipe_->setCurrentIndex(1);
  recipe_->setToolTip(tr("A recipe of reference Table 7.1 with its defaults (Tables 9.6, 9.7); then edit any parameter"));
  sl->addWidget(recipe_);
  surfaceForm_ = new ParamForm;
  sl->addWidget(surfaceForm_);
  connect(recipe_, &QComboBox::activated, this, [this](int i) {
    surface::SurfaceParams p;
    p.recipe = surface::SurfaceRecipeKind(i);
    setSurfaceParams(p);
  });
  auto* surfaceButton = makeButton("run-surface", tr("Make surfaces"), tr("Run the recipe on each chosen label (a job)"));
  sl->addWidget(surfaceButton);
  stale_ = new QLabel(tr("Stale: the labels changed since these meshes were made. Make surfaces again."));
  stale_->setObjectName("mesh-stale");
  stale_->setWordWrap(true);
  stale_->setStyleSheet("color: #d04020; font-weight: bold");
  stale_->setToolTip(tr("The meshes shown and exported are those of the label map before the latest edits"));
  stale_->hide();
  sl->addWidget(stale_);
  stages_ = new QTableWidget(0, 6);
  stages_->setObjectName("surface-stages");
  stages_->setHorizontalHeaderLabels({tr("Label"), tr("Stage"), tr("Elements"), tr("Nodes"), tr("MB"), tr("s")});
  stages_->verticalHeader()->hide();
  stages_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  stages_->setMaximumHeight(150);
  stages_->setToolTip(tr("Elements, nodes and memory per stage (reference Table 9.8: 12 bytes a node, 16 a triangle)"));
  sl->addWidget(stages_);
  shown_ = new QComboBox;
  shown_->setObjectName("surface-shown");
  shown_->addItems({tr("Show: iso-surface"), tr("Show: smoothed"), tr("Show: final"), tr("Show: side by side")});
  shown_->setCurrentIndex(2);
  shown_->setToolTip(tr("Which stage's surface the 3D view shows, or the three side by side"));
  connect(shown_, &QComboBox::currentIndexChanged, this, [this] { emit surfaceShownChanged(); });
  sl->addWidget(shown_);
  report_ = new QPlainTextEdit;
  report_->setObjectName("surface-report");
  report_->setReadOnly(true);
  report_->setMaximumHeight(90);
  report_->setToolTip(tr("Validation (closed, manifold, oriented, self-intersections) and what the repair did"));
  sl->addWidget(report_);
  layout->addWidget(surfaceBox);

  auto* tetBox = new QGroupBox(tr("Volume mesh (TetGen)"));
  auto* tl = new QVBoxLayout(tetBox);
  tetForm_ = new ParamForm;
  tetForm_->edit(volmesh::TetParams{});
  tl->addWidget(tetForm_);
  auto* tetButton = makeButton("run-tets", tr("Make tetrahedra"), tr("Constrained Delaunay meshing of the final surfaces (a job; Cancel kills TetGen)"));
  tl->addWidget(tetButton);
  summary_ = new QLabel;
  summary_->setObjectName("tet-summary");
  summary_->setWordWrap(true);
  tl->addWidget(summary_);
  qualityWarning_ = new QLabel;
  qualityWarning_->setObjectName("quality-warning");
  qualityWarning_->setWordWrap(true);
  qualityWarning_->setStyleSheet("QLabel { color: white; background: #b00020; padding: 4px; font-weight: bold; }");
  qualityWarning_->hide();
  tl->addWidget(qualityWarning_);
  colourBy_ = new QComboBox;
  colourBy_->setObjectName("colour-by");
  colourBy_->addItems({tr("Colour by region"), tr("Colour by rho (min/max edge)"), tr("Colour by minimum dihedral"),
                       tr("Colour by radius-edge ratio")});
  colourBy_->setToolTip(tr("Red is poor, green good: rho 0..1, dihedral 0..70.5 degrees, radius-edge 3..0.612"));
  connect(colourBy_, &QComboBox::currentIndexChanged, this, [this] { emit colouringChanged(); });
  tl->addWidget(colourBy_);
  histogram_ = new widgets::QualityHistogramView;
  histogram_->setObjectName("quality-histogram");
  tl->addWidget(histogram_);

  auto* planes = new QGridLayout;
  planeList_ = new QListWidget;
  planeList_->setObjectName("clip-planes");
  planeList_->setMaximumHeight(60);
  planeList_->setToolTip(tr("Clipping planes: elements with Ax + By + Cz + D >= 0 for every plane are kept, whole. "
                            "Ctrl + drag in the 3D view moves the selected plane"));
  planes->addWidget(planeList_, 0, 0, 1, 4);
  static const char* kNames[4] = {"A", "B", "C", "D"};
  for (int i = 0; i < 4; ++i) {
    abcd_[i] = new QDoubleSpinBox;
    abcd_[i]->setObjectName(QString("plane-%1").arg(kNames[i]));
    abcd_[i]->setRange(i < 3 ? -1 : -1e5, i < 3 ? 1 : 1e5);
    abcd_[i]->setDecimals(i < 3 ? 3 : 1);
    abcd_[i]->setSingleStep(i < 3 ? 0.1 : 1);
    abcd_[i]->setPrefix(QString(kNames[i]) + " ");
    abcd_[i]->setToolTip(tr("Plane Ax + By + Cz + D = 0 in mm; the side kept is where it is >= 0"));
    planes->addWidget(abcd_[i], 1, i);
    connect(abcd_[i], &QDoubleSpinBox::valueChanged, this, [this, i](double v) {
      const int row = planeList_->currentRow();
      if (row < 0) return;
      double* f[4] = {&planes_[size_t(row)].a, &planes_[size_t(row)].b, &planes_[size_t(row)].c, &planes_[size_t(row)].d};
      *f[i] = v;
      planeList_->item(row)->setText(planeText(planes_[size_t(row)]));
      emit planesChanged();
    });
  }
  auto* addPlane = makeButton("add-plane", tr("Add plane"), tr("A plane through the mesh's centre, normal along z"));
  auto* removePlane = makeButton("remove-plane", tr("Remove"), tr("Remove the selected plane"));
  planes->addWidget(addPlane, 2, 0, 1, 2);
  planes->addWidget(removePlane, 2, 2, 1, 2);
  tl->addLayout(planes);
  connect(planeList_, &QListWidget::currentRowChanged, this, &MeshPanel::showPlane);
  connect(addPlane, &QPushButton::clicked, this, [this] {
    planes_.push_back(defaultPlane_);
    refreshPlanes(int(planes_.size()) - 1);
    emit planesChanged();
  });
  connect(removePlane, &QPushButton::clicked, this, [this] {
    const int row = planeList_->currentRow();
    if (row < 0) return;
    planes_.erase(planes_.begin() + row);
    refreshPlanes(std::min(row, int(planes_.size()) - 1));
    emit planesChanged();
  });
  picked_ = new QLabel;
  picked_->setObjectName("picked");
  picked_->setWordWrap(true);
  tl->addWidget(picked_);
  auto* views = new QHBoxLayout;
  const char* kViews[3] = {"Anterior", "Lateral", "Superior"};
  for (int i = 0; i < 3; ++i) {
    auto* b = makeButton(QString("view-%1").arg(kViews[i]).toLower().toUtf8().constData(), tr(kViews[i]),
                         tr("Reset the 3D camera to the %1 view").arg(QString(kViews[i]).toLower()));
    connect(b, &QPushButton::clicked, this, [this, i] { emit viewFrom(i); });
    views->addWidget(b);
  }
  tl->addLayout(views);
  auto* exportButton = makeButton("export", tr("Export..."), tr("Write the deck and meshes: .inp, .msh, .vtu, STL, PLY, OBJ"));
  tl->addWidget(exportButton);
  layout->addWidget(tetBox);
  layout->addStretch(1);

  connect(surfaceButton, &QPushButton::clicked, this, [this] { emit runSurface(); });
  connect(tetButton, &QPushButton::clicked, this, [this] { emit runTets(); });
  connect(exportButton, &QPushButton::clicked, this, [this] { emit exportRequested(); });
  jobButtons_ = {surfaceButton, tetButton, exportButton};
  setSurfaceParams({});
  clearTets();
}

void MeshPanel::setLabels(const segmentation::LabelTable& table, uint8_t active) {
  // The active label is meshed, until the user ticks labels themselves.
  const std::vector<uint8_t> before = checkedLabels();
  const QSignalBlocker block(labels_);
  labels_->clear();
  for (const auto& l : table.labels) {
    auto* item = new QListWidgetItem(QString("%1 %2").arg(l.value).arg(QString::fromStdString(l.name)));
    item->setData(Qt::UserRole, l.value);
    const bool on = userTicked_ ? std::find(before.begin(), before.end(), l.value) != before.end() : l.value == active;
    item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    labels_->addItem(item);
  }
}

std::vector<uint8_t> MeshPanel::checkedLabels() const {
  std::vector<uint8_t> out;
  for (int i = 0; i < labels_->count(); ++i)
    if (labels_->item(i)->checkState() == Qt::Checked) out.push_back(uint8_t(labels_->item(i)->data(Qt::UserRole).toInt()));
  return out;
}

surface::SurfaceParams MeshPanel::surfaceParams() const { return surfaceForm_->value<surface::SurfaceParams>(); }

void MeshPanel::setSurfaceParams(const surface::SurfaceParams& p) {
  recipe_->setCurrentIndex(int(p.recipe));
  surfaceForm_->edit(p, {"label"});  // the labels come from the list
}

volmesh::TetParams MeshPanel::tetParams() const { return tetForm_->value<volmesh::TetParams>(); }
void MeshPanel::setTetParams(const volmesh::TetParams& p) { tetForm_->edit(p); }

SurfaceShown MeshPanel::surfaceShown() const { return SurfaceShown(shown_->currentIndex()); }

std::optional<volmesh::QualityMeasure> MeshPanel::colouring() const {
  static constexpr volmesh::QualityMeasure kMeasures[3] = {volmesh::QualityMeasure::Rho, volmesh::QualityMeasure::MinDihedral,
                                                           volmesh::QualityMeasure::RadiusEdge};
  const int i = colourBy_->currentIndex();
  if (i <= 0) return std::nullopt;
  return kMeasures[i - 1];
}

volmesh::QualityMeasure MeshPanel::histogramMeasure() const { return colouring().value_or(volmesh::QualityMeasure::Rho); }

void MeshPanel::showSurfaceStages(const surface::LabelSurfaces& results,
                                  const segmentation::LabelTable& table) {
  int rows = 0;
  for (const auto& [label, r] : results) rows += int(r.stages.size()) + (r.failed() ? 1 : 0);
  stages_->setRowCount(rows);
  QString report;
  int row = 0;
  auto addRow = [&](const std::array<QString, 6>& cells) {
    for (int c = 0; c < 6; ++c) stages_->setItem(row, c, new QTableWidgetItem(cells[size_t(c)]));
    return row++;
  };
  for (const auto& [label, r] : results) {
    const auto l = table.find(label);
    const QString name = l ? QString::fromStdString(l->name) : QString::number(label);
    for (const auto& st : r.stages)
      addRow({name, QString::fromStdString(st.name), QString::number(st.stats.elements), QString::number(st.stats.nodes),
              QString::number(st.stats.memoryMb, 'f', 2), QString::number(st.seconds, 'f', 2)});
    if (r.failed()) {  // the row of the stage that failed, in red, and what it was given
      const int failedRow = addRow({name, tr("%1: failed").arg(QString::fromStdString(r.failedStage)),
                                    QString::number(r.final.triangles.size()), QString::number(r.final.points.size()),
                                    QString(), QString()});
      for (int c = 0; c < 6; ++c) {
        stages_->item(failedRow, c)->setForeground(QColor(200, 0, 0));
        stages_->item(failedRow, c)->setToolTip(QString::fromStdString(r.failure));
      }
      report += tr("%1: %2 failed: %3. Shown: the surface it was given, its %4 offending triangles in red (holes, "
                   "non-manifold or crossing triangles, or parts apart from the largest); change the recipe (more "
                   "smoothing, a finer reduction, a larger repair displacement) and make the surfaces again.\n")
                    .arg(name, QString::fromStdString(r.failedStage), QString::fromStdString(r.failure))
                    .arg(r.offending.size());
      continue;
    }
    const auto& after = r.repair.after;
    report += name + ": ";
    if (r.repaired) {
      const auto& rp = r.repair;
      report += tr("repaired: welded %1 nodes, removed %2 degenerate, %3 duplicate and %4 non-manifold triangles, "
                   "filled %5 holes, flipped %6, moved nodes by at most %7 mm. ")
                    .arg(rp.weldedNodes).arg(rp.removedDegenerate).arg(rp.removedDuplicate).arg(rp.removedNonManifold)
                    .arg(rp.filledHoles).arg(rp.flippedTriangles).arg(rp.maxDisplacementMm, 0, 'g', 3);
    }
    report += after.watertight() ? tr("Watertight: closed, manifold, oriented outwards, no self-intersections, %1; "
                                      "volume %2 mm3")
                                       .arg(after.pieces == 1 ? tr("one piece") : tr("%1 pieces").arg(after.pieces))
                                       .arg(after.volumeMm3, 0, 'f', 0)
                                 : tr("Not watertight: %1").arg(QString::fromStdString(after.problems()));
    report += tr(", %1 % of the label's voxel volume; 95 % of it within %2 voxels of the iso-surface (at most %3)")
                  .arg(r.shape.volumeErrorPercent, 0, 'f', 2).arg(r.shape.p95DistanceVoxels, 0, 'f', 2)
                  .arg(r.shape.maxDistanceVoxels, 0, 'f', 2);
    if (r.shape.keptPercent < 99.95)
      report += tr("; fragments smaller than the pieces' minimum left out: %1 % of the label kept")
                    .arg(r.shape.keptPercent, 0, 'f', 1);
    const auto& t = r.topology;
    if (t.bridgedVoxels + t.cutVoxels + t.pluggedVoxels > 0)
      report += tr("; before the iso-surface %1 voxels bridged where the label touched itself only diagonally (%2 "
                   "taken off beside other labels), %3 tunnels plugged with %4 voxels%5")
                    .arg(t.bridgedVoxels).arg(t.cutVoxels).arg(t.pluggedTunnels).arg(t.pluggedVoxels)
                    .arg(t.widened ? tr(" (a voxel wider: the first remeshing folded)") : QString());
    if (r.remesh.targetMm > 0)
      report += tr("; remeshed to %1 mm (down to %2 mm where thin or curved): edges %3-%4 mm, smallest angle %5 deg")
                    .arg(r.remesh.targetMm, 0, 'g', 3).arg(r.remesh.minTargetMm, 0, 'g', 3).arg(r.remesh.minEdgeMm, 0, 'f', 2)
                    .arg(r.remesh.maxEdgeMm, 0, 'f', 2).arg(r.remesh.minAngleDeg, 0, 'f', 1);
    if (r.remesh.fellBack)
      report += tr("; the remeshed surface crossed itself (%1 triangle pairs), so the decimated surface is kept: expect "
                   "poor tetrahedra").arg(r.remesh.crossingPairs);
    report += ".\n";
  }
  report_->setPlainText(report);
}

void MeshPanel::showTetSummary(const volmesh::QualitySummary& s, const volmesh::ImproveReport& improvement, bool retried) {
  QString text = tr("%1 elements, %2 nodes; rho min %3, mean %4; minimum dihedral %5 deg; %6 elements with rho < 0.2")
                     .arg(s.elements).arg(s.nodes).arg(s.minRho, 0, 'f', 3).arg(s.meanRho, 0, 'f', 3)
                     .arg(s.minDihedral, 0, 'f', 1).arg(s.rhoBelow02);
  const auto& b = improvement.before;
  if (b.elements > 0)
    text += tr("; TetGen alone: rho min %1, minimum dihedral %2 deg (sliver removal %3 s)")
                .arg(b.minRho, 0, 'f', 3).arg(b.minDihedral, 0, 'f', 1).arg(improvement.seconds, 0, 'f', 1);
  if (retried) text += tr(" (TetGen rejected the surface once: repaired and retried)");
  summary_->setText(text);
}

void MeshPanel::showQualityWarning(int64_t offending, double boundDeg) {
  qualityWarning_->setVisible(offending > 0);
  qualityWarning_->setText(tr("Not FE-ready: %1 elements below %2 deg dihedral or rho %3 (or inverted): select them "
                              "in the histogram's lowest bins to see where they are.")
                               .arg(offending).arg(boundDeg, 0, 'g', 3).arg(volmesh::kFeReadyRho));
}

void MeshPanel::clearTets() {
  summary_->setText(tr("No volume mesh yet"));
  qualityWarning_->hide();
  picked_->setText(tr("Click an element in the 3D view to see its quality and material"));
}

void MeshPanel::showPicked(const QString& text) { picked_->setText(text); }

int MeshPanel::activePlane() const { return planeList_->currentRow(); }

void MeshPanel::setPlanes(const std::vector<volmesh::Plane>& planes) {
  planes_ = planes;
  const QSignalBlocker block(this);
  refreshPlanes(planeList_->currentRow());
}

void MeshPanel::refreshPlanes(int select) {
  {
    const QSignalBlocker block(planeList_);
    planeList_->clear();
    for (const auto& p : planes_) planeList_->addItem(planeText(p));
    planeList_->setCurrentRow(select);
  }
  showPlane(select);
}

void MeshPanel::showPlane(int row) {
  const bool valid = row >= 0 && row < int(planes_.size());
  const double v[4] = {valid ? planes_[size_t(row)].a : 0, valid ? planes_[size_t(row)].b : 0, valid ? planes_[size_t(row)].c : 0,
                       valid ? planes_[size_t(row)].d : 0};
  for (int i = 0; i < 4; ++i) {
    const QSignalBlocker block(abcd_[i]);
    abcd_[i]->setEnabled(valid);
    abcd_[i]->setValue(v[i]);
  }
}

QPushButton* MeshPanel::button(const QString& name) const { return findChild<QPushButton*>(name); }

void MeshPanel::setStale(bool stale) {
  stale_->setVisible(stale);
  if (stale) emit becameStale();
}
bool MeshPanel::showsStale() const { return !stale_->isHidden(); }
QWidget* MeshPanel::staleNotice() const { return stale_; }

void MeshPanel::setBusy(bool busy) {
  for (QPushButton* b : jobButtons_) b->setEnabled(!busy);
}

}  // namespace osteo::app
