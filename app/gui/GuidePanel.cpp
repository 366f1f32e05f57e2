#include "GuidePanel.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QVBoxLayout>

namespace osteo::app {
namespace {

const char* const kNames[] = {"Open", "Mend", "ROI", "Preset", "Bubbles", "Snake", "Finish", "Surface", "Tets", "Export"};

// What to do, why, and what waits on it.
QString hintFor(GuidePanel::Step s, const GuideState& state) {
  switch (s) {
    case GuidePanel::Open:
      return GuidePanel::tr("Open a scan: File > Open DICOM folder (or scan file), or drop it on the window.");
    case GuidePanel::Mend:
      return GuidePanel::tr("The slice check found defective slices (Scan metadata): replace them by interpolation "
                            "(Show me, or Edit > Replace defective slices) before drawing the ROI; a crop makes it "
                            "impossible.");
    case GuidePanel::Roi:
      return GuidePanel::tr("Draw a box around the bone: Shift + drag in a slice view, in two views. The snake and the "
                            "meshes then work on the bone only: faster, and the 3D view frames it.");
    case GuidePanel::Preset:
      return GuidePanel::tr("Choose the bone's preset (Intensity region > Preset): its thresholds, filters and snake "
                            "forces. The bone probability overlay shows what the snake will grow into.");
    case GuidePanel::Bubbles:
      return GuidePanel::tr("Place bubbles inside the bone: press S (the bubble tool) and click on the bone in a slice "
                            "view, two or three along it. The snake cannot run without one.");
    case GuidePanel::Snake:
      return GuidePanel::tr("Run the snake: Play (Snake panel) until the contour covers the bone, Pause to look, "
                            "Ctrl+Z takes back a stray bubble with its snake.");
    case GuidePanel::Finish:
      return GuidePanel::tr("Press Finish (Snake panel) to write the contour into the bone's label; the surface waits "
                            "for a label with voxels.");
    case GuidePanel::Surface:
      if (state.surfaceFailed)
        return GuidePanel::tr("The last surface failed (Mesh panel: the stage in red, and why; the 3D view: its "
                              "offending triangles in red). Change the recipe (more smoothing, a finer reduction, a "
                              "larger repair displacement) or correct the label, then Make surfaces again.");
      return GuidePanel::tr("Clean up the labels (Clean up as the preset: its solidify, trims and largest parts in one "
                            "click) and correct them if needed (brush B, polygon P), then Make surfaces (Mesh panel). The "
                            "tetrahedra wait for a surface.");
    case GuidePanel::Tets:
      return GuidePanel::tr("Make tetrahedra (Mesh panel): TetGen and the sliver removal. Export waits for them "
                            "(surface formats do not).");
    case GuidePanel::Export:
      return GuidePanel::tr("Export the deck (Mesh panel > Export): .inp for CalculiX or Abaqus, and the other formats.");
    case GuidePanel::Done:
      return GuidePanel::tr("Done: the deck is written. Solve it with ccx -i NAME in its folder.");
  }
  return {};
}

}  // namespace

GuidePanel::Step GuidePanel::nextStep(const GuideState& s) {
  if (!s.scan) return Open;
  const bool segmented = s.labelled || s.surfaces;
  if (s.defective && !s.roi && !s.snakeRan && !segmented) return Mend;
  if (!s.roi && !s.snakeRan && !segmented) return Roi;
  if (!s.preset && !s.snakeRan && !segmented) return Preset;
  if (!s.bubbles && !segmented) return Bubbles;
  if (!s.snakeRan && !segmented) return Snake;
  if (!segmented) return Finish;
  if (!s.surfaces) return Surface;
  if (!s.tets) return Tets;
  if (!s.exported) return Export;
  return Done;
}

GuidePanel::GuidePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 2, 4, 2);
  strip_ = new QLabel;
  strip_->setObjectName("guide-steps");
  hint_ = new QLabel;
  hint_->setObjectName("guide-hint");
  hint_->setWordWrap(true);
  auto* row = new QHBoxLayout;
  row->addWidget(hint_, 1);
  showMe_ = new QPushButton(tr("Show me"));
  showMe_->setObjectName("guide-show-me");
  showMe_->setToolTip(tr("Bring up the tool or panel for this step"));
  connect(showMe_, &QPushButton::clicked, this, [this] { emit showMe(step_); });
  row->addWidget(showMe_);
  layout->addWidget(strip_);
  layout->addLayout(row);
  setState({});
}

void GuidePanel::setState(const GuideState& s) {
  const Step next = nextStep(s);
  if (next == step_ && !strip_->text().isEmpty()) return;
  step_ = next;
  QStringList parts;
  for (int i = 0; i < Done; ++i) {
    const QString name = tr(kNames[i]);
    parts << (i < next ? QString::fromUtf8("\u2713 ") + name : i == next ? "<b>\u25B6 " + name + "</b>" : name);
  }
  strip_->setText(parts.join(QString::fromUtf8("  \u203A  ")));
  hint_->setText(hintFor(next, s));
  showMe_->setVisible(next != Done);
}

QString GuidePanel::hint() const { return hint_->text(); }

}  // namespace osteo::app
