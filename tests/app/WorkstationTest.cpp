// The workstation driven like a user, under Xvfb: real mouse, wheel and key events on the views;
// screenshots of the main window in each layout are written to OSTEO_SCREENSHOTS.
#include <QApplication>
#include <QDir>
#include <QTableWidget>
#include <QTest>
#include <QWheelEvent>

#include "MainWindow.h"
#include "SliceView.h"
#include "VolumeView3D.h"
#include "VtkRenderWidget.h"
#include "phantom/LimbPhantom.h"

using namespace osteo;
using widgets::SliceView;

namespace {

void wheel(QWidget* w, QPointF at, int steps, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QWheelEvent e(at, w->mapToGlobal(at), QPoint(), QPoint(0, 120 * steps), Qt::NoButton, mods, Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}

void screenshot(QWidget* w, const QString& name) {
  QDir().mkpath(OSTEO_SCREENSHOTS);
  QVERIFY(w->grab().save(QString(OSTEO_SCREENSHOTS) + "/" + name + ".png"));
}

}  // namespace

class WorkstationTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  }
  void cleanup() { window_.reset(); }

  void clickInOneViewMovesTheOthers() {
    window_->setScan(phantom::phantomScan());
    SliceView* axial = window_->sliceView(0);
    SliceView* sagittal = window_->sliceView(1);
    SliceView* coronal = window_->sliceView(2);
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(40, 70).toPoint());
    QCOMPARE(sagittal->slice(), 40);
    QCOMPARE(coronal->slice(), 70);
    QCOMPARE(axial->cursor3()[0], 40);
    QTest::mouseClick(sagittal, Qt::LeftButton, {}, sagittal->widgetPoint(55, 30).toPoint());
    QCOMPARE(axial->slice(), 30);
    QCOMPARE(coronal->slice(), 55);
    QTest::mouseClick(coronal, Qt::LeftButton, {}, coronal->widgetPoint(90, 10).toPoint());
    QCOMPARE(sagittal->slice(), 90);
    QCOMPARE(axial->slice(), 10);
    QTest::mouseMove(axial, axial->widgetPoint(20, 20).toPoint());
    QVERIFY(window_->statusText().contains("HU"));
    screenshot(window_.get(), "crosshair-2x2");
  }

  void wheelAndKeysScrollSlices() {
    window_->setScan(phantom::phantomScan());
    SliceView* axial = window_->sliceView(0);
    const int64_t start = axial->slice();
    wheel(axial, axial->rect().center(), 3);
    QCOMPARE(axial->slice(), start + 3);
    axial->setFocus();
    QTest::keyClick(axial, Qt::Key_Down);
    QCOMPARE(axial->slice(), start + 2);
    QTest::keyClick(axial, Qt::Key_PageUp);
    QCOMPARE(axial->slice(), start + 12);
    QCOMPARE(window_->sliceView(1)->cursor3()[2], start + 12);  // the others follow
  }

  void rightDragChangesWindowLevelAndPixels() {
    window_->setScan(phantom::phantomScan());
    SliceView* axial = window_->sliceView(0);
    const QImage before = axial->grab().toImage();
    const double w0 = axial->window();
    const QPoint c = axial->rect().center();
    QTest::mousePress(axial, Qt::RightButton, {}, c);
    QMouseEvent move(QEvent::MouseMove, QPointF(c + QPoint(-60, 40)), axial->mapToGlobal(QPointF(c + QPoint(-60, 40))),
                     Qt::NoButton, Qt::RightButton, Qt::NoModifier);
    QApplication::sendEvent(axial, &move);
    QTest::mouseRelease(axial, Qt::RightButton, {}, c + QPoint(-60, 40));
    QVERIFY(axial->window() < w0);
    QCOMPARE(window_->sliceView(2)->window(), axial->window());  // linked
    const QImage after = axial->grab().toImage();
    int changed = 0;
    for (int y = 0; y < before.height(); y += 4)
      for (int x = 0; x < before.width(); x += 4) changed += before.pixel(x, y) != after.pixel(x, y);
    QVERIFY2(changed > 100, qPrintable(QString("only %1 sampled pixels changed").arg(changed)));
  }

  void layoutsAndScreenshots() {
    window_->setScan(phantom::phantomScan());
    window_->setLayoutMode(app::Layout::Grid2x2);
    QTest::qWait(200);
    screenshot(window_.get(), "layout-2x2");
    window_->setLayoutMode(app::Layout::OneLargeThreeSmall, 0);
    QTest::qWait(200);
    QVERIFY(window_->sliceView(0)->width() > 2 * window_->sliceView(1)->width());
    screenshot(window_.get(), "layout-1plus3");
    for (int i = 0; i < 4; ++i) {
      window_->setLayoutMode(app::Layout::Single, i);
      QTest::qWait(200);
      screenshot(window_.get(), QString("layout-single-%1").arg(i));
    }
    QVERIFY(window_->view3D()->isVisible());
    QVERIFY(!window_->sliceView(0)->isVisible());
  }

  void opensVhfKneeWithTheDefectWarning() {
    const QString knee = QString(OSTEO_DATA) + "/vhf-knee";
    if (!QDir(knee).exists()) QSKIP("../shared/data/vhf-knee is absent: realdata GUI test skipped");
    window_->openScan(knee);
    QVERIFY(window_->loading());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading(), 30000);
    QCOMPARE(window_->sliceView(0)->sliceCount(), 350);
    auto* table = window_->findChild<QTableWidget*>();
    QVERIFY(table);
    bool warned = false;
    for (int r = 0; r < table->rowCount(); ++r) warned |= table->item(r, 1)->text().contains("vhf.316.dcm");
    QVERIFY(warned);
    SliceView* axial = window_->sliceView(0);
    QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(180, 270).toPoint());
    QCOMPARE(window_->sliceView(1)->slice(), 180);
    QTest::mouseMove(axial, axial->widgetPoint(100, 100).toPoint());
    QVERIFY(window_->statusText().contains("HU"));
    QTest::qWait(300);
    screenshot(window_.get(), "vhf-knee-2x2");
  }

 private:
  std::unique_ptr<app::MainWindow> window_;
};

int main(int argc, char** argv) {
  widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  WorkstationTest t;
  return QTest::qExec(&t, argc, argv);
}

#include "WorkstationTest.moc"
