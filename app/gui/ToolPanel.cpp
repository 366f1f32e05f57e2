#include "ToolPanel.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QPushButton>
#include <QVBoxLayout>

namespace osteo::app {

ToolPanel::ToolPanel(const std::vector<std::unique_ptr<LabelTool>>& tools, QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  auto* toolRow = new QGridLayout;
  tools_ = new QButtonGroup(this);
  for (const auto& tool : tools) {
    auto* b = new QPushButton(tool->name());
    b->setObjectName(tool->objectName());
    b->setIcon(tool->icon());
    b->setIconSize(QSize(20, 20));
    b->setToolTip(tool->tip());
    b->setCheckable(true);
    const int i = int(tool->id());
    tools_->addButton(b, i);
    toolRow->addWidget(b, i / 2, i % 2);
  }
  tools_->button(0)->setChecked(true);
  connect(tools_, &QButtonGroup::idClicked, this, [this] { emit toolChanged(); });
  layout->addLayout(toolRow);

  auto* brushBox = new QGroupBox(tr("Paintbrush"));
  auto* form = new QFormLayout(brushBox);
  mode_ = new QComboBox;
  mode_->setObjectName("brush-mode");
  mode_->addItems({tr("Paint"), tr("Erase")});
  mode_->setToolTip(tr("Paint the active label, or erase to background (draw-over rule applies)"));
  shape_ = new QComboBox;
  shape_->addItems({tr("Round"), tr("Square")});
  shape_->setToolTip(tr("Disc/sphere or square/cube"));
  size_ = new QDoubleSpinBox;
  size_->setObjectName("brush-size");
  size_->setRange(1, 200);
  size_->setValue(9);
  size_->setDecimals(1);
  size_->setToolTip(tr("Brush diameter, in voxels or millimetres"));
  units_ = new QComboBox;
  units_->addItems({tr("voxels"), tr("mm")});
  units_->setToolTip(tr("Unit of the brush size"));
  sphere_ = new QCheckBox(tr("3D sphere"));
  sphere_->setObjectName("brush-sphere");
  sphere_->setToolTip(tr("Paint a sphere through neighbouring slices instead of a disc in this slice"));
  form->addRow(tr("Mode"), mode_);
  form->addRow(tr("Shape"), shape_);
  form->addRow(tr("Size"), size_);
  form->addRow(tr("Units"), units_);
  form->addRow(sphere_);
  for (QComboBox* c : {mode_, shape_, units_}) connect(c, &QComboBox::currentIndexChanged, this, [this] { emit brushChanged(); });
  connect(size_, &QDoubleSpinBox::valueChanged, this, [this] { emit brushChanged(); });
  connect(sphere_, &QCheckBox::toggled, this, [this] { emit brushChanged(); });
  layout->addWidget(brushBox);

  auto* polyBox = new QGroupBox(tr("Polygon"));
  auto* polyRow = new QGridLayout(polyBox);
  auto makeButton = [this](const char* name, const QString& text, const QString& tip) {
    auto* b = new QPushButton(text);
    b->setObjectName(name);
    b->setToolTip(tip);
    return b;
  };
  auto* fill = makeButton("polygon-fill", tr("Fill"), tr("Paint the polygon's inside with the active label (Return)"));
  auto* erase = makeButton("polygon-erase", tr("Erase inside"), tr("Erase the polygon's inside to background"));
  auto* paste = makeButton("polygon-paste", tr("Paste on next slice"), tr("The last polygon, on the next slice, to edit and fill"));
  auto* clear = makeButton("polygon-clear", tr("Clear"), tr("Drop the polygon being drawn (Escape)"));
  auto* cut = makeButton("polygon-split", tr("Split inside through all slices"),
                         tr("The active label's voxels inside the polygon, on every slice of its view, become a new "
                            "label: one bone cut from another where they touch (undoable)"));
  polyRow->addWidget(fill, 0, 0);
  polyRow->addWidget(erase, 0, 1);
  polyRow->addWidget(paste, 1, 0);
  polyRow->addWidget(clear, 1, 1);
  polyRow->addWidget(cut, 2, 0, 1, 2);
  connect(fill, &QPushButton::clicked, this, [this] { emit polygonFill(false); });
  connect(erase, &QPushButton::clicked, this, [this] { emit polygonFill(true); });
  connect(paste, &QPushButton::clicked, this, [this] { emit polygonPaste(); });
  connect(clear, &QPushButton::clicked, this, [this] { emit polygonClear(); });
  connect(cut, &QPushButton::clicked, this, [this] { emit polygonSplit(); });
  layout->addWidget(polyBox);

  auto* cleanBox = new QGroupBox(tr("Clean up the labels"));
  auto* cleanRow = new QGridLayout(cleanBox);
  activeOnly_ = new QCheckBox(tr("active label only"));
  activeOnly_->setObjectName("cleanup-active-only");
  activeOnly_->setToolTip(tr("Fill holes, Keep largest, Solidify and Trim edges work on the active label only; the "
                             "other labels stay as they are (unchecked: on every label, as a recipe's stages do)"));
  auto* holes = makeButton("fill-holes", tr("Fill holes"), tr("Fill the holes of each axial slice (the marrow), undoable"));
  auto* largest = makeButton("keep-largest", tr("Keep largest"), tr("Keep each label's largest 6-connected component and those holding one of its "
                                                             "bubbles (a bone the scan's partial volume cuts in two), undoable"));
  auto* solidifyButton = makeButton("solidify", tr("Solidify"),
                              tr("Each whole bone from its cortex: the marrow and cancellous cavities filled in 3D inside "
                                 "a wrap of the label (never past it, never into another label), undoable"));
  // Solidify's distances: 0-50 mm, as the stage takes them.
  auto mmBox = [](const char* name, const QString& prefix, double value, const QString& tip) {
    auto* box = new QDoubleSpinBox;
    box->setObjectName(name);
    box->setRange(0, 50);
    box->setDecimals(1);
    box->setValue(value);
    box->setPrefix(prefix);
    box->setSuffix(tr(" mm"));
    box->setToolTip(tip);
    return box;
  };
  closing_ = mmBox("solidify-closing", tr("wrap "), segmentation::SolidifyParams{}.closingMm,
                   tr("Radius of the wrap's closing (at least twice the scan's coarsest spacing): gaps in the cortex up to "
                      "twice this wide are bridged"));
  rim_ = mmBox("solidify-rim", tr("rim "), segmentation::SolidifyParams{}.rimMm,
               tr("Reach of the rim: the scan's voxels above the lower threshold joined to the bone within this "
                  "distance close its shell where the label left the thin cortex open (0 = none)"));
  presetCleanup_ = makeButton("preset-cleanup", tr("Clean up as the preset"), {});
  setPresetCleanup({});
  connect(presetCleanup_, &QPushButton::clicked, this, [this] { emit presetCleanup(); });
  cleanRow->addWidget(presetCleanup_, 0, 0, 1, 2);
  cleanRow->addWidget(activeOnly_, 1, 0, 1, 2);
  cleanRow->addWidget(holes, 2, 0);
  cleanRow->addWidget(largest, 2, 1);
  auto* split = makeButton("split-above", tr("Split above the crosshair"),
                           tr("The active label's voxels above the crosshair's axial plane become a new label (two "
                              "bones joined at a joint), undoable"));
  cleanRow->addWidget(solidifyButton, 3, 0);
  cleanRow->addWidget(closing_, 3, 1);
  cleanRow->addWidget(rim_, 4, 1);
  cleanRow->addWidget(split, 5, 0, 1, 2);
  auto* joints = makeButton("split-joints", tr("Split at joints"),
                            tr("Every label: where two labels touch, the boundary moves to the narrowest neck of the "
                               "bone between them (the joint), undoable"));
  cleanRow->addWidget(joints, 6, 0, 1, 2);
  auto* trim = makeButton("trim-edges", tr("Trim edges"),
                          tr("The partial-volume halo off each label's surface (voxels "
                             "facing the background that read below the fraction of the way from the darkest to the "
                             "brightest voxel within 3 mm, or from the soft tissue to the bone), up to 3 mm deep, "
                             "undoable"));
  trimFraction_ = new QDoubleSpinBox;
  trimFraction_->setObjectName("trim-fraction");
  trimFraction_->setRange(0, 1);
  trimFraction_->setDecimals(2);
  trimFraction_->setSingleStep(0.05);
  trimFraction_->setValue(segmentation::EdgeTrimParams{}.fraction);
  trimFraction_->setPrefix(tr("below "));
  trimFraction_->setToolTip(tr("Surface voxels below this fraction of the way from the soft tissue to the cortex "
                               "around them are trimmed (0 = none)"));
  trimTissues_ = new QCheckBox(tr("against tissues"));
  trimTissues_->setObjectName("trim-tissues");
  trimTissues_->setToolTip(tr("Measure each voxel's share of bone, from the median of the soft tissue within 3 mm to "
                              "that of the label's inner voxels, instead of from the darkest to the brightest voxel "
                              "(0.50: the voxels less than half bone go)"));
  cleanRow->addWidget(trim, 7, 0);
  cleanRow->addWidget(trimFraction_, 7, 1);
  cleanRow->addWidget(trimTissues_, 8, 0);
  connect(trim, &QPushButton::clicked, this, [this] { emit trimEdges(); });
  connect(split, &QPushButton::clicked, this, [this] { emit splitAbove(); });
  connect(joints, &QPushButton::clicked, this, [this] { emit splitJoints(); });
  connect(holes, &QPushButton::clicked, this, [this] { emit fillHoles(); });
  connect(largest, &QPushButton::clicked, this, [this] { emit keepLargest(); });
  connect(solidifyButton, &QPushButton::clicked, this, [this] { emit solidify(); });
  layout->addWidget(cleanBox);
  layout->addStretch(1);
}

widgets::SliceTool ToolPanel::tool() const { return widgets::SliceTool(tools_->checkedId()); }

void ToolPanel::setTool(widgets::SliceTool t) {
  tools_->button(int(t))->setChecked(true);
  emit toolChanged();
}

segmentation::BrushShape ToolPanel::brush() const {
  return {size_->value(), units_->currentIndex() == 1, shape_->currentIndex() == 0, sphere_->isChecked()};
}

std::vector<int> ToolPanel::cleanupLabels(uint8_t activeLabel) const {
  return activeOnly_->isChecked() ? std::vector<int>{activeLabel} : std::vector<int>{};
}

segmentation::SolidifyParams ToolPanel::solidifyParams(uint8_t activeLabel) const {
  segmentation::SolidifyParams p = solidify_;
  p.closingMm = closing_->value();
  p.rimMm = rim_->value();
  p.labels = cleanupLabels(activeLabel);
  return p;
}

segmentation::EdgeTrimParams ToolPanel::trimParams(uint8_t activeLabel) const {
  segmentation::EdgeTrimParams p = trim_;
  p.fraction = trimFraction_->value();
  p.scale = trimTissues_->isChecked() ? "tissues" : "extremes";
  p.labels = cleanupLabels(activeLabel);
  return p;
}

void ToolPanel::setPresetCleanup(const QStringList& stages) {
  presetCleanup_->setEnabled(!stages.isEmpty());
  presetCleanup_->setToolTip(stages.isEmpty() ? tr("Choose a preset first: its clean-up stages run here, in order, on every label")
                                              : tr("The preset's clean-up, as its recipe runs it after the snake, on every label, "
                                                   "one undoable edit: %1")
                                                    .arg(stages.join(", ")));
}

void ToolPanel::setCleanupParams(const segmentation::SolidifyParams& solidify, const segmentation::EdgeTrimParams& trim) {
  solidify_ = solidify;
  trim_ = trim;
  closing_->setValue(solidify.closingMm);
  rim_->setValue(solidify.rimMm);
  trimFraction_->setValue(trim.fraction);
  trimTissues_->setChecked(trim.scale == "tissues");
}

bool ToolPanel::erasing() const { return mode_->currentIndex() == 1; }
void ToolPanel::setErasing(bool erase) { mode_->setCurrentIndex(erase ? 1 : 0); }

QPushButton* ToolPanel::button(const QString& name) const { return findChild<QPushButton*>(name); }

}  // namespace osteo::app
