// What got in a first-time user's way (issue 16), each driven with real events under Xvfb: tool keys
// whatever has the focus, the active tool shown, bubbles undoable with the snake they reset, Play
// at the maximum, the voxel readout kept, a double-click that leaves the crosshair, the 3D view's
// framing and slice planes, the export's name. Screenshots go to OSTEO_SCREENSHOTS.
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QStatusBar>
#include <QTabBar>
#include <QTableWidget>
#include <QUndoStack>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include "GuiTestUtil.h"
#include "GuidePanel.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "phantom/LimbPhantom.h"

using namespace osteo;
using namespace osteo::test;
using widgets::SliceTool;

namespace {

void raise(app::MainWindow* w, const char* dock) { w->findChild<QDockWidget*>(dock)->raise(); }

QString statusLabel(app::MainWindow* w, const char* name) { return w->statusBar()->findChild<QLabel*>(name)->text(); }

int64_t inside(const app::SnakeFrame& f) {
  return f.mask ? std::count_if(f.mask->data.begin(), f.mask->data.end(), [](uint8_t v) { return v != 0; }) : 0;
}

}  // namespace

class UsabilityGuiTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    fixture_ = std::make_unique<TestWindow>();
    window_ = std::move(fixture_->window);
    window_->openPhantom();
    window_->activateWindow();  // keys go to the active window's focus widget and shortcuts
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    typeLowerThreshold(window_.get(), 650);  // the phantom's cortex edge (see `osteomesh-cli phantom`)
  }
  void cleanup() {
    window_.reset();
    fixture_.reset();
  }

  // "S" typed while a spin box had the focus went into the field; now it picks the tool, which the
  // cursor, the status bar and the Snake panel show. In a text field the letter is typed.
  void toolKeysWorkWhateverHasTheFocusButATextField() {
    raise(window_.get(), "snake");
    QDoubleSpinBox* balloon = window_->snakePanel()->balloonBox();
    QTest::mouseClick(balloon, Qt::LeftButton, {}, balloon->rect().center());
    QTRY_VERIFY(balloon->hasFocus());
    const double before = balloon->value();
    QTest::keyClick(balloon, Qt::Key_S);
    QCOMPARE(window_->sliceView(0)->tool(), SliceTool::Bubble);
    QCOMPARE(balloon->value(), before);
    QVERIFY(balloon->text().indexOf('S') < 0);
    QVERIFY(statusLabel(window_.get(), "tool-indicator").contains("Bubbles"));
    QVERIFY(window_->snakePanel()->findChild<QLabel*>("snake-active-tool")->text().contains("Bubbles"));
    QCOMPARE(window_->sliceView(0)->cursor().shape(), Qt::BitmapCursor);  // the cross with the tool's icon
    screenshot(window_.get(), "usability-tool-key-from-a-spin-box");
    // N from the label table, which has the focus after a click in it.
    raise(window_.get(), "labels");
    QTableWidget* table = window_->labelPanel()->tableWidget();
    QTest::mouseClick(table->viewport(), Qt::LeftButton, {}, table->visualItemRect(table->item(1, 2)).center());
    QTest::keyClick(table, Qt::Key_N);
    QCOMPARE(window_->sliceView(0)->tool(), SliceTool::Navigate);
    QCOMPARE(window_->sliceView(0)->cursor().shape(), Qt::ArrowCursor);
    // Renaming a label: the letters are the name's, the tool stays.
    const QPoint at = table->visualItemRect(table->item(1, 2)).center();
    QTest::mouseDClick(table->viewport(), Qt::LeftButton, {}, at);
    QLineEdit* editor = nullptr;
    QTRY_VERIFY((editor = table->viewport()->findChild<QLineEdit*>()) && editor->isVisible());
    QTest::keyClick(editor, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(editor, "SPB");
    QCOMPARE(editor->text(), QString("SPB"));
    QCOMPARE(window_->sliceView(0)->tool(), SliceTool::Navigate);
    QTest::keyClick(editor, Qt::Key_Escape);
  }

  // A click with the bubble tool still on added a bubble and reset a long snake to 0: the bubble is
  // undone with Ctrl+Z and the snake comes back with its iterations and contour.
  void aStrayBubbleIsUndoneAndTheSnakeComesBack() {
    const auto ph = phantom::makeLimbPhantom({});
    raise(window_.get(), "snake");
    SliceView* axial = window_->sliceView(0);
    QTest::keyClick(axial, Qt::Key_S);
    const auto& b = ph.tibiaBubbles[0];
    wheel(axial, axial->rect().center(), int(b.center[2] - axial->slice()));
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
    QCOMPARE(window_->bubbles().size(), size_t(1));
    window_->snakePanel()->findChild<QSpinBox*>("step-size")->setValue(30);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 30, 30000);
    const int64_t grown = inside(window_->snakeRunner()->latest());
    QVERIFY(grown > 0);
    // The stray click, in soft tissue: a second bubble, the snake back at 0.
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(10, 10).toPoint());
    QCOMPARE(window_->bubbles().size(), size_t(2));
    QTRY_COMPARE(window_->snakeRunner()->latest().status.iterations, 0);
    QCOMPARE(window_->undoStack()->undoText(), QString("Place a bubble"));
    QTest::keyClick(axial, Qt::Key_Z, Qt::ControlModifier);
    QCOMPARE(window_->bubbles().size(), size_t(1));
    QTRY_COMPARE(window_->snakeRunner()->latest().status.iterations, 30);
    QCOMPARE(inside(window_->snakeRunner()->latest()), grown);
    QVERIFY(window_->snakePanel()->findChild<QLabel*>("snake-status")->text().contains("Iteration 30"));
    screenshot(window_.get(), "usability-stray-bubble-undone");
    // Redo places it again; dragging a bubble is one more undoable command, one per drag.
    window_->undoStack()->redo();
    QCOMPARE(window_->bubbles().size(), size_t(2));
    const Index3 was = window_->bubbles()[0].center;
    const QPointF from = axial->widgetPoint(double(was[0]), double(was[1]));
    drag(axial, {from, from + QPointF(6, 0), from + QPointF(12, 0), from + QPointF(18, 0)});
    QVERIFY(window_->bubbles()[0].center[0] > was[0]);
    QCOMPARE(window_->undoStack()->undoText(), QString("Move or resize a bubble"));
    window_->undoStack()->undo();
    QCOMPARE(window_->bubbles()[0].center, was);
    QCOMPARE(window_->undoStack()->undoText(), QString("Place a bubble"));
  }

  // Play stopped at the maximum without saying so, and Play again showed Pause with nothing running.
  void playAtTheMaximumSaysSoAndPlaysOn() {
    const auto ph = phantom::makeLimbPhantom({});
    raise(window_.get(), "snake");
    window_->setBubbles({ph.tibiaBubbles[0]}, 0);
    // The maximum is typed in the advanced form.
    auto* mode = window_->snakePanel()->findChild<QComboBox*>("snake-mode");
    mode->setFocus();
    QTest::keyClick(mode, Qt::Key_Down);
    QCOMPARE(mode->currentIndex(), 1);
    auto typeMaximum = [&](int n) {
      QSpinBox* box = nullptr;
      QTRY_VERIFY((box = window_->snakePanel()->findChild<QSpinBox*>("iterations")) && box->isVisible());
      QTest::mouseClick(box, Qt::LeftButton, {}, box->rect().center());
      box->selectAll();
      QTest::keyClicks(box, QString::number(n));
      QTest::keyClick(box, Qt::Key_Return);
      QCOMPARE(box->value(), n);
    };
    typeMaximum(20);
    QPushButton* play = window_->snakePanel()->playButton();
    click(play);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 20, 30000);
    QTRY_COMPARE(play->text(), QString("Play"));
    auto* status = window_->snakePanel()->findChild<QLabel*>("snake-status");
    QTRY_VERIFY2(status->text().contains("maximum of 20"), qPrintable(status->text()));
    screenshot(window_.get(), "usability-play-at-the-maximum");
    click(play);  // runs the maximum once more
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 40, 30000);
    QTRY_COMPARE(play->text(), QString("Play"));
    // Raising the maximum keeps the contour: Play goes on from 40 to 100.
    typeMaximum(100);
    QCOMPARE(window_->snakeRunner()->latest().status.iterations, 40);
    click(play);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 100, 30000);
  }

  // The readout was replaced by a tool's hint and did not come back while hovering.
  void theVoxelReadoutStaysBesideMessages() {
    SliceView* axial = window_->sliceView(0);
    click(window_->toolPanel()->button("tool-brush"));  // its hint is a status message
    QVERIFY(!window_->statusBar()->currentMessage().isEmpty());
    QTest::mouseMove(axial, axial->rect().center());
    QTRY_VERIFY(statusLabel(window_.get(), "voxel-readout").contains("HU"));
    QVERIFY(window_->statusBar()->findChild<QLabel*>("voxel-readout")->isVisible());
    QVERIFY(!window_->statusBar()->currentMessage().isEmpty());  // both at once
    screenshot(window_.get(), "usability-readout-beside-a-hint");
  }

  // A double-click to maximise a view also moved the crosshair.
  void doubleClickMaximisesWithoutMovingTheCrosshair() {
    SliceView* axial = window_->sliceView(0);
    const Index3 before{window_->sliceView(1)->slice(), window_->sliceView(2)->slice(), axial->slice()};
    const QPoint at = axial->rect().center() + QPoint(40, 25);
    // A real double-click: press and release, then the second press that Qt turns into the double-click.
    QTest::mouseClick(axial, Qt::LeftButton, {}, at);
    QTest::mouseDClick(axial, Qt::LeftButton, {}, at);
    QTRY_VERIFY(!window_->sliceView(1)->isVisible());  // the axial view fills the window
    QCOMPARE(window_->sliceView(1)->slice(), before[0]);
    QCOMPARE(window_->sliceView(2)->slice(), before[1]);
    QTest::mouseClick(axial, Qt::LeftButton, {}, at);
    QTest::mouseDClick(axial, Qt::LeftButton, {}, at);
    QTRY_VERIFY(window_->sliceView(1)->isVisible());
    QCOMPARE(window_->sliceView(1)->slice(), before[0]);
  }

  // The 3D view framed the whole scan (the bone tiny) and its opaque slice planes hid the snake.
  void the3DViewFramesTheRoiAndItsPlanesCanBeHidden() {
    const auto ph = phantom::makeLimbPhantom({});
    auto* cam = window_->view3D()->renderer()->GetActiveCamera();
    const double wholeScan = cam->GetDistance();
    // A box ROI around the tibia (Shift + drag), then bubbles and a few iterations.
    SliceView* axial = window_->sliceView(0);
    const auto& b = ph.tibiaBubbles[0];
    shiftDrag(axial, axial->widgetPoint(double(b.center[0] - 25), double(b.center[1] - 25)),
              axial->widgetPoint(double(b.center[0] + 25), double(b.center[1] + 25)));
    SliceView* coronal = window_->sliceView(2);  // and 30 slices about the bubble
    shiftDrag(coronal, coronal->widgetPoint(double(b.center[0] - 25), double(b.center[2] - 15)),
              coronal->widgetPoint(double(b.center[0] + 25), double(b.center[2] + 15)));
    QVERIFY(window_->roi().has_value());
    qInfo("ROI z %lld-%lld of %lld slices", (long long)window_->roi()->lo[2], (long long)window_->roi()->hi[2],
          (long long)window_->volume()->geom.dims[2]);
    QVERIFY(window_->roi()->hi[2] - window_->roi()->lo[2] < window_->volume()->geom.dims[2] / 2);
    window_->setBubbles({ph.tibiaBubbles[0]}, 0);
    raise(window_.get(), "snake");
    window_->snakePanel()->findChild<QSpinBox*>("step-size")->setValue(10);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(window_->view3D()->showsContour() && !window_->snakeRunner()->running(), 30000);
    qInfo("3D camera distance: %.0f mm framing the scan, %.0f mm framing the ROI", wholeScan, cam->GetDistance());
    QVERIFY(cam->GetDistance() < 0.8 * wholeScan);
    QVERIFY(window_->view3D()->slicesShown());
    chooseFromMenu(window_.get(), "View", "3D slice planes: translucent");
    QTRY_COMPARE(window_->view3D()->sliceOpacity(), 0.3);
    QVERIFY(window_->view3D()->slicesShown());
    screenshot(window_.get(), "usability-3d-translucent-planes");
    chooseFromMenu(window_.get(), "View", "3D slice planes: hidden");
    QTRY_VERIFY(!window_->view3D()->slicesShown());
    screenshot(window_.get(), "usability-3d-planes-hidden");
    chooseFromMenu(window_.get(), "View", "3D slice planes: opaque");
    QTRY_VERIFY(window_->view3D()->slicesShown());
  }

  // The guided path follows the session step by step, and "Show me" brings up the step's tool.
  void theNextStepBarFollowsTheWorkflow() {
    const auto ph = phantom::makeLimbPhantom({});
    app::GuidePanel* guide = window_->guidePanel();
    QTRY_COMPARE(guide->step(), app::GuidePanel::Roi);
    screenshot(window_.get(), "usability-guide-roi");
    SliceView* axial = window_->sliceView(0);
    const auto& b = ph.tibiaBubbles[0];
    shiftDrag(axial, axial->widgetPoint(double(b.center[0] - 25), double(b.center[1] - 25)),
              axial->widgetPoint(double(b.center[0] + 25), double(b.center[1] + 25)));
    QTRY_COMPARE(guide->step(), app::GuidePanel::Preset);
    auto* preset = window_->findChild<QDockWidget*>("intensity-region")->findChild<QComboBox*>();
    preset->setFocus();
    QTest::keyClick(preset, Qt::Key_T);  // tibia
    QTRY_COMPARE(guide->step(), app::GuidePanel::Bubbles);
    QVERIFY(guide->hint().contains("bubble"));
    click(guide->findChild<QPushButton*>("guide-show-me"));
    QCOMPARE(axial->tool(), SliceTool::Bubble);
    wheel(axial, axial->rect().center(), int(b.center[2] - axial->slice()));
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
    QTRY_COMPARE(guide->step(), app::GuidePanel::Snake);
    window_->snakePanel()->findChild<QSpinBox*>("step-size")->setValue(10);
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 10, 30000);
    QTRY_COMPARE(guide->step(), app::GuidePanel::Finish);
    click(window_->snakePanel()->finishButton());
    QTRY_COMPARE(guide->step(), app::GuidePanel::Surface);
    QVERIFY(guide->findChild<QLabel*>("guide-steps")->text().contains(QString::fromUtf8("\u2713 Finish")));
    click(guide->findChild<QPushButton*>("guide-show-me"));
    QTRY_VERIFY(window_->findChild<QDockWidget*>("mesh")->isVisible());
    screenshot(window_.get(), "usability-guide-surface");
  }

  // A new label's colour (orange, for the eighth) read as the red probability overlay.
  void newLabelsAreNotTheOverlaysRed() {
    raise(window_.get(), "labels");
    QPushButton* add = nullptr;
    for (auto* b : window_->labelPanel()->findChildren<QPushButton*>())
      if (b->text().contains("Add")) add = b;
    QVERIFY(add);
    for (int n = 0; n < 6; ++n) {
      click(add);
      const auto c = window_->labelPanel()->table().labels.back().color;
      const int hue = QColor(c[0], c[1], c[2]).hsvHue();
      QVERIFY2(hue >= app::LabelPanel::kOverlayClearance && hue <= 360 - app::LabelPanel::kOverlayClearance,
               qPrintable(QString("label %1: hue %2").arg(window_->labelPanel()->table().labels.back().value).arg(hue)));
    }
  }

  // The left dock cut the Mesh panel off at its side (a focused field scrolled it sideways) and
  // showed five label rows: now the panels scroll vertically only and the list shows every label up
  // to twelve.
  void theLeftDockShowsWholePanelsAndEveryLabel() {
    auto clickTab = [&](const QString& title) {
      for (auto* bar : window_->findChildren<QTabBar*>())
        for (int i = 0; i < bar->count(); ++i)
          if (bar->tabText(i) == title && bar->isVisible()) {
            QTest::mouseClick(bar, Qt::LeftButton, {}, bar->tabRect(i).center());
            return true;
          }
      return false;
    };
    QVERIFY(clickTab("Mesh"));
    auto* last = window_->meshPanel()->findChild<QDoubleSpinBox*>("improve_max_seconds");
    QVERIFY(last);
    auto* scroll = qobject_cast<QScrollArea*>(window_->findChild<QDockWidget*>("mesh")->widget());
    QVERIFY(scroll);
    QTRY_VERIFY(last->isVisible());
    scroll->ensureWidgetVisible(last);
    QTest::mouseClick(last, Qt::LeftButton, {}, last->rect().center());  // focus the panel's last field
    QTRY_VERIFY(last->hasFocus());
    QCOMPARE(scroll->horizontalScrollBar()->value(), 0);
    QVERIFY2(window_->meshPanel()->width() <= scroll->viewport()->width(),
             qPrintable(QString("panel %1 px in a %2 px viewport").arg(window_->meshPanel()->width()).arg(scroll->viewport()->width())));
    screenshot(window_.get(), "usability-left-dock-mesh");

    QVERIFY(clickTab("Labels and tools"));
    auto* list = window_->labelPanel()->findChild<QTableWidget*>("labels");
    QTRY_VERIFY(list->isVisible());
    auto rowsShown = [&] { return list->viewport()->height() / list->rowHeight(0); };
    QVERIFY2(rowsShown() >= list->rowCount(), qPrintable(QString("%1 of %2 rows").arg(rowsShown()).arg(list->rowCount())));
    QVERIFY(window_->applyPreset("neck-shoulder"));  // 23 bones
    QTRY_VERIFY(list->rowCount() >= 20);
    QTRY_VERIFY2(rowsShown() >= app::LabelPanel::kRowsShown, qPrintable(QString("%1 rows shown").arg(rowsShown())));
    QPushButton* add = nullptr;  // the row beneath the list moved down with it, not under it
    for (auto* b : window_->labelPanel()->findChildren<QPushButton*>())
      if (b->text().contains("Add")) add = b;
    QVERIFY(add);
    QTRY_VERIFY(add->mapTo(window_.get(), QPoint(0, 0)).y() >= list->mapTo(window_.get(), QPoint(0, list->height())).y());
    screenshot(window_.get(), "usability-left-dock-labels");
  }

 private:
  std::unique_ptr<TestWindow> fixture_;
  std::unique_ptr<app::MainWindow> window_;
};

int main(int argc, char** argv) { return osteo::test::guiTestMain<UsabilityGuiTest>(argc, argv); }

#include "UsabilityGuiTest.moc"
