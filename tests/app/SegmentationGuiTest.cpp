// The interactive segmentation driven like a user under Xvfb: bubbles placed with clicks, the snake
// stepped, played, paused and rewound with its buttons, the stretch curve dragged, polygons and
// brush strokes drawn with the mouse, undo and redo, presets, the filter preview, and the project
// keeping all of it. Screenshots of each mode go to OSTEO_SCREENSHOTS.
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTableWidget>
#include <QStatusBar>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <algorithm>
#include <filesystem>
#include <set>

#include "../core/JointPhantom.h"
#include "../core/TempDir.h"
#include "../core/VeinPhantom.h"
#include "FilterPanel.h"
#include <QStandardPaths>

#include "ClassifierPanel.h"
#include "GuiTestUtil.h"
#include "HistogramView.h"
#include "LabelPanel.h"
#include "ParamForm.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "VtkRenderWidget.h"
#include "document/Journal.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/Brush.h"

using namespace osteo;
using namespace osteo::test;
using widgets::SliceTool;

namespace {

int64_t count(const image::LabelVolume& l, uint8_t value) { return std::count(l.data.begin(), l.data.end(), value); }

// The snake's inside on the scan's grid (the runner works on the ROI, here the whole scan).
image::LabelVolume snakeMask(app::MainWindow* w, uint8_t value) {
  const auto& f = w->snakeRunner()->latest();
  image::LabelVolume out(w->volume()->geom);
  const Index3 d = f.mask->geom.dims;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i)
        if (f.mask->at(i, j, k)) out.at(i + f.shift[0], j + f.shift[1], k + f.shift[2]) = value;
  return out;
}


// The mouse path of a circle of radius r voxels about in-plane voxel (u, v), as a brush drag follows it.
std::vector<QPointF> ringAround(SliceView* view, double u, double v, double r) {
  std::vector<QPointF> path;
  for (int a = 0; a <= 72; ++a) path.push_back(view->widgetPoint(u + r * std::cos(a * M_PI / 36), v + r * std::sin(a * M_PI / 36)));
  return path;
}

// Brings a panel's tab to the front, as a user would before using it (and for the screenshots).
void raise(app::MainWindow* w, const char* dock) { w->findChild<QDockWidget*>(dock)->raise(); }

// Empties the filter chain with its Remove button.
void emptyTheChain(app::FilterPanel* panel) {
  auto* list = panel->findChild<QListWidget*>("filter-chain");
  QPushButton* remove = nullptr;
  for (auto* b : panel->findChildren<QPushButton*>())
    if (b->text() == "Remove") remove = b;
  QVERIFY(list && remove);
  while (list->count() > 0) {
    list->setCurrentRow(0);
    click(remove);
  }
  QCOMPARE(panel->chain().size(), size_t(0));
}

// Add > `name`, clicked in the popup menu: the chain's one stage then.
void addFromTheMenu(app::FilterPanel* panel, const QString& name) {
  QToolButton* add = nullptr;
  for (auto* b : panel->findChildren<QToolButton*>())
    if (b->text() == "Add") add = b;
  QVERIFY(add);
  bool picked = false;
  QTimer::singleShot(200, [&] {
    auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
    if (!menu) return;
    for (QAction* a : menu->actions())
      if (a->text() == name) {
        QTest::mouseClick(menu, Qt::LeftButton, {}, menu->actionGeometry(a).center());
        picked = true;
      }
  });
  QTest::mouseClick(add, Qt::LeftButton, {}, add->rect().center());
  QTRY_VERIFY(picked);
  QTRY_COMPARE(panel->chain().size(), size_t(1));
}

}  // namespace

class SegmentationGuiTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    fixture_ = std::make_unique<TestWindow>();
    window_ = std::move(fixture_->window);
    window_->openPhantom();
  }
  void cleanup() {
    window_.reset();
    fixture_.reset();
  }


  // Scrolls the axial view to slice k with the wheel (which scrolls whatever the tool).
  void goToAxialSlice(int64_t k) {
    SliceView* axial = window_->sliceView(0);
    wheel(axial, axial->rect().center(), int(k - axial->slice()));
    QCOMPARE(axial->slice(), k);
  }

  void setLowerThreshold(double hu) { typeLowerThreshold(window_.get(), hu); }

  void twoBubblesAndFiftyIterationsGrowTowardsTheTruth() {
    const auto ph = phantom::makeLimbPhantom({});
    setLowerThreshold(650);  // the phantom's cortex edge (see `osteomesh-cli phantom`)
    raise(window_.get(), "labels");
    window_->labelPanel()->setActiveLabel(phantom::kTibiaLabel);  // the bubbles grow the active label
    click(window_->toolPanel()->button("tool-bubble"));
    raise(window_.get(), "snake");
    SliceView* axial = window_->sliceView(0);
    QCOMPARE(axial->tool(), SliceTool::Bubble);
    for (int n = 0; n < 2; ++n) {
      const auto& b = ph.tibiaBubbles[size_t(n * 3)];
      goToAxialSlice(b.center[2]);
      QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
    }
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QCOMPARE(window_->snakePanel()->bubbleList()->count(), 2);
    screenshot(window_.get(), "segmentation-bubbles");
    auto* steps = window_->snakePanel()->findChild<QSpinBox*>();
    steps->setValue(50);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(window_->snakeRunner()->latest().mask != nullptr, 10000);
    const auto start = snakeMask(window_.get(), phantom::kTibiaLabel);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 50, 30000);
    const auto after = snakeMask(window_.get(), phantom::kTibiaLabel);
    qInfo("contour: %lld voxels with the bubbles, %lld after 50 iterations", (long long)count(start, phantom::kTibiaLabel), (long long)count(after, phantom::kTibiaLabel));
    QVERIFY(count(after, phantom::kTibiaLabel) > count(start, phantom::kTibiaLabel) * 5 / 4);
    const double diceBefore = *pipeline::dice(start, phantom::kTibiaLabel, ph.truth, phantom::kTibiaLabel);
    const double diceAfter = *pipeline::dice(after, phantom::kTibiaLabel, ph.truth, phantom::kTibiaLabel);
    qInfo("Dice against the truth: %.3f with the bubbles, %.3f after 50 iterations", diceBefore, diceAfter);
    QVERIFY(diceAfter > diceBefore + 0.01);
    QVERIFY(window_->snakePanel()->findChild<QLabel*>("snake-status")->text().contains("Iteration 50"));
    QTRY_VERIFY(window_->view3D()->showsContour());
    screenshot(window_.get(), "segmentation-snake-50-iterations");
    // Finish writes the contour into its bubbles' label (the tibia) as one undoable edit.
    click(window_->snakePanel()->finishButton());
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), count(after, phantom::kTibiaLabel));
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), int64_t(0));
  }

  // A bubble clicked beside the bone would shrink away: from the click the list names it and the views
  // draw it dashed, the snake's status from its first step; dragged onto the bone it is a seed like
  // the other. Thresholds that leave no bone in a bubble mark it too.
  void aBubbleOnNoBoneIsNamedUntilItIsMovedOntoTheBone() {
    const auto ph = phantom::makeLimbPhantom({});
    setLowerThreshold(650);
    raise(window_.get(), "labels");
    window_->labelPanel()->setActiveLabel(phantom::kTibiaLabel);
    click(window_->toolPanel()->button("tool-bubble"));
    raise(window_.get(), "snake");
    SliceView* axial = window_->sliceView(0);
    const auto& b = ph.tibiaBubbles[0];
    goToAxialSlice(b.center[2]);
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(6, 6).toPoint());  // the corner: air
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QListWidget* list = window_->snakePanel()->bubbleList();
    QVERIFY(!list->item(0)->text().contains("on no bone"));
    QVERIFY2(list->item(1)->text().contains("on no bone"), qPrintable(list->item(1)->text()));
    QVERIFY(window_->statusBar()->currentMessage().contains("Bubble 2 lies on no bone"));
    auto* steps = window_->snakePanel()->findChild<QSpinBox*>();
    steps->setValue(10);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 10, 30000);
    QVERIFY(!list->item(0)->text().contains("on no bone"));
    QVERIFY2(list->item(1)->text().contains("on no bone"), qPrintable(list->item(1)->text()));
    QLabel* status = window_->snakePanel()->findChild<QLabel*>("snake-status");
    QVERIFY2(status->text().contains("Bubble 2 lies on no bone"), qPrintable(status->text()));
    QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, list->visualItemRect(list->item(0)).center());  // its line unselected, in red
    QCOMPARE(list->currentRow(), 0);
    screenshot(window_.get(), "segmentation-bubble-on-no-bone");
    // Dragged into the tibia's cortex (beside the first), the snake restarts and names none.
    const QPointF onBone = axial->widgetPoint(double(b.center[0]) + 1, double(b.center[1]));
    drag(axial, {axial->widgetPoint(6, 6), (axial->widgetPoint(6, 6) + onBone) / 2, onBone});
    QCOMPARE(window_->bubbles()[1].center[0], b.center[0] + 1);
    QVERIFY(!list->item(1)->text().contains("on no bone"));
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 10, 30000);
    QVERIFY(!list->item(1)->text().contains("on no bone"));
    QVERIFY(!status->text().contains("on no bone"));
    // A lower threshold above the phantom's cortex: no bubble holds bone; back at 650, both do.
    setLowerThreshold(2100);
    QTRY_VERIFY(list->item(0)->text().contains("on no bone") && list->item(1)->text().contains("on no bone"));
    setLowerThreshold(650);
    QTRY_VERIFY(!list->item(0)->text().contains("on no bone") && !list->item(1)->text().contains("on no bone"));
  }

  // Bubbles of 2 mm on the tibia's cortex and on the fibula's thinner one: the fibula's contour
  // grows a little, then shrinks away (its cortex thinner than the curvature weight lets a contour
  // hold); Finish writes the tibia and names the label that grew nothing.
  void finishNamesALabelWhoseContourShrankAway() {
    const auto ph = phantom::makeLimbPhantom({});
    setLowerThreshold(650);
    raise(window_.get(), "snake");
    typeIntoSpinBox(window_.get(), "bubble-radius", 2);
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("tool-bubble"));
    SliceView* axial = window_->sliceView(0);
    for (const auto& [b, label] : {std::pair{ph.tibiaBubbles[0], phantom::kTibiaLabel}, std::pair{ph.fibulaBubbles[0], phantom::kFibulaLabel}}) {
      window_->labelPanel()->setActiveLabel(label);  // the bubbles carry the active label
      goToAxialSlice(b.center[2]);
      QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
    }
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QCOMPARE(window_->bubbles()[1].label, phantom::kFibulaLabel);
    QCOMPARE(window_->bubbles()[1].radiusMm, 2.0);
    QListWidget* list = window_->snakePanel()->bubbleList();
    QVERIFY2(!list->item(1)->text().contains("on no bone"), qPrintable(list->item(1)->text()));  // on bone
    raise(window_.get(), "snake");
    window_->snakePanel()->findChild<QSpinBox*>()->setValue(300);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 300, 60000);
    click(window_->snakePanel()->finishButton());
    QVERIFY(count(*window_->labels(), phantom::kTibiaLabel) > 1000);
    QCOMPARE(count(*window_->labels(), phantom::kFibulaLabel), int64_t(0));
    const QString message = window_->statusBar()->currentMessage();
    QVERIFY2(message.contains("fibula grew nothing: its contour shrank away"), qPrintable(message));
    screenshot(window_.get(), "segmentation-label-grew-nothing");
  }

  void pauseAndRewindRestoreTheExactBubbleState() {
    const auto ph = phantom::makeLimbPhantom({});
    setLowerThreshold(650);
    raise(window_.get(), "snake");
    window_->setBubbles({ph.tibiaBubbles[0], ph.tibiaBubbles[4]}, 0);
    click(window_->snakePanel()->playButton());
    QTRY_VERIFY_WITH_TIMEOUT(window_->snakeRunner()->latest().status.iterations >= 15, 20000);
    click(window_->snakePanel()->playButton());  // now reads Pause
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running(), 5000);
    const int paused = window_->snakeRunner()->latest().status.iterations;
    QVERIFY(paused >= 15);
    QTest::qWait(300);
    QCOMPARE(window_->snakeRunner()->latest().status.iterations, paused);  // it stays paused
    screenshot(window_.get(), "segmentation-snake-paused");
    click(window_->snakePanel()->rewindButton());
    QTRY_COMPARE(window_->snakeRunner()->latest().status.iterations, 0);
    // The rewound contour is exactly the bubbles' union.
    const auto rewound = snakeMask(window_.get(), 1);
    image::LabelVolume bubbles(window_->volume()->geom);
    const auto phi = segmentation::bubbleLevelSet(bubbles.geom, window_->bubbles(), {0, 0, 0});
    for (size_t i = 0; i < phi.data.size(); ++i) bubbles.data[i] = phi.data[i] <= 0;
    QVERIFY(rewound.data == bubbles.data);
    QCOMPARE(window_->bubbles().size(), size_t(2));
  }

  void bubblesMoveResizeAndDeleteWithTheMouse() {
    SliceView* axial = window_->sliceView(0);
    window_->activateWindow();  // shortcuts go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    axial->setFocus();
    QTest::keyClick(axial, Qt::Key_S);  // the bubble tool's key
    QCOMPARE(window_->toolPanel()->tool(), SliceTool::Bubble);
    const Index3 c = axial->cursor3();
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(40, 50).toPoint());
    QCOMPARE(window_->bubbles().size(), size_t(1));
    QCOMPARE(window_->bubbles()[0].center, (Index3{40, 50, c[2]}));
    drag(axial, {axial->widgetPoint(40, 50), axial->widgetPoint(50, 55), axial->widgetPoint(60, 62)});
    QCOMPARE(window_->bubbles()[0].center, (Index3{60, 62, c[2]}));
    const double r = window_->bubbles()[0].radiusMm;
    wheel(axial, axial->widgetPoint(60, 62), 2, Qt::ShiftModifier);
    QVERIFY(window_->bubbles()[0].radiusMm > r * 1.15);
    axial->setFocus();
    QTest::keyClick(axial, Qt::Key_Delete);
    QVERIFY(window_->bubbles().empty());
  }

  void draggingAStretchPointChangesTheDisplayedPixels() {
    auto* h = window_->histogramView();
    QTRY_VERIFY(h->histogram().total > 0);
    SliceView* axial = window_->sliceView(0);
    const auto ph = phantom::makeLimbPhantom({});
    const auto& b = ph.tibiaBubbles[0];
    goToAxialSlice(b.center[2]);
    const QRgb before = axial->displayedPixel(int(b.center[0]), int(b.center[1]));
    // Drag the upper end point of the identity curve down: bright bone turns darker.
    const QPointF top = h->pointPosition(1);
    drag(h, {top, top + QPointF(0, 20), top + QPointF(0, 60)});
    QVERIFY(window_->stretch().points[1][1] < window_->stretch().points[1][0] - 200);
    const QRgb after = axial->displayedPixel(int(b.center[0]), int(b.center[1]));
    QVERIFY2(qGray(after) < qGray(before), "the stretch did not darken the cortex");
    // Click adds a point, right-click removes it.
    const QPointF mid = (h->pointPosition(0) + h->pointPosition(1)) / 2 + QPointF(0, -30);
    QTest::mouseClick(h, Qt::LeftButton, {}, mid.toPoint());
    QCOMPARE(window_->stretch().points.size(), size_t(3));
    screenshot(window_.get(), "segmentation-stretch-curve");
    QTest::mouseClick(h, Qt::RightButton, {}, h->pointPosition(1).toPoint());
    QCOMPARE(window_->stretch().points.size(), size_t(2));
  }

  void polygonFillsTheVoxelsInside() {
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("tool-polygon"));
    SliceView* axial = window_->sliceView(0);
    window_->labelPanel()->setActiveLabel(3);
    // A rectangle along voxel edges around centres 30..50 x 40..50 (21 x 11), closed on its first vertex.
    const std::vector<QPointF> corners{axial->widgetPoint(29.5, 39.5), axial->widgetPoint(50.5, 39.5),
                                       axial->widgetPoint(50.5, 50.5), axial->widgetPoint(29.5, 50.5)};
    for (const QPointF& p : corners) QTest::mouseClick(axial, Qt::LeftButton, {}, p.toPoint());
    QTest::mouseClick(axial, Qt::LeftButton, {}, corners[0].toPoint());
    screenshot(window_.get(), "segmentation-polygon");
    axial->setFocus();
    QTest::keyClick(axial, Qt::Key_Return);
    // The clicks land on whole pixels: the count is that of the polygon through the clicked points.
    std::vector<std::array<double, 2>> poly;
    for (const QPointF& p : corners) {
      const QPointF uv = axial->inPlane(p.toPoint());
      poly.push_back({uv.x(), uv.y()});
    }
    const auto expected = int64_t(segmentation::polygonPixels(poly, 128, 128).size());
    QVERIFY2(std::abs(expected - 21 * 11) < 25, qPrintable(QString::number(expected)));
    QCOMPARE(count(*window_->labels(), 3), expected);
    // Paste onto the next slice, move a vertex, fill: the next slice gets its own polygon.
    click(window_->toolPanel()->button("polygon-paste"));
    QCOMPARE(axial->slice(), window_->sliceView(1)->cursor3()[2]);
    drag(axial, {corners[2], corners[2] + QPointF(10, 10)});
    click(window_->toolPanel()->button("polygon-fill"));
    QVERIFY(count(*window_->labels(), 3) > 2 * expected);
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), 3), expected);
  }

  // Two bones in one label (as one snake grows them), cut apart with a polygon drawn around one of
  // them on one axial slice: through every slice, its voxels become a new label; undo joins them.
  void polygonSplitsALabelThroughAllSlices() {
    const auto ph = phantom::makeLimbPhantom({});
    image::LabelVolume both = *window_->labels();
    for (size_t o = 0; o < both.data.size(); ++o) both.data[o] = ph.truth.data[o] ? phantom::kTibiaLabel : 0;
    window_->commitLabelEdit(segmentation::LabelDelta::between(*window_->labels(), both), false, "both bones");
    raise(window_.get(), "labels");
    window_->labelPanel()->setActiveLabel(phantom::kTibiaLabel);
    click(window_->toolPanel()->button("tool-polygon"));
    SliceView* axial = window_->sliceView(0);
    goToAxialSlice(40);
    const std::vector<QPointF> around{axial->widgetPoint(72, 42), axial->widgetPoint(100, 42), axial->widgetPoint(100, 70),
                                      axial->widgetPoint(72, 70)};  // the fibula's, on every slice
    for (const QPointF& p : around) QTest::mouseClick(axial, Qt::LeftButton, {}, p.toPoint());
    QTest::mouseClick(axial, Qt::LeftButton, {}, around[0].toPoint());
    screenshot(window_.get(), "segmentation-polygon-split");
    const auto undoBefore = window_->undoStack()->count();
    click(window_->toolPanel()->button("polygon-split"));
    const uint8_t made = window_->labelPanel()->activeLabel();
    QVERIFY(made != phantom::kTibiaLabel);
    int64_t wrong = 0;
    for (size_t o = 0; o < both.data.size(); ++o) {
      const uint8_t want = ph.truth.data[o] == phantom::kFibulaLabel ? made : ph.truth.data[o] ? phantom::kTibiaLabel : 0;
      wrong += window_->labels()->data[o] != want;
    }
    QCOMPARE(wrong, int64_t(0));
    QCOMPARE(count(*window_->labels(), made), count(ph.truth, phantom::kFibulaLabel));
    QVERIFY(window_->undoStack()->count() > undoBefore);
    window_->undoStack()->undo();
    QVERIFY(window_->labels()->data == both.data);
  }

  void brushStrokeUndoRedoGivesIdenticalLabelMaps() {
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("tool-brush"));
    window_->labelPanel()->setActiveLabel(6);
    SliceView* axial = window_->sliceView(0);
    const image::LabelVolume empty = *window_->labels();
    std::vector<QPointF> stroke;
    for (int s = 0; s <= 20; ++s) stroke.push_back(axial->widgetPoint(20 + 3 * s, 30 + s));
    drag(axial, stroke);
    const image::LabelVolume painted = *window_->labels();
    QVERIFY(count(painted, 6) > 300);
    screenshot(window_.get(), "segmentation-brush");
    window_->undoStack()->undo();
    QVERIFY(window_->labels()->data == empty.data);
    window_->undoStack()->redo();
    QVERIFY(window_->labels()->data == painted.data);
    // Erase under "only tibia": erasing a stroke across removes tibia voxels and nothing else.
    window_->toolPanel()->setErasing(true);
    drag(axial, {axial->widgetPoint(40, 20), axial->widgetPoint(40, 60)});
    QVERIFY(count(*window_->labels(), 6) < count(painted, 6));
    window_->undoStack()->undo();
    QVERIFY(window_->labels()->data == painted.data);
  }

  void drawOverUnlabeledKeepsOtherLabels() {
    click(window_->toolPanel()->button("tool-brush"));
    SliceView* axial = window_->sliceView(0);
    window_->labelPanel()->setActiveLabel(1);
    drag(axial, {axial->widgetPoint(30, 40), axial->widgetPoint(60, 40)});
    const int64_t first = count(*window_->labels(), 1);
    window_->labelPanel()->setActiveLabel(2);
    window_->labelPanel()->drawOverBox()->setCurrentIndex(1);  // unlabeled voxels only
    drag(axial, {axial->widgetPoint(45, 30), axial->widgetPoint(45, 50)});
    QCOMPARE(count(*window_->labels(), 1), first);
    QVERIFY(count(*window_->labels(), 2) > 0);
  }

  void labelListAddsRenamesAndHides() {
    auto* table = window_->labelPanel()->tableWidget();
    QCOMPARE(table->rowCount(), 7);
    QCOMPARE(table->item(5, 2)->text(), QString("tibia"));
    window_->labelPanel()->addLabel();
    QCOMPARE(table->rowCount(), 8);
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(8));
    table->item(7, 2)->setText("tibial plateau");
    QCOMPARE(window_->labelPanel()->table().labels[7].name, std::string("tibial plateau"));
    // Paint, then hide: the pixel returns to grey.
    click(window_->toolPanel()->button("tool-brush"));
    SliceView* axial = window_->sliceView(0);
    drag(axial, {axial->widgetPoint(40, 40), axial->widgetPoint(44, 40)});
    const QRgb shown = axial->displayedPixel(42, 40);
    QVERIFY(qRed(shown) != qGreen(shown) || qGreen(shown) != qBlue(shown));
    // Recolour (what the colour dialog's choice does) and opacity.
    window_->labelPanel()->setColour(7, QColor(0, 255, 0));
    const QRgb green = axial->displayedPixel(42, 40);
    QVERIFY(qGreen(green) > qRed(green) + 60 && qGreen(green) > qBlue(green) + 60);
    auto* opacity = qobject_cast<QSpinBox*>(table->cellWidget(7, 3));
    opacity->setValue(20);
    const QRgb faint = axial->displayedPixel(42, 40);
    QVERIFY(qGreen(faint) - qRed(faint) < qGreen(green) - qRed(green));
    table->item(7, 0)->setCheckState(Qt::Unchecked);
    const QRgb hidden = axial->displayedPixel(42, 40);
    QVERIFY(qRed(hidden) == qGreen(hidden) && qGreen(hidden) == qBlue(hidden));
  }

  // The label table and the thresholds are the document's, not the panels': an edit typed in a panel
  // is journalled at once, before the document keeps it; one the journal cannot take is taken back.
  void labelTableAndThresholdsAreJournalledAtOnce() {
    raise(window_.get(), "labels");
    auto* table = window_->labelPanel()->tableWidget();
    auto rename = [&](int row, const QString& name) {
      QTableWidgetItem* item = table->item(row, 2);
      const QPoint at = table->visualItemRect(item).center();
      QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, at);
      QTest::mouseDClick(table->viewport(), Qt::LeftButton, {}, at);
      QLineEdit* editor = nullptr;
      QTRY_VERIFY((editor = table->viewport()->findChild<QLineEdit*>()) && editor->isVisible());
      QTest::keyClick(editor, Qt::Key_A, Qt::ControlModifier);
      QTest::keyClicks(editor, name);
      QTest::keyClick(editor, Qt::Key_Return);  // the delegate commits on the next turn of the event loop
      QTRY_VERIFY(!editor->isVisible());
    };
    auto journalled = [&](const std::string& key) {  // the newest "set" record of a key
      auto read = document::Journal((fixture_->session->path() / "journal.jsonl").string()).read();
      if (read)
        for (auto r = read->records.rbegin(); r != read->records.rend(); ++r)
          if (r->value("key", "") == key) return r->at("value");
      return nlohmann::json();
    };
    rename(5, "left tibia");
    QTRY_COMPARE(table->item(5, 2)->text(), QString("left tibia"));
    QCOMPARE(window_->document().settings().labels.find(6)->name, std::string("left tibia"));
    QVERIFY(journalled("labels").dump().find("left tibia") != std::string::npos);
    // A threshold typed into its box.
    raise(window_.get(), "intensity-region");
    auto* lower = window_->findChild<QDoubleSpinBox*>("region-lower");
    lower->setFocus();
    QTest::keyClick(lower, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(lower, "250");
    QTest::keyClick(lower, Qt::Key_Return);
    QCOMPARE(window_->document().settings().region.lower, 250.0);
    QCOMPARE(window_->regionParams().lower, 250.0);
    QCOMPARE(journalled("region").value("lower", 0.0), 250.0);
    // The journal's place taken by a folder: the next rename cannot be journalled and is taken back.
    const auto journal = fixture_->session->path() / "journal.jsonl";
    std::filesystem::remove(journal);
    std::filesystem::create_directory(journal);
    raise(window_.get(), "labels");
    rename(6, "left fibula");
    QTRY_VERIFY(window_->statusBar()->currentMessage().contains("journal cannot be written"));
    QCOMPARE(table->item(6, 2)->text(), QString("fibula"));
    QCOMPARE(window_->document().settings().labels.find(7)->name, std::string("fibula"));
    screenshot(window_.get(), "segmentation-label-rename-refused");
    std::filesystem::remove(journal);
  }

  void sphereBrushPaintsNeighbouringSlices() {
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("tool-brush"));
    window_->findChild<QCheckBox*>("brush-sphere")->setChecked(true);
    window_->toolPanel()->sizeBox()->setValue(5);
    SliceView* axial = window_->sliceView(0);
    const int64_t k = axial->slice();
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(50, 50).toPoint());
    const image::LabelVolume& l = *window_->labels();
    QVERIFY(l.at(50, 50, k) != 0 && l.at(50, 50, k + 2) != 0 && l.at(50, 50, k - 2) != 0);
    QCOMPARE(l.at(50, 50, k + 3), uint8_t(0));
    QCOMPARE(count(l, l.at(50, 50, k)), int64_t(segmentation::brushVoxels(l.geom, {50, 50, k}, 2, {5, false, true, true}).size()));
  }

  // Two bones' rings drawn with the brush, each with a speck far away: Fill holes and Keep largest,
  // clicked in a row, fill both rings and take both specks (one job after the other, each one
  // undoable); with "active label only" checked they touch the active label alone.
  void holeFillingAndLargestComponentAreUndoableActions() {
    SliceView* axial = window_->sliceView(0);
    click(window_->toolPanel()->button("tool-brush"));
    window_->toolPanel()->sizeBox()->setValue(3);
    window_->labelPanel()->setActiveLabel(7);
    drag(axial, ringAround(axial, 100, 100, 10));
    drag(axial, {axial->widgetPoint(120, 10)});
    window_->labelPanel()->setActiveLabel(6);
    drag(axial, ringAround(axial, 50, 50, 15));
    drag(axial, {axial->widgetPoint(10, 10)});
    const int64_t ringVoxels = count(*window_->labels(), 6), otherRing = count(*window_->labels(), 7);
    const int64_t k = axial->slice();
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("fill-holes"));
    click(window_->toolPanel()->button("keep-largest"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QVERIFY(count(*window_->labels(), 6) > ringVoxels + 400);  // the inside, about pi 14^2
    QVERIFY(count(*window_->labels(), 7) > otherRing + 150);   // about pi 9^2
    QCOMPARE(window_->labels()->at(10, 10, k), uint8_t(0));
    QCOMPARE(window_->labels()->at(120, 10, k), uint8_t(0));
    window_->undoStack()->undo();
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), 6), ringVoxels);
    QCOMPARE(count(*window_->labels(), 7), otherRing);
    auto* activeOnly = window_->toolPanel()->findChild<QCheckBox*>("cleanup-active-only");
    QVERIFY(activeOnly && !activeOnly->isChecked());
    click(activeOnly);
    click(window_->toolPanel()->button("fill-holes"));
    click(window_->toolPanel()->button("keep-largest"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QVERIFY(count(*window_->labels(), 6) > ringVoxels + 400);
    QCOMPARE(window_->labels()->at(10, 10, k), uint8_t(0));
    QCOMPARE(count(*window_->labels(), 7), otherRing);  // the other bone as it was, speck and all
    QCOMPARE(window_->labels()->at(120, 10, k), uint8_t(7));
    QVERIFY(window_->state().edits.back()["from"]["stages"][0]["params"]["labels"] == nlohmann::json::array({6}));
    click(activeOnly);
  }

  // Solidify on a hollow shaft drawn with the brush over five slices: the shaft's inside is filled (a
  // job off the GUI thread), the wall stays, and one undo takes it back.
  void solidifyFillsAHollowShaftAndIsUndoable() {
    window_->labelPanel()->setActiveLabel(6);
    drawHollowShaft();
    const int64_t wall = count(*window_->labels(), 6);
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("solidify"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    const int64_t solid = count(*window_->labels(), 6);
    QVERIFY2(solid > wall + 5 * 400, qPrintable(QString("%1 -> %2").arg(wall).arg(solid)));  // the inside, about pi 14^2 a slice
    QCOMPARE(window_->labels()->at(64, 64, 42), uint8_t(6));
    QCOMPARE(window_->labels()->at(64, 64, 46), uint8_t(0));  // not past the shaft's end
    screenshot(window_.get(), "segmentation-solidify");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), 6), wall);
  }

  // The rim: the phantom tibia's cortex labelled but for a window 70 degrees wide along its length,
  // where the scan shows the cortex the label left out. With the rim typed to 0 the marrow stays
  // open behind the window (wider than the wrap bridges); with 10 mm the scan's cortex closes the
  // shell and the marrow is filled.
  void solidifysRimClosesTheCortexTheLabelLeftOut() {
    const auto ph = phantom::makeLimbPhantom({});
    const auto& g = ph.truth.geom;
    image::LabelVolume open = *window_->labels();
    for (int64_t k = 0; k < g.dims[2]; ++k) {
      double cx = 0, cy = 0, n = 0;
      for (int64_t j = 0; j < g.dims[1]; ++j)
        for (int64_t i = 0; i < g.dims[0]; ++i)
          if (ph.truth.at(i, j, k) == phantom::kTibiaLabel) cx += double(i), cy += double(j), n += 1;
      cx /= n, cy /= n;
      for (int64_t j = 0; j < g.dims[1]; ++j)
        for (int64_t i = 0; i < g.dims[0]; ++i) {
          const bool window = std::abs(std::atan2(double(j) - cy, double(i) - cx)) < 35 * M_PI / 180;
          if (ph.truth.at(i, j, k) == phantom::kTibiaLabel && ph.scan.at(i, j, k) >= 650 && !window)
            open.at(i, j, k) = phantom::kTibiaLabel;
        }
    }
    window_->commitLabelEdit(segmentation::LabelDelta::between(*window_->labels(), open), false, "tibia cortex");
    setLowerThreshold(650);  // the rim's voxels: as bright as the bone threshold
    raise(window_.get(), "labels");
    window_->labelPanel()->setActiveLabel(phantom::kTibiaLabel);
    const int64_t cortex = count(*window_->labels(), phantom::kTibiaLabel);
    typeIntoSpinBox(window_->toolPanel(), "solidify-rim", 0);
    click(window_->toolPanel()->button("solidify"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    const int64_t withoutRim = count(*window_->labels(), phantom::kTibiaLabel);
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), cortex);
    typeIntoSpinBox(window_->toolPanel(), "solidify-rim", 10);
    click(window_->toolPanel()->button("solidify"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    const int64_t withRim = count(*window_->labels(), phantom::kTibiaLabel);
    int64_t truth = 0, wrong = 0;
    for (size_t o = 0; o < ph.truth.data.size(); ++o) {
      truth += ph.truth.data[o] == phantom::kTibiaLabel;
      wrong += window_->labels()->data[o] == phantom::kTibiaLabel && ph.truth.data[o] != phantom::kTibiaLabel;
    }
    std::printf("phantom tibia, cortex with a window: %lld voxels, solidified %lld without the rim, %lld with (truth %lld, %lld outside it)\n",
                (long long)cortex, (long long)withoutRim, (long long)withRim, (long long)truth, (long long)wrong);
    QVERIFY2(withoutRim < cortex + (truth - cortex) / 2, "without the rim the marrow stays open behind the window");
    QVERIFY2(withRim > cortex + 9 * (truth - cortex) / 10, "with it the marrow is filled");
    QVERIFY(wrong < truth / 50);
    goToAxialSlice(40);
    screenshot(window_.get(), "segmentation-solidify-rim");
  }

  // Trim edges: the phantom tibia labelled with a halo one voxel wide around it (what a threshold
  // low enough for a dim cortex takes: the phantom's blurred edge reads about a quarter of the way
  // from the soft tissue to the cortex there, its surface voxels three quarters); with 0.4 typed in,
  // Trim edges takes the halo off and leaves the bone; with 0 it trims nothing and says so; undo
  // brings the halo back.
  void trimEdgesTakesTheHaloOffAndLeavesTheBone() {
    const auto ph = phantom::makeLimbPhantom({});
    const auto& g = ph.truth.geom;
    image::LabelVolume haloed = *window_->labels();
    int64_t halo = 0, truth = 0;
    for (int64_t k = 0; k < g.dims[2]; ++k)
      for (int64_t j = 1; j + 1 < g.dims[1]; ++j)
        for (int64_t i = 1; i + 1 < g.dims[0]; ++i) {
          const bool in = ph.truth.at(i, j, k) == phantom::kTibiaLabel;
          const bool beside = ph.truth.at(i, j, k) == 0 &&
                              (ph.truth.at(i - 1, j, k) == phantom::kTibiaLabel || ph.truth.at(i + 1, j, k) == phantom::kTibiaLabel ||
                               ph.truth.at(i, j - 1, k) == phantom::kTibiaLabel || ph.truth.at(i, j + 1, k) == phantom::kTibiaLabel);
          truth += in;
          halo += beside;
          haloed.at(i, j, k) = in || beside ? phantom::kTibiaLabel : 0;
        }
    window_->commitLabelEdit(segmentation::LabelDelta::between(*window_->labels(), haloed), false, "tibia with a halo");
    raise(window_.get(), "labels");
    auto* scroll = qobject_cast<QScrollArea*>(window_->findChild<QDockWidget*>("labels")->widget());
    QVERIFY(scroll);
    scroll->ensureWidgetVisible(window_->toolPanel()->button("trim-edges"));  // scrolled to, as a user does
    const int64_t before = count(*window_->labels(), phantom::kTibiaLabel);
    typeIntoSpinBox(window_->toolPanel(), "trim-fraction", 0);
    click(window_->toolPanel()->button("trim-edges"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    QTRY_VERIFY(window_->statusBar()->currentMessage().contains("nothing to trim"));
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), before);
    typeIntoSpinBox(window_->toolPanel(), "trim-fraction", 0.4);
    click(window_->toolPanel()->button("trim-edges"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    int64_t haloLeft = 0, boneLost = 0;
    for (size_t o = 0; o < ph.truth.data.size(); ++o) {
      const bool labelled = window_->labels()->data[o] == phantom::kTibiaLabel;
      haloLeft += labelled && ph.truth.data[o] != phantom::kTibiaLabel;
      boneLost += !labelled && ph.truth.data[o] == phantom::kTibiaLabel;
    }
    std::printf("phantom tibia with a halo: %lld voxels (truth %lld, halo %lld); trimmed: %lld of the halo left, %lld of the bone lost\n",
                (long long)before, (long long)truth, (long long)halo, (long long)haloLeft, (long long)boneLost);
    QVERIFY(haloLeft < halo / 5);
    QVERIFY(boneLost < truth / 100);
    QVERIFY(window_->statusBar()->currentMessage().contains("trimmed"));
    goToAxialSlice(40);
    screenshot(window_.get(), "segmentation-trim-edges");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), before);
    // Against the tissues, the active label only: with another label active nothing changes; with the
    // tibia's, the voxels less than half bone go and the bone stays.
    auto* tissues = window_->toolPanel()->findChild<QCheckBox*>("trim-tissues");
    auto* activeOnly = window_->toolPanel()->findChild<QCheckBox*>("cleanup-active-only");
    QVERIFY(tissues && activeOnly);
    scroll->ensureWidgetVisible(activeOnly);
    for (QCheckBox* box : {tissues, activeOnly})
      click(box);
    QVERIFY(tissues->isChecked() && activeOnly->isChecked());
    typeIntoSpinBox(window_->toolPanel(), "trim-fraction", 0.5);
    window_->labelPanel()->setActiveLabel(phantom::kFibulaLabel);
    click(window_->toolPanel()->button("trim-edges"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    QTRY_VERIFY(window_->statusBar()->currentMessage().contains("nothing to trim"));
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), before);
    window_->labelPanel()->setActiveLabel(phantom::kTibiaLabel);
    click(window_->toolPanel()->button("trim-edges"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    haloLeft = boneLost = 0;
    for (size_t o = 0; o < ph.truth.data.size(); ++o) {
      const bool labelled = window_->labels()->data[o] == phantom::kTibiaLabel;
      haloLeft += labelled && ph.truth.data[o] != phantom::kTibiaLabel;
      boneLost += !labelled && ph.truth.data[o] == phantom::kTibiaLabel;
    }
    std::printf("against the tissues, the tibia only: %lld of the halo left, %lld of the bone lost\n", (long long)haloLeft,
                (long long)boneLost);
    QVERIFY(haloLeft < halo / 5);
    QVERIFY(boneLost < truth / 100);
    screenshot(window_.get(), "segmentation-trim-edges-tissues");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), before);
  }

  // File > Load reference labels: the phantom's truth, typed into the file dialog; the label panel
  // shows each label's Dice against it, and a brush stroke changes it.
  void referenceLabelsShowTheDicePerLabel() {
    test::TempDir d;
    const auto ph = phantom::makeLimbPhantom({});
    const std::string truth = d.file("truth.nii.gz");
    QVERIFY(io::writeLabelMap({ph.truth, segmentation::LabelTable::bones()}, truth));
    window_->labelPanel()->setActiveLabel(6);
    click(window_->toolPanel()->button("tool-brush"));
    SliceView* axial = window_->sliceView(0);
    const Index3 c = ph.tibiaBubbles.front().center;
    goToAxialSlice(c[2]);
    drag(axial, {axial->widgetPoint(double(c[0]) - 3, double(c[1])), axial->widgetPoint(double(c[0]) + 3, double(c[1]))});
    typeIntoNextFileDialog(QString::fromStdString(truth));
    chooseFromMenu(window_.get(), "File", "Load reference labels");
    auto* table = window_->labelPanel()->tableWidget();
    QTRY_VERIFY_WITH_TIMEOUT(!table->isColumnHidden(4) && window_->labelPanel()->dice().count(6), 10000);
    const double first = window_->labelPanel()->dice().at(6);
    QCOMPARE(first, *pipeline::dice(*window_->labels(), 6, ph.truth, 6));
    QVERIFY(first > 0 && first < 0.2);
    QVERIFY(window_->labelPanel()->dice().count(7));  // the fibula, in the reference only: 0
    QCOMPARE(table->item(5, 4)->text(), QString::number(first, 'f', 3));
    // A wider stroke inside the tibia: the overlap grows.
    window_->toolPanel()->sizeBox()->setValue(15);
    drag(axial, {axial->widgetPoint(double(c[0]) - 4, double(c[1])), axial->widgetPoint(double(c[0]) + 4, double(c[1]))});
    QTRY_VERIFY(window_->labelPanel()->dice().at(6) > first);
    // The cell shows what the stroke did: the Dice, and its change from before it.
    const double second = window_->labelPanel()->dice().at(6);
    QCOMPARE(table->item(5, 4)->text(), QString("%1 (+%2)").arg(second, 0, 'f', 3).arg(second - first, 0, 'f', 3));
    QVERIFY2(table->item(5, 4)->toolTip().contains(QString::number(first, 'f', 3) + " before the last edit"),
             qPrintable(table->item(5, 4)->toolTip()));
    QCOMPARE(table->item(6, 4)->text(), QString("0.000"));  // the fibula: no edit changed it
    raise(window_.get(), "labels");
    screenshot(window_.get(), "segmentation-reference-dice");
    // Ctrl+Z takes the stroke back, and the change with it.
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QTest::keyClick(window_.get(), Qt::Key_Z, Qt::ControlModifier);
    QTRY_COMPARE(window_->labelPanel()->dice().at(6), first);
    QCOMPARE(table->item(5, 4)->text(), QString("%1 (-%2)").arg(first, 0, 'f', 3).arg(second - first, 0, 'f', 3));
  }

  // Several bones in one run: a bubble placed while the tibia is the active label, one while the
  // fibula is; one Step grows both, each in its own label (they compete); Finish writes both in one
  // undoable edit. Split at joints then finds no two labels touching and says so.
  void bubblesOfTwoLabelsGrowTwoBonesInOneRun() {
    const auto ph = phantom::makeLimbPhantom({});
    setLowerThreshold(650);
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("tool-bubble"));
    SliceView* axial = window_->sliceView(0);
    const std::pair<const segmentation::Bubble*, uint8_t> seeds[] = {{&ph.tibiaBubbles[0], phantom::kTibiaLabel},
                                                                      {&ph.fibulaBubbles[0], phantom::kFibulaLabel}};
    for (const auto& [b, label] : seeds) {
      QTableWidget* table = window_->labelPanel()->tableWidget();  // a click on the bone's row
      QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, table->visualRect(table->model()->index(label - 1, 1)).center());
      QCOMPARE(window_->labelPanel()->activeLabel(), label);
      goToAxialSlice(b->center[2]);
      QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b->center[0]), double(b->center[1])).toPoint());
    }
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QCOMPARE(window_->bubbles()[0].label, phantom::kTibiaLabel);
    QCOMPARE(window_->bubbles()[1].label, phantom::kFibulaLabel);
    QVERIFY(window_->snakePanel()->bubbleList()->item(1)->text().contains("label 7"));
    raise(window_.get(), "snake");
    window_->snakePanel()->findChild<QSpinBox*>()->setValue(60);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 60, 30000);
    const auto& mask = *window_->snakeRunner()->latest().mask;
    QVERIFY(count(mask, phantom::kTibiaLabel) > 100);
    QVERIFY(count(mask, phantom::kFibulaLabel) > 20);
    screenshot(window_.get(), "segmentation-two-labels-snake");
    const auto undoBefore = window_->undoStack()->count();
    click(window_->snakePanel()->finishButton());
    const int64_t tibia = count(*window_->labels(), phantom::kTibiaLabel), fibula = count(*window_->labels(), phantom::kFibulaLabel);
    qInfo("one run: tibia %lld voxels, fibula %lld", (long long)tibia, (long long)fibula);
    QCOMPARE(tibia, count(mask, phantom::kTibiaLabel));
    QCOMPARE(fibula, count(mask, phantom::kFibulaLabel));
    QCOMPARE(window_->undoStack()->count(), undoBefore + 1);
    // Each bone in its own label, where the truth has it.
    int64_t inFibula = 0, inTibia = 0;
    for (size_t o = 0; o < ph.truth.data.size(); ++o) {
      inFibula += window_->labels()->data[o] == phantom::kFibulaLabel && ph.truth.data[o] == phantom::kFibulaLabel;
      inTibia += window_->labels()->data[o] == phantom::kFibulaLabel && ph.truth.data[o] == phantom::kTibiaLabel;
    }
    QVERIFY(inFibula > fibula * 9 / 10);
    QCOMPARE(inTibia, int64_t(0));
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("split-joints"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QTRY_VERIFY(window_->statusBar()->currentMessage().contains("No two labels touch"));
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel), tibia);
    screenshot(window_.get(), "segmentation-two-labels-finished");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), phantom::kTibiaLabel) + count(*window_->labels(), phantom::kFibulaLabel), int64_t(0));
  }

  // Classification (issue 14): on a leg whose artery is as bright as the cortex, the thresholds call
  // the artery bone; a few strokes of bone and not bone painted with the mouse train a forest whose
  // map does not, and the snake grown on that map stays out of the artery.
  void classifierStrokesKeepTheSnakeOutOfABrightArtery() {
    phantom::LimbPhantomParams params;
    params.vesselHu = 1300;
    const auto ph = phantom::makeLimbPhantom(params);
    window_->setScan(phantom::phantomScan(params));
    setLowerThreshold(650);
    auto* show = window_->findChild<QCheckBox*>("region-show");
    click(show);
    QVERIFY(show->isChecked());
    raise(window_.get(), "intensity-region");
    SliceView* axial = window_->sliceView(0);
    goToAxialSlice(50);
    const QRgb byThreshold = axial->displayedPixel(38, 68);  // the artery's centre
    QVERIFY(qRed(byThreshold) > qGreen(byThreshold) + 60);     // red: taken for bone
    auto* panel = window_->classifierPanel();
    click(panel->button("paint-bone"));
    QCOMPARE(axial->tool(), SliceTool::Brush);
    QCOMPARE(window_->labelPanel()->activeLabel(), phantom::kTibiaLabel);
    window_->toolPanel()->sizeBox()->setValue(3);
    const int64_t strokeSlices[] = {20, 45, 70};
    for (int64_t k : strokeSlices) {  // around the cortex, 1.5 voxels inside the tibia's outline
      goToAxialSlice(k);
      int64_t lo[2] = {1 << 20, 1 << 20}, hi[2] = {-1, -1};
      for (int64_t j = 0; j < ph.truth.geom.dims[1]; ++j)
        for (int64_t i = 0; i < ph.truth.geom.dims[0]; ++i)
          if (ph.truth.at(i, j, k) == phantom::kTibiaLabel) {
            lo[0] = std::min(lo[0], i), hi[0] = std::max(hi[0], i), lo[1] = std::min(lo[1], j), hi[1] = std::max(hi[1], j);
          }
      const double cu = (lo[0] + hi[0]) / 2.0, cv = (lo[1] + hi[1]) / 2.0, ru = (hi[0] - lo[0]) / 2.0 - 1.5, rv = (hi[1] - lo[1]) / 2.0 - 1.5;
      std::vector<QPointF> ring;
      for (int a = 0; a <= 72; ++a) ring.push_back(axial->widgetPoint(cu + ru * std::cos(a * M_PI / 36), cv + rv * std::sin(a * M_PI / 36)));
      drag(axial, ring);
    }
    click(panel->button("paint-not-bone"));
    const uint8_t notBone = window_->labelPanel()->activeLabel();
    QCOMPARE(window_->labelPanel()->table().find(notBone)->name, std::string("not bone"));
    window_->toolPanel()->sizeBox()->setValue(6);  // over the whole artery
    for (int64_t k : strokeSlices) {  // on the artery, in the muscle and the marrow
      goToAxialSlice(k);
      drag(axial, {axial->widgetPoint(37, 68), axial->widgetPoint(39, 68)});
      drag(axial, {axial->widgetPoint(26, 50), axial->widgetPoint(34, 50)});
      drag(axial, {axial->widgetPoint(48, 46), axial->widgetPoint(55, 46)});
    }
    QVERIFY(count(*window_->labels(), notBone) > 40);
    click(panel->button("classifier-train"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy() && window_->classifiedMap(), 20000);
    QCOMPARE(panel->sourceBox()->currentIndex(), 1);  // the snake now runs on the classifier
    QVERIFY(window_->document().settings().classifier.use);
    QCOMPARE(window_->document().settings().classifier.model.trees.size(), size_t(8));
    // The map: the artery is not bone, the cortex is; shown on a slice without strokes.
    const auto& map = *window_->classifiedMap();
    int64_t artery = 0, arteryBone = 0, cortex = 0, cortexBone = 0;
    for (size_t o = 0; o < map.data.size(); ++o) {
      if (ph.vessel.data[o]) {
        ++artery;
        arteryBone += map.data[o] > 0;
      } else if (ph.truth.data[o] == phantom::kTibiaLabel && ph.scan.data[o] > 600) {
        ++cortex;
        cortexBone += map.data[o] > 0;
      }
    }
    qInfo("classifier from %lld stroke voxels: %.1f%% of the artery and %.1f%% of the cortex called bone",
          (long long)(count(*window_->labels(), notBone) + count(*window_->labels(), phantom::kTibiaLabel)),
          100.0 * double(arteryBone) / double(artery), 100.0 * double(cortexBone) / double(cortex));
    QVERIFY(arteryBone < artery / 10);
    QVERIFY(cortexBone > cortex * 8 / 10);
    goToAxialSlice(50);
    const QRgb byForest = axial->displayedPixel(38, 68);
    QVERIFY(qRed(byForest) < qGreen(byForest) + 20);  // grey now
    screenshot(window_.get(), "segmentation-classifier-overlay");
    // The snake, from a bubble in the tibia's cortex, grows on the forest's map.
    click(panel->button("paint-bone"));  // the tibia is the active label again
    click(window_->toolPanel()->button("tool-bubble"));
    const segmentation::Bubble& seed = ph.tibiaBubbles[6];
    goToAxialSlice(seed.center[2]);
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(seed.center[0]), double(seed.center[1])).toPoint());
    QCOMPARE(window_->bubbles().size(), size_t(1));
    raise(window_.get(), "snake");
    window_->snakePanel()->findChild<QSpinBox*>()->setValue(80);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 80, 30000);
    const image::LabelVolume grown = snakeMask(window_.get(), 1);
    int64_t inArtery = 0;
    for (size_t o = 0; o < grown.data.size(); ++o) inArtery += grown.data[o] && ph.vessel.data[o];
    QCOMPARE(inArtery, int64_t(0));
    QVERIFY(count(grown, 1) > 2000);
    screenshot(window_.get(), "segmentation-classifier-snake");
    click(window_->snakePanel()->finishButton());
    // The session's recipe classifies with the model the training made, then runs the snake.
    auto recipe = window_->sessionRecipe();
    QVERIFY(recipe);
    const auto* classify = recipe->recipe.find<segmentation::ClassifyParams>();
    QVERIFY(classify && nlohmann::json(classify->model) == nlohmann::json(window_->document().settings().classifier.model));
    QVERIFY(!recipe->recipe.find<segmentation::IntensityRegionParams>());
    // The not-bone strokes go in one undoable edit.
    raise(window_.get(), "intensity-region");
    const int64_t strokes = count(*window_->labels(), notBone);
    click(panel->button("classifier-clear"));
    QCOMPARE(count(*window_->labels(), notBone), int64_t(0));
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), notBone), strokes);
  }

  // Split above the crosshair: a shaft painted over five slices, cut at the middle one into a new label
  // (as a femur from a tibia at the knee); one undo joins it again.
  void splitAboveTheCrosshairMakesANewLabel() {
    window_->labelPanel()->setActiveLabel(6);
    SliceView* axial = window_->sliceView(0);
    click(window_->toolPanel()->button("tool-brush"));
    for (int64_t k = 40; k < 45; ++k) {
      goToAxialSlice(k);
      drag(axial, {axial->widgetPoint(60, 64), axial->widgetPoint(68, 64)});
    }
    const int64_t painted = count(*window_->labels(), 6);
    goToAxialSlice(42);
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("split-above"));
    QCOMPARE(window_->labelPanel()->tableWidget()->rowCount(), 8);
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(8));
    QCOMPARE(window_->labels()->at(64, 64, 43), uint8_t(8));
    QCOMPARE(window_->labels()->at(64, 64, 42), uint8_t(6));
    QCOMPARE(count(*window_->labels(), 6) + count(*window_->labels(), 8), painted);
    QCOMPARE(window_->document().settings().labels.labels.size(), size_t(8));  // the new label, journalled
    QTest::qWait(100);  // the label list's replaced cell widgets go on the next turn of the event loop
    screenshot(window_.get(), "segmentation-split-above");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), 6), painted);
  }

  // Merge into: one bone painted as two labels (as suggested bubbles may give a long bone), each with a
  // bubble; the second picked in the list, merged into the first from the button's menu: its voxels and
  // its bubble are the first's, in one undo step.
  void mergeIntoJoinsTwoLabelsOfOneBone() {
    SliceView* axial = window_->sliceView(0);
    raise(window_.get(), "labels");
    QTableWidget* list = window_->labelPanel()->tableWidget();
    auto pickRow = [&](uint8_t value) {
      const auto& labels = window_->labelPanel()->table().labels;
      const int row = int(std::find_if(labels.begin(), labels.end(), [&](const auto& l) { return l.value == value; }) - labels.begin());
      QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, list->visualItemRect(list->item(row, 2)).center());
      QCOMPARE(window_->labelPanel()->activeLabel(), value);
    };
    click(window_->toolPanel()->button("tool-brush"));
    for (const uint8_t label : {uint8_t(6), uint8_t(7)}) {
      pickRow(label);
      for (int64_t k = label == 6 ? 40 : 43; k < (label == 6 ? 43 : 46); ++k) {
        goToAxialSlice(k);
        drag(axial, {axial->widgetPoint(60, 64), axial->widgetPoint(68, 64)});
      }
    }
    const int64_t six = count(*window_->labels(), 6), seven = count(*window_->labels(), 7);
    QVERIFY(six > 0 && seven > 0);
    const std::vector<segmentation::Bubble> placed{{{64, 64, 41}, 2.0, 6}, {{64, 64, 44}, 2.0, 7}};
    window_->setBubbles(placed, -1);
    auto* merge = window_->labelPanel()->mergeButton();
    QVERIFY(merge && !merge->toolTip().isEmpty());
    // The menu lists every other label; clicking tibia merges the active fibula into it.
    QStringList offered;
    QTimer::singleShot(0, this, [&] {
      QTRY_VERIFY(qobject_cast<QMenu*>(QApplication::activePopupWidget()));
      auto* menu = qobject_cast<QMenu*>(QApplication::activePopupWidget());
      QAction* tibia = nullptr;
      for (QAction* a : menu->actions()) {
        offered << a->text();
        if (a->text() == "tibia") tibia = a;
      }
      if (!tibia) {  // the checks below fail, and the menu does not hang the test
        menu->close();
        return;
      }
      QTest::qWait(50);
      screenshot(menu, "segmentation-merge-menu");
      QTest::mouseClick(menu, Qt::LeftButton, {}, menu->actionGeometry(tibia).center());
    });
    click(merge);
    QTRY_VERIFY_WITH_TIMEOUT(!QApplication::activePopupWidget(), 5000);
    QVERIFY(!offered.contains("fibula") && offered.contains("femur"));
    QCOMPARE(count(*window_->labels(), 7), int64_t(0));
    QCOMPARE(count(*window_->labels(), 6), six + seven);
    QCOMPARE(window_->bubbles()[1].label, uint8_t(6));
    QCOMPARE(window_->bubbles()[0], placed[0]);
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(6));
    QCOMPARE(window_->undoStack()->undoText(), QString("Merge fibula into tibia"));
    goToAxialSlice(44);
    QTest::qWait(100);
    screenshot(window_.get(), "segmentation-merged-labels");
    // One Ctrl+Z brings back both the voxels and the bubble; Ctrl+Shift+Z merges them again.
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QTest::keyClick(axial, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(count(*window_->labels(), 7), seven);
    QCOMPARE(count(*window_->labels(), 6), six);
    QCOMPARE(window_->bubbles(), placed);
    QTest::keyClick(axial, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(count(*window_->labels(), 7), int64_t(0));
    QCOMPARE(window_->bubbles()[1].label, uint8_t(6));
  }

  // Suggest bubbles: one in each bone of the phantom, each inside its bone and with a label of its own,
  // added to the list; a bone that holds a bubble gets none; unticked, every bubble the active label.
  void suggestBubblesPlacesOneInEachBone() {
    raise(window_.get(), "snake");
    window_->setBubbles({}, -1);
    auto* suggest = window_->snakePanel()->findChild<QPushButton*>("suggest-bubbles");
    auto* perBone = window_->snakePanel()->findChild<QCheckBox*>("suggest-label-per-bone");
    QVERIFY(perBone && perBone->isChecked());
    const uint8_t active = window_->labelPanel()->activeLabel();
    const size_t labels = window_->labelPanel()->table().labels.size();
    const auto ph = phantom::makeLimbPhantom({});
    window_->moveCursor(ph.tibiaBubbles[0].center);  // the bone under the crosshair takes the active label
    click(suggest);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy() && window_->bubbles().size() >= 2, 10000);
    const auto b = window_->bubbles();
    // The tibia's with the active label, the fibula's with a new one.
    std::set<uint8_t> fibula;
    for (const auto& one : b) {
      const uint8_t bone = ph.truth.at(one.center[0], one.center[1], one.center[2]);
      QVERIFY(bone == phantom::kTibiaLabel || bone == phantom::kFibulaLabel);
      QCOMPARE(one.label == active, bone == phantom::kTibiaLabel);
      if (bone == phantom::kFibulaLabel) fibula.insert(one.label);
    }
    QCOMPARE(fibula.size(), size_t(1));
    QCOMPARE(window_->labelPanel()->table().labels.size(), labels + 1);
    QVERIFY(window_->labelPanel()->table().find(*fibula.begin()));
    QCOMPARE(window_->labelPanel()->activeLabel(), active);
    QCOMPARE(window_->selectedBubble(), 0);
    goToAxialSlice(b[0].center[2]);
    screenshot(window_.get(), "segmentation-suggested-bubbles");
    // Again: every bone holds a bubble now.
    click(suggest);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QCOMPARE(window_->bubbles().size(), b.size());
    QVERIFY(window_->statusBar()->currentMessage().contains("No unseeded bone"));
    // The fibula's bubble given the active label: picked in the list, then the button; undoable.
    const int fibulaRow = int(std::find_if(b.begin(), b.end(), [&](const auto& one) { return one.label != active; }) - b.begin());
    QListWidget* list = window_->snakePanel()->bubbleList();
    QTest::mouseClick(list->viewport(), Qt::LeftButton, {}, list->visualItemRect(list->item(fibulaRow)).center());
    QCOMPARE(window_->selectedBubble(), fibulaRow);
    click(window_->snakePanel()->findChild<QPushButton*>("bubble-active-label"));
    QCOMPARE(window_->bubbles()[size_t(fibulaRow)].label, active);
    window_->undoStack()->undo();
    QCOMPARE(window_->bubbles()[size_t(fibulaRow)].label, b[size_t(fibulaRow)].label);
    // Ctrl+Z takes the suggestion back whole: its bubbles and the table's line it added; Ctrl+Shift+Z
    // brings both back.
    SliceView* axial = window_->sliceView(0);
    window_->activateWindow();  // shortcuts go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QCOMPARE(window_->undoStack()->undoText(), QString("Suggest bubbles"));
    QTest::keyClick(axial, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window_->bubbles().empty());
    QCOMPARE(window_->labelPanel()->table().labels.size(), labels);
    QVERIFY(!window_->labelPanel()->table().find(*fibula.begin()));
    QCOMPARE(window_->document().settings().labels, window_->labelPanel()->table());
    QCOMPARE(window_->labelPanel()->activeLabel(), active);
    QTest::keyClick(axial, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QCOMPARE(window_->bubbles(), b);
    QCOMPARE(window_->labelPanel()->table().labels.size(), labels + 1);
    QVERIFY(window_->labelPanel()->table().find(*fibula.begin()));
    QCOMPARE(window_->document().settings().labels, window_->labelPanel()->table());
    // One label for all.
    click(perBone);
    QVERIFY(!perBone->isChecked());
    window_->setBubbles({}, -1);
    click(suggest);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy() && window_->bubbles().size() >= 2, 10000);
    for (const auto& one : window_->bubbles()) QCOMPARE(one.label, active);
    click(perBone);
    // The crosshair on the fibula: the fibula's bubble takes the active label, the tibia's a new one.
    window_->setBubbles({}, -1);
    window_->moveCursor(ph.fibulaBubbles[0].center);
    click(suggest);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy() && window_->bubbles().size() >= 2, 10000);
    for (const auto& one : window_->bubbles())
      QCOMPARE(one.label == active, ph.truth.at(one.center[0], one.center[1], one.center[2]) == phantom::kFibulaLabel);
  }

  void presetLoadsFilterChainThresholdsAndSnakeForces() {
    QVERIFY(window_->applyPreset("femur"));
    const auto& chain = window_->filterPanel()->chain();
    QVERIFY(!chain.empty());
    QCOMPARE(window_->snakePanel()->params().propagation, 3.0);  // Table 9.7: femur 3
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(4));
    QVERIFY(window_->applyPreset("tibia"));
    QCOMPARE(window_->snakePanel()->params().propagation, 1.0);
    QCOMPARE(window_->snakePanel()->params().curvature, 0.2);
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(6));
    QVERIFY(std::holds_alternative<image::AnisoParams>(window_->filterPanel()->chain().front()));
    QCOMPARE(std::get<image::AnisoParams>(window_->filterPanel()->chain().front()).iterations, 10);
    // The advanced mode shows every weight and exponent of the same parameters.
    window_->snakePanel()->modeBox()->setCurrentIndex(1);
    auto* exponent = qobject_cast<QDoubleSpinBox*>(window_->snakePanel()->advancedForm()->field("curvature_exponent"));
    QVERIFY(exponent);
    exponent->setValue(1.0);
    QCOMPARE(window_->snakePanel()->params().curvatureExponent, 1.0);
    QCOMPARE(window_->snakePanel()->params().curvature, 0.2);
  }

  // Clean up as the preset: disabled until a preset is chosen; then the tibia's solidify and
  // components in one click and one undoable edit: a hollow shaft drawn with the brush is filled and
  // a speck beside it goes.
  void cleanUpAsThePresetRunsItsStagesInOneEdit() {
    QPushButton* cleanup = window_->toolPanel()->button("preset-cleanup");
    QVERIFY(cleanup && !cleanup->isEnabled());
    QVERIFY(window_->applyPreset("tibia"));
    QVERIFY(cleanup->isEnabled());
    QVERIFY2(cleanup->toolTip().contains("solidify, components"), qPrintable(cleanup->toolTip()));
    drawHollowShaft();
    SliceView* axial = window_->sliceView(0);
    drag(axial, {axial->widgetPoint(10, 10)});
    const uint8_t tibia = window_->labelPanel()->activeLabel();
    const int64_t drawn = count(*window_->labels(), tibia);
    const int edits = window_->undoStack()->count();
    raise(window_.get(), "labels");
    click(cleanup);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QCOMPARE(window_->undoStack()->count(), edits + 1);
    QCOMPARE(window_->labels()->at(64, 64, 42), tibia);  // the shaft's inside
    QCOMPARE(window_->labels()->at(10, 10, 44), uint8_t(0));  // the speck
    QVERIFY(window_->statusBar()->currentMessage().contains("clean-up changed"));
    screenshot(window_.get(), "segmentation-clean-up-as-the-preset");
    window_->undoStack()->undo();
    QCOMPARE(count(*window_->labels(), tibia), drawn);
  }

  // A preset names the labels no voxel or bubble carries yet: after the neck's, value 1 is the left
  // clavicle in the label list; a value already painted keeps the name it was painted as.
  void aPresetNamesTheLabelsNoVoxelCarriesYet() {
    window_->labelPanel()->setActiveLabel(2);
    click(window_->toolPanel()->button("tool-brush"));
    SliceView* axial = window_->sliceView(0);
    drag(axial, {axial->widgetPoint(20, 20)});
    QVERIFY(window_->applyPreset("neck-shoulder"));
    const auto& table = window_->labelPanel()->table();
    QCOMPARE(QString::fromStdString(table.find(1)->name), QString("clavicle left"));
    QCOMPARE(QString::fromStdString(table.find(2)->name), QString("radius"));  // painted before
    QCOMPARE(QString::fromStdString(table.find(23)->name), QString("rib right 3"));
    auto* list = window_->findChild<QDockWidget*>("labels")->findChild<QTableWidget*>();
    QVERIFY(list);
    QStringList names;
    for (int r = 0; r < list->rowCount(); ++r) names << list->item(r, 2)->text();
    QVERIFY2(names.contains("clavicle left") && names.contains("radius") && !names.contains("humerus"), qPrintable(names.join(", ")));
    raise(window_.get(), "labels");
    screenshot(window_.get(), "segmentation-preset-names-labels");
  }

  // A preset's clean-up is what the buttons run: the spine's Solidify (no per-slice fill) leaves a
  // ring's inside open, as a vertebra's spinal canal must stay; the tibia's fills it, the marrow.
  // Both chosen with the keyboard in the Preset box.
  void aPresetsSolidifyIsWhatTheButtonRuns() {
    auto* preset = window_->findChild<QDockWidget*>("intensity-region")->findChild<QComboBox*>();
    QVERIFY(preset);
    preset->setFocus();
    QTest::keyClicks(preset, "spi");
    QTRY_COMPARE(preset->currentText(), QString("spine"));
    auto* rim = window_->toolPanel()->findChild<QDoubleSpinBox*>("solidify-rim");
    QVERIFY(rim);
    QCOMPARE(rim->value(), 0.0);
    QVERIFY(!window_->toolPanel()->solidifyParams(1).sliceFill);
    drawHollowShaft();
    const uint8_t label = window_->labelPanel()->activeLabel();
    const int64_t wall = count(*window_->labels(), label);
    raise(window_.get(), "labels");
    click(window_->toolPanel()->button("solidify"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    QCOMPARE(window_->labels()->at(64, 64, 42), uint8_t(0));  // the canal stays open
    std::printf("a ring on five slices, %lld voxels: the spine's solidify %lld", (long long)wall,
                (long long)count(*window_->labels(), label));
    window_->undoStack()->undo();
    QTest::qWait(QApplication::keyboardInputInterval() + 100);  // a new keyboard search, not "spit"
    preset->setFocus();
    QTest::keyClick(preset, Qt::Key_T);
    QTRY_COMPARE(preset->currentText(), QString("tibia"));
    QCOMPARE(rim->value(), 10.0);
    window_->labelPanel()->setActiveLabel(label);
    click(window_->toolPanel()->button("solidify"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 10000);
    std::printf(", the tibia's %lld\n", (long long)count(*window_->labels(), label));
    QCOMPARE(window_->labels()->at(64, 64, 42), label);  // the marrow filled
  }

  void filterPreviewSplitsTheSliceAndApplyIsUndoable() {
    auto* panel = window_->filterPanel();
    panel->setChain({image::MedianParams{7, image::Plane::Sagittal}});
    SliceView* sagittal = window_->sliceView(1);
    panel->findChild<QComboBox*>("filter-preview")->setCurrentIndex(2);  // split
    QTRY_VERIFY_WITH_TIMEOUT(sagittal->previewMode() == widgets::PreviewMode::Split, 5000);
    screenshot(window_.get(), "segmentation-filter-preview-split");
    // Changing a parameter in the form refreshes the preview (debounced, off the GUI thread).
    auto* size = qobject_cast<QSpinBox*>(panel->form()->field("size"));
    QVERIFY(size);
    size->setValue(3);
    QCOMPARE(std::get<image::MedianParams>(panel->chain().front()).size, 3);
    const auto before = *window_->volume();
    for (auto* b : panel->findChildren<QPushButton*>())
      if (b->text() == "Apply to volume") click(b);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    QVERIFY(window_->volume()->data != before.data);
    QCOMPARE(window_->state().edits.back()["op"].get<std::string>(), std::string("filter"));
    window_->undoStack()->undo();
    QVERIFY(window_->volume()->data == before.data);
  }

  void jointGapsFromTheAddMenuOpenTheSpaceBetweenTwoBones() {
    window_->setScan(test::jointScan());
    auto* panel = window_->filterPanel();
    raise(window_.get(), "filters");
    emptyTheChain(panel);
    addFromTheMenu(panel, "Joint gaps");
    QVERIFY(std::holds_alternative<image::JointGapParams>(panel->chain().front()));
    QVERIFY(panel->form()->field("depth_hu"));
    const auto before = *window_->volume();
    for (auto* b : panel->findChildren<QPushButton*>())
      if (b->text() == "Apply to volume") click(b);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    // The joint space is water now; the bones' insides are as they were.
    QCOMPARE(window_->volume()->at(test::kJointColumn, 15, 15), int16_t(image::kJointSpaceHu));
    QCOMPARE(window_->volume()->at(12, 15, 15), before.at(12, 15, 15));
    QCOMPARE(window_->volume()->at(33, 15, 15), before.at(33, 15, 15));
    screenshot(window_.get(), "segmentation-joint-gaps");
    window_->undoStack()->undo();
    QVERIFY(window_->volume()->data == before.data);
  }

  void cortexReachFromTheAddMenuTakesAVeinOffTheBone() {
    window_->setScan(test::veinScan());
    auto* panel = window_->filterPanel();
    raise(window_.get(), "filters");
    emptyTheChain(panel);
    addFromTheMenu(panel, "Cortex reach");
    QVERIFY(std::holds_alternative<image::CortexReachParams>(panel->chain().front()));
    // The reach typed into its field: 10 mm.
    auto* reach = qobject_cast<QDoubleSpinBox*>(panel->form()->field("reach_mm"));
    QVERIFY(reach);
    reach->setFocus();
    reach->selectAll();
    QTest::keyClicks(reach, "10");
    QTest::keyClick(reach, Qt::Key_Return);
    QCOMPARE(std::get<image::CortexReachParams>(panel->chain().front()).reachMm, 10.0);
    const auto before = *window_->volume();
    for (auto* b : panel->findChildren<QPushButton*>())
      if (b->text() == "Apply to volume") click(b);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    // The vein is water 15 mm past the body and still itself beside it; the body is as it was.
    const auto& v = *window_->volume();
    QCOMPARE(v.at(test::kVeinI, test::kVeinJ, test::kBodyHi + 10), int16_t(image::kOffCortexHu));
    QCOMPARE(v.at(test::kVeinI, test::kVeinJ, test::kBodyHi), before.at(test::kVeinI, test::kVeinJ, test::kBodyHi));
    for (int64_t k = test::kBodyLo; k <= test::kBodyHi; ++k) QCOMPARE(v.at(12, 12, k), before.at(12, 12, k));
    goToAxialSlice(test::kBodyHi + 10);
    screenshot(window_.get(), "segmentation-cortex-reach");
    window_->undoStack()->undo();
    QVERIFY(window_->volume()->data == before.data);
  }

  // Real data (ctest segmentation_gui_vhf_knee, label realdata): the right tibia of vhf-knee with the
  // tibia preset, three bubbles and 40 iterations, finished into the tibia label.
  void snakeOnTheVhfKneeTibia() {
    if (qEnvironmentVariableIsEmpty("OSTEO_REALDATA")) QSKIP("run by the segmentation_gui_vhf_knee test");
    const QString knee = QString(OSTEO_DATA) + "/vhf-knee";
    if (!QDir(knee).exists()) QSKIP("../shared/data/vhf-knee is absent: realdata GUI test skipped");
    window_->openScan(knee);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading() && window_->volume()->geom.dims[2] == 350, 30000);
    QVERIFY(window_->applyPreset("tibia"));
    window_->setRoi(image::Box{{80, 170, 0}, {279, 369, 349}});
    window_->setBubbles({{{200, 282, 100}, 12}, {{190, 277, 180}, 12}, {{180, 270, 260}, 12}}, 0);
    raise(window_.get(), "snake");
    auto* steps = window_->snakePanel()->findChild<QSpinBox*>();
    steps->setValue(40);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 40, 60000);
    wheel(window_->sliceView(0), window_->sliceView(0)->rect().center(), int(180 - window_->sliceView(0)->slice()));
    click(window_->toolPanel()->button("tool-navigate"));
    clickAndCheckTheOthersFollow(window_.get(), 0, 196, 262);  // the crosshair through the tibia
    QTRY_VERIFY_WITH_TIMEOUT(window_->view3D()->showsContour(), 10000);
    screenshot(window_.get(), "vhf-knee-snake-40-iterations");
    click(window_->snakePanel()->finishButton());
    const int64_t tibia = count(*window_->labels(), 6);
    qInfo("vhf-knee right tibia after 40 iterations: %lld voxels", (long long)tibia);
    QVERIFY(tibia > 20000);
    // Everything it wrote lies in the ROI.
    int64_t outside = 0;
    const auto& l = *window_->labels();
    for (int64_t k = 0; k < 350; ++k)
      for (int64_t j = 0; j < 512; ++j)
        for (int64_t i = 0; i < 512; ++i)
          outside += l.at(i, j, k) && (i < 80 || i > 279 || j < 170 || j > 369);
    QCOMPARE(outside, int64_t(0));
  }

  void projectKeepsBubblesLabelsAndSettings() {
    const auto ph = phantom::makeLimbPhantom({});
    window_->setBubbles({ph.tibiaBubbles[0], ph.tibiaBubbles[5]}, 1);
    click(window_->toolPanel()->button("tool-brush"));
    window_->labelPanel()->setActiveLabel(7);
    SliceView* axial = window_->sliceView(0);
    drag(axial, {axial->widgetPoint(30, 30), axial->widgetPoint(50, 35)});
    window_->filterPanel()->addStage(image::GaussianParams{});
    const QPointF top = window_->histogramView()->pointPosition(1);
    drag(window_->histogramView(), {top, top + QPointF(0, 30)});
    QTest::qWait(600);  // settings are journalled once they settle
    const image::LabelVolume labels = *window_->labels();
    const auto stretch = window_->stretch();
    test::TempDir projects;
    const QString folder = QString::fromStdString(projects.file("leg.osteo"));
    QVERIFY(window_->saveProjectAs(folder));
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    QVERIFY(window_->openProject(folder));
    QTRY_VERIFY(window_->volume() && !window_->busy());  // the project replays in a job
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QCOMPARE(window_->bubbles()[1], ph.tibiaBubbles[5]);
    QVERIFY(window_->labels()->data == labels.data);
    QCOMPARE(window_->filterPanel()->chain().size(), size_t(2));
    QVERIFY(window_->stretch().points == stretch.points);
    QCOMPARE(window_->labelPanel()->activeLabel(), uint8_t(7));
    window_->undoStack()->undo();  // the stroke is undoable after reopening
    QCOMPARE(count(*window_->labels(), 7), int64_t(0));
  }

 private:
  // A hollow shaft of the active label, drawn with the brush (3 voxels) as a ring of radius 15 about
  // voxel (64, 64) on axial slices 40-44.
  void drawHollowShaft() {
    SliceView* axial = window_->sliceView(0);
    click(window_->toolPanel()->button("tool-brush"));
    window_->toolPanel()->sizeBox()->setValue(3);
    const std::vector<QPointF> ring = ringAround(axial, 64, 64, 15);
    for (int64_t k = 40; k < 45; ++k) {
      goToAxialSlice(k);
      drag(axial, ring);
    }
  }

  std::unique_ptr<TestWindow> fixture_;  // the session folder
  std::unique_ptr<app::MainWindow> window_;
};

int main(int argc, char** argv) { return osteo::test::guiTestMain<SegmentationGuiTest>(argc, argv); }

#include "SegmentationGuiTest.moc"
