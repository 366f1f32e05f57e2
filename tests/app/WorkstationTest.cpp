// The workstation driven like a user, under Xvfb: real mouse, wheel and key events on the views;
// screenshots of the main window in each layout are written to OSTEO_SCREENSHOTS.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QInputDialog>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QListWidget>
#include <QTimer>
#include <QUndoStack>
#include <QDir>
#include <QProcess>
#include <QProgressBar>
#include <QThread>
#include <QPushButton>
#include <QTableWidget>
#include <QStandardPaths>
#include <QTest>
#include <QWheelEvent>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <limits>

#include "GuiTestUtil.h"
#include "JobRunner.h"
#include "WelcomePage.h"
#include "MainWindow.h"
#include "SliceView.h"
#include "../core/DicomFixtures.h"
#include "../core/TempDir.h"
#include "HistogramView.h"
#include "VolumeView3D.h"
#include "VtkRenderWidget.h"
#include "io/ImageFile.h"
#include "phantom/LimbPhantom.h"

using namespace osteo;
using widgets::SliceView;
using namespace osteo::test;

class WorkstationTest : public QObject {
  Q_OBJECT
 private slots:
  void init() {
    fixture_ = std::make_unique<TestWindow>();
    window_ = std::move(fixture_->window);
  }
  void cleanup() {
    window_.reset();
    fixture_.reset();
  }


  void saveAndReopenGivesTheSameDocument() {
    window_->openPhantom();
    SliceView* axial = window_->sliceView(0);
    shiftDrag(axial, axial->widgetPoint(10, 20), axial->widgetPoint(90, 100));
    window_->cropToRoi();
    shiftDrag(axial, axial->widgetPoint(5, 5), axial->widgetPoint(60, 70));
    QTRY_VERIFY(window_->state().roi.has_value());  // the ROI is journalled once it settles (a 400 ms timer)
    test::TempDir projects;
    const QString folder = QString::fromStdString(projects.file("leg.osteo"));
    QVERIFY(window_->saveProjectAs(folder));
    QVERIFY(!window_->isWindowModified());
    QVERIFY(window_->windowTitle().contains("leg.osteo"));
    const auto saved = window_->state();
    const auto volume = *window_->volume();
    QCOMPARE(saved.cropCount(), 1);
    QVERIFY(saved.roi.has_value());
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    QVERIFY(window_->openProject(folder));
    QTRY_VERIFY(window_->volume() && !window_->busy());  // the project replays in a job
    QVERIFY(window_->state() == saved);
    QVERIFY(!window_->isWindowModified());  // just opened: nothing to save
    QCOMPARE(window_->volume()->geom.dims, volume.geom.dims);
    QVERIFY(window_->volume()->data == volume.data);
    QVERIFY(window_->roi() == saved.roi);
    window_->undoStack()->undo();  // the reopened crop is undoable too
    QCOMPARE(window_->volume()->geom.dims, (Index3{128, 128, 96}));
  }

  // Run in a child process by killedSessionIsRecovered: edits, says so, then waits to be killed.
  void childEditsThenWaits() {
    if (qEnvironmentVariableIsEmpty("OSTEO_CHILD_SESSION")) QSKIP("only run as the child of killedSessionIsRecovered");
    window_.reset();
    qputenv("OSTEO_SESSION", qgetenv("OSTEO_CHILD_SESSION"));
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    window_->openPhantom();
    SliceView* axial = window_->sliceView(0);
    shiftDrag(axial, axial->widgetPoint(10, 20), axial->widgetPoint(90, 100));
    window_->cropToRoi();
    window_->activateWindow();  // shortcuts go to the active window
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    axial->setFocus();
    QTest::keyClick(axial, Qt::Key_B);  // the brush
    drag(axial, {axial->widgetPoint(20, 20), axial->widgetPoint(40, 30)});
    std::printf("EDITS DONE %lld\n", (long long)std::count(window_->labels()->data.begin(), window_->labels()->data.end(), 1));
    std::fflush(stdout);
    QTest::qWait(60000);
  }

  void killedSessionIsRecovered() {
    test::TempDir childSession;
    QProcess child;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("OSTEO_CHILD_SESSION", QString::fromStdString(childSession.path().string()));
    child.setProcessEnvironment(env);
    child.start(QCoreApplication::applicationFilePath(), {"childEditsThenWaits"});
    QVERIFY(child.waitForStarted(10000));
    QByteArray out;
    QTRY_VERIFY_WITH_TIMEOUT((out += child.readAllStandardOutput()).contains("EDITS DONE") ||
                                 child.state() == QProcess::NotRunning, 30000);
    QVERIFY2(child.state() == QProcess::Running, out.constData());
    child.kill();  // SIGKILL: no chance to save or clean up
    QVERIFY(child.waitForFinished(5000));
    window_.reset();
    qputenv("OSTEO_SESSION", QByteArray::fromStdString(childSession.path().string()));
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    const auto pending = window_->pendingRecovery();
    QVERIFY(pending.has_value());
    QCOMPARE(pending->state.scan, std::string("phantom"));
    QCOMPARE(pending->state.cropCount(), 1);
    QVERIFY(pending->warning.isEmpty());
    window_->restoreState(pending->state);
    QTRY_VERIFY(window_->volume() && !window_->busy());  // the project replays in a job
    QCOMPARE(window_->volume()->geom.dims, (Index3{81, 81, 96}));
    // The brush stroke made after the crop is back, voxel for voxel as the child reported it.
    const QByteArray painted = out.mid(out.indexOf("EDITS DONE") + 11).split('\n').front();
    QVERIFY(painted.toLongLong() > 100);
    QCOMPARE((long long)std::count(window_->labels()->data.begin(), window_->labels()->data.end(), 1), painted.toLongLong());
    QVERIFY(window_->isWindowModified());  // recovered work is not saved yet
    screenshot(window_.get(), "recovered-after-kill");
  }

  void clickInOneViewMovesTheOthers() {
    window_->setScan(phantom::phantomScan());
    SliceView* axial = window_->sliceView(0);
    SliceView* sagittal = window_->sliceView(1);
    clickAndCheckTheOthersFollow(window_.get(), 0, 40, 70);
    QCOMPARE(axial->cursor3()[0], 40);
    clickAndCheckTheOthersFollow(window_.get(), 1, 55, 30);
    clickAndCheckTheOthersFollow(window_.get(), 2, 90, 10);
    QCOMPARE(sagittal->slice(), 90);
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
    // Ctrl+wheel zooms about the view, middle drag pans.
    const QPointF before = axial->widgetPoint(10, 10);
    wheel(axial, axial->rect().center(), 2, Qt::ControlModifier);
    QCOMPARE(axial->slice(), start + 12);  // zooming does not scroll
    const QPointF zoomed = axial->widgetPoint(10, 10);
    QVERIFY(QLineF(before, zoomed).length() > 5);
    const QPoint c = axial->rect().center();
    QTest::mousePress(axial, Qt::MiddleButton, {}, c);
    QMouseEvent move(QEvent::MouseMove, QPointF(c + QPoint(30, -20)), axial->mapToGlobal(QPointF(c + QPoint(30, -20))),
                     Qt::NoButton, Qt::MiddleButton, Qt::NoModifier);
    QApplication::sendEvent(axial, &move);
    QTest::mouseRelease(axial, Qt::MiddleButton, {}, c + QPoint(30, -20));
    QCOMPARE(axial->widgetPoint(10, 10), zoomed + QPointF(30, -20));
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

  void drawRoiThenCropUndoRedo() {
    window_->setScan(phantom::phantomScan());
    SliceView* axial = window_->sliceView(0);
    SliceView* sagittal = window_->sliceView(1);
    shiftDrag(axial, axial->widgetPoint(20, 30), axial->widgetPoint(99, 89));  // i 20..99, j 30..89
    QVERIFY(window_->roi().has_value());
    QCOMPARE(window_->roi()->lo[0], 20);
    QCOMPARE(window_->roi()->hi[1], 89);
    // A new box in the sagittal view (started away from the axial box's edges): j 35..84, k 10..59.
    shiftDrag(sagittal, sagittal->widgetPoint(35, 10), sagittal->widgetPoint(84, 59));
    QCOMPARE(window_->roi()->lo[1], 35);
    QCOMPARE(window_->roi()->hi[2], 59);
    QCOMPARE(window_->roi()->lo[0], 20);  // the axial box's i range stays
    // Drag the box's left edge (j = 35, drawn at j - 0.5) to j = 40.
    shiftDrag(sagittal, sagittal->widgetPoint(34.5, 30), sagittal->widgetPoint(40, 30));
    QCOMPARE(window_->roi()->lo[1], 40);
    QTRY_VERIFY(window_->histogramView()->histogram().total > 0);
    screenshot(window_.get(), "roi-drawn");
    window_->cropToRoi();
    QCOMPARE(window_->volume()->geom.dims, (Index3{80, 45, 50}));
    QCOMPARE(axial->sliceCount(), 50);
    QTRY_COMPARE(window_->histogramView()->histogram().total, int64_t(80 * 45 * 50));
    screenshot(window_.get(), "roi-cropped");
    window_->undoStack()->undo();
    QCOMPARE(window_->volume()->geom.dims, (Index3{128, 128, 96}));
    window_->undoStack()->redo();
    QCOMPARE(window_->volume()->geom.dims, (Index3{80, 45, 50}));
    QTRY_COMPARE(window_->histogramView()->histogram().total, int64_t(80 * 45 * 50));
  }

  void histogramCoversTheVolume() {
    window_->setScan(phantom::phantomScan());
    QTRY_COMPARE(window_->histogramView()->histogram().total, int64_t(128 * 128 * 96));
    QVERIFY(window_->histogramView()->histogram().lo <= -1000);
  }

  void folderWithTwoSeriesAsksWhichToOpen() {
    test::TempDir dir;
    auto a = test::rampSeries(3, 1.0), b = test::rampSeries(5, 1.0);
    b.seriesUid = "1.2.826.0.1.3680043.2.1125.99.7";
    for (auto& sl : b.slices) sl.fileName = "b" + sl.fileName;
    test::writeDicomSeries(a, dir.path().string());
    test::writeDicomSeries(b, dir.path().string());
    // The chooser pops up when the job finds two series: pick the second one like a user would.
    bool asked = false;
    QTimer poll;
    connect(&poll, &QTimer::timeout, [&] {
      for (QWidget* w : QApplication::topLevelWidgets())
        if (auto* d = qobject_cast<QInputDialog*>(w); d && d->isVisible()) {
          asked = true;
          d->setTextValue(d->comboBoxItems().at(1));
          d->accept();
        }
    });
    poll.start(20);
    window_->openScan(QString::fromStdString(dir.path().string()));
    QTRY_VERIFY_WITH_TIMEOUT(asked, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading() && window_->volume(), 5000);
    QTRY_COMPARE(window_->sliceView(0)->sliceCount(), 5);
  }

  void dropAFileToOpenIt() {
    test::TempDir dir;
    test::writeDicomSeries(test::rampSeries(4, 1.0), dir.path().string());
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(QString::fromStdString(dir.path().string()))});
    QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window_.get(), &enter);
    QVERIFY(enter.isAccepted());
    QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window_.get(), &drop);
    QTRY_COMPARE_WITH_TIMEOUT(window_->sliceView(0)->sliceCount(), 4, 5000);
  }

  // A malformed file dropped on the open phantom (a NIfTI whose sform holds NaN, which would abort
  // inside ITK): one message naming the problem, and the phantom stays open as it was.
  void droppingAMalformedFileKeepsTheDocument() {
    window_->openPhantom();
    const auto before = window_->volume();
    QVERIFY(before);
    test::TempDir dir;
    image::Volume<int16_t> v;
    v.geom.dims = {12, 10, 8};
    v.data.assign(size_t(v.geom.voxelCount()), 100);
    const std::string path = dir.file("bad.nii");
    QVERIFY(io::writeImage(v, path));
    {
      std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
      const int16_t sformCode = 2;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      f.seekp(254);
      f.write(reinterpret_cast<const char*>(&sformCode), 2);
      f.seekp(280);
      f.write(reinterpret_cast<const char*>(&nan), 4);
    }
    test::MessageBoxWatch boxes;
    QMimeData mime;
    mime.setUrls({QUrl::fromLocalFile(QString::fromStdString(path))});
    QDragEnterEvent enter(QPoint(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window_.get(), &enter);
    QDropEvent drop(QPointF(50, 50), Qt::CopyAction, &mime, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(window_.get(), &drop);
    QTRY_VERIFY_WITH_TIMEOUT(!boxes.text().isEmpty(), 5000);
    QTest::qWait(300);
    QCOMPARE(boxes.text().count('\n'), 1);
    QVERIFY2(boxes.text().contains("sform"), qPrintable(boxes.text()));
    QCOMPARE(window_->volume(), before);
    screenshot(window_.get(), "malformed-drop-keeps-the-document");
  }

  // A DICOM series with a slice missing in the middle: refused with one message (it cannot be placed
  // on a regular grid, as segment and convert say too), and the open phantom stays.
  void seriesWithAGapIsRefusedAndKeepsTheDocument() {
    window_->openPhantom();
    const auto before = window_->volume();
    test::TempDir dir;
    test::writeDicomSeries(test::rampSeries(6, 1.0), dir.path().string());
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::filesystem::remove(files[3]);
    test::MessageBoxWatch boxes;
    window_->openScan(QString::fromStdString(dir.path().string()));
    QTRY_VERIFY_WITH_TIMEOUT(!boxes.text().isEmpty(), 5000);
    QVERIFY2(boxes.text().contains("gap"), qPrintable(boxes.text()));
    QCOMPARE(window_->volume(), before);
  }

  // The Qt6/VTK bridge: a second instance in a floating dock, resized, hidden and shown again,
  // still renders the planes (not a black or transparent frame).
  void bridgeSurvivesDockResizeHideShowAndTwoInstances() {
    window_->openPhantom();
    auto volume = std::make_shared<const image::ScanVolume>(*window_->volume());
    auto* dock = new QDockWidget("second 3D view", window_.get());
    auto* second = new widgets::VolumeView3D;
    dock->setWidget(second);
    window_->addDockWidget(Qt::LeftDockWidgetArea, dock);
    second->setVolume(volume);
    QTest::qWait(200);
    auto lit = [](QWidget* w) {
      const QImage img = w->grab().toImage();
      int bright = 0;
      for (int y = 0; y < img.height(); y += 3)
        for (int x = 0; x < img.width(); x += 3) bright += qGray(img.pixel(x, y)) > 60 && qAlpha(img.pixel(x, y)) == 255;
      return bright;
    };
    QVERIFY(lit(window_->view3D()) > 50);
    QVERIFY(lit(second) > 50);
    dock->setFloating(true);
    dock->resize(500, 420);
    QTest::qWait(200);
    QVERIFY(lit(second) > 50);
    second->hide();
    QTest::qWait(50);
    second->show();
    window_->resize(1100, 800);
    QTest::qWait(200);
    QVERIFY(lit(second) > 50);
    QVERIFY(lit(window_->view3D()) > 50);
    screenshot(dock, "bridge-floating-dock");
    delete dock;  // destroying one instance leaves the other working
    QTest::qWait(100);
    QVERIFY(lit(window_->view3D()) > 50);
  }

  void intensityRegionOverlayFollowsTheThresholds() {
    window_->openPhantom();
    const auto bubble = phantom::makeLimbPhantom({}).tibiaBubbles.front();  // a voxel in the tibia's cortex
    clickAndCheckTheOthersFollow(window_.get(), 2, int(bubble.center[0]), int(bubble.center[2]));  // coronal
    SliceView* axial = window_->sliceView(0);
    QCOMPARE(axial->slice(), bubble.center[2]);
    auto* show = window_->findChild<QCheckBox*>("region-show");
    QVERIFY(show);
    click(show);
    QVERIFY(show->isChecked());
    auto* lower = window_->findChild<QDoubleSpinBox*>("region-lower");
    QVERIFY(lower);
    lower->setFocus();
    lower->selectAll();
    QTest::keyClicks(lower, "650");
    QTest::keyClick(lower, Qt::Key_Return);
    QCOMPARE(lower->value(), 650.0);
    auto colourAt = [&](int64_t i, int64_t j) { return axial->displayedPixel(int(i), int(j)); };
    const QRgb cortex = colourAt(bubble.center[0], bubble.center[1]);
    QVERIFY2(qRed(cortex) > qGreen(cortex) + 60, "the cortex is not overlaid in red");
    const QRgb muscle = colourAt(60, 80);  // between the bones: soft tissue
    QVERIFY(std::abs(qRed(muscle) - qGreen(muscle)) < 10);
    // Raise the lower threshold above the cortex: the overlay goes.
    lower->selectAll();
    QTest::keyClicks(lower, "1900");
    QTest::keyClick(lower, Qt::Key_Return);
    const QRgb after = colourAt(bubble.center[0], bubble.center[1]);
    QVERIFY(std::abs(qRed(after) - qGreen(after)) < 10);
    lower->selectAll();
    QTest::keyClicks(lower, "650");
    QTest::keyClick(lower, Qt::Key_Return);
    QTRY_VERIFY(window_->histogramView()->histogram().total > 0);
    screenshot(window_.get(), "intensity-region-overlay");
  }

  void choosingAPresetLoadsItsParameters() {
    window_->openPhantom();
    QComboBox* preset = nullptr;
    for (auto* c : window_->findChildren<QComboBox*>())
      if (c->findText("tibia") >= 0) preset = c;
    QVERIFY(preset);
    preset->setFocus();
    QTest::keyClick(preset, Qt::Key_T);  // keyboard search picks "tibia", as a user typing does
    QCOMPARE(preset->currentText(), QString("tibia"));
    auto value = [&](const char* name) { return window_->findChild<QDoubleSpinBox*>(name)->value(); };
    QCOMPARE(value("region-lower"), 170.0);   // Table 9.6, tibia: lower threshold
    QCOMPARE(value("region-upper"), 2156.0);  // upper
    QCOMPARE(value("region-smoothness"), 10.0);
    // Table 9.6's contrast, level 108 and window 297: [108, 405] stretched over the whole range.
    const auto& points = window_->stretch().points;
    QCOMPARE(points.size(), size_t(4));
    QCOMPARE(points[1][0], 108.0);
    QCOMPARE(points[2][0], 405.0);
    QCOMPARE(points[1][1], points[0][1]);
    QCOMPARE(points[2][1], points[3][1]);
    QCOMPARE(window_->sliceView(0)->window(), points[3][1] - points[0][1]);
    QVERIFY(window_->findChild<QCheckBox*>("region-show")->isChecked());
  }

  void welcomePageOffersThePhantomAndRecentProjects() {
    QVERIFY(window_->showsWelcome());
    screenshot(window_.get(), "welcome-page");
    auto* phantom = window_->findChild<QPushButton*>("welcome-phantom");
    QVERIFY(phantom && phantom->isVisible());
    QTest::mouseClick(phantom, Qt::LeftButton, {}, phantom->rect().center());
    QVERIFY(!window_->showsWelcome());
    QCOMPARE(window_->sliceView(0)->sliceCount(), 96);
    test::TempDir projects;
    const QString folder = QString::fromStdString(projects.file("welcome.osteo"));
    QVERIFY(window_->saveProjectAs(folder));
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    QVERIFY(window_->showsWelcome());
    auto* recent = window_->welcomePage()->recentList();
    QVERIFY(recent->count() > 0);
    QCOMPARE(recent->item(0)->data(Qt::UserRole).toString(), folder);
    recent->setCurrentRow(0);
    recent->setFocus();
    QTest::keyClick(recent, Qt::Key_Return);  // opens it
    QTRY_VERIFY(window_->volume() && !window_->busy());  // the project replays in a job
    QVERIFY(window_->windowTitle().contains("welcome.osteo"));
  }

  void everyParameterHasATooltip() {
    window_->openPhantom();
    QStringList missing;
    auto check = [&](QWidget* w) {
      // A row of spin boxes (a plane, a vector) is explained by its row.
      const bool explained = !w->toolTip().isEmpty() || (w->parentWidget() && !w->parentWidget()->toolTip().isEmpty());
      if (!explained) missing << QString("%1 '%2' in %3").arg(w->metaObject()->className(), w->objectName(),
                                                               w->parentWidget() ? w->parentWidget()->objectName() : "");
    };
    for (auto* w : window_->findChildren<QAbstractSpinBox*>()) check(w);
    for (auto* w : window_->findChildren<QComboBox*>()) check(w);
    for (auto* w : window_->findChildren<QCheckBox*>()) check(w);
    QVERIFY2(missing.isEmpty(), qPrintable(missing.join("\n")));
  }

  void helpShowsShortcutsAndAbout() {
    window_->openPhantom();
    // The tool buttons' SVG icons (resources/icons) render: Qt's SVG icon plugin is there.
    auto* brushButton = window_->findChild<QPushButton*>("tool-brush");
    QVERIFY(!brushButton->icon().isNull());
    const QImage icon = brushButton->icon().pixmap(32, 32).toImage();
    QVERIFY(!icon.isNull());
    int painted = 0;
    for (int y = 0; y < icon.height(); ++y)
      for (int x = 0; x < icon.width(); ++x) painted += qAlpha(icon.pixel(x, y)) > 0;
    QVERIFY2(painted > 50, "the brush icon rendered empty");
    QString about;
    QTimer::singleShot(300, [&] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        about = box->text();
        screenshot(box, "help-about");
        box->accept();
      }
    });
    for (QAction* a : window_->menuBar()->actions())
      if (a->text() == "&Help")
        for (QAction* h : a->menu()->actions())
          if (h->text().contains("About")) h->trigger();
    QVERIFY2(about.contains("ITK") && about.contains("VTK") && about.contains("TetGen") && about.contains("Qt"),
             qPrintable(about));
    int rows = 0;
    bool brush = false;
    QTimer::singleShot(300, [&] {
      auto* dialog = QApplication::activeModalWidget();
      QVERIFY(dialog);
      auto* table = dialog->findChild<QTableWidget*>("shortcuts");
      rows = table->rowCount();
      for (int r = 0; r < rows; ++r)
        brush |= table->item(r, 0)->text() == "B" && table->item(r, 1)->text().contains("brush", Qt::CaseInsensitive);
      screenshot(dialog, "help-shortcuts");
      dialog->close();
    });
    window_->activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(window_.get()));
    QTest::keyClick(window_.get(), Qt::Key_F1);
    QVERIFY(rows > 25);
    QVERIFY(brush);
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
    // Double-click: any view fills the window, and back.
    window_->setLayoutMode(app::Layout::Grid2x2);
    SliceView* sagittal = window_->sliceView(1);
    QTest::mouseDClick(sagittal, Qt::LeftButton, {}, sagittal->rect().center());
    QVERIFY(sagittal->isVisible());
    QVERIFY(!window_->sliceView(0)->isVisible() && !window_->view3D()->isVisible());
    QTest::qWait(100);
    screenshot(window_.get(), "sagittal-filling-the-window");
    QTest::mouseDClick(sagittal, Qt::LeftButton, {}, sagittal->rect().center());
    QVERIFY(window_->sliceView(0)->isVisible() && window_->view3D()->isVisible());
  }

  void loadingNeverStallsTheEventLoop() {
    const QString knee = QString(OSTEO_DATA) + "/vhf-knee";
    if (!QDir(knee).exists()) QSKIP("../shared/data/vhf-knee is absent: realdata GUI test skipped");
    QTest::qWait(300);  // the window's first paint (GL context creation) is not part of the job
    // While the scan loads, a 10 ms timer must never wait more than 100 ms.
    QElapsedTimer clock;
    qint64 last = 0, worst = 0;
    QTimer tick;
    connect(&tick, &QTimer::timeout, [&] {
      if (window_->loading()) worst = std::max(worst, clock.elapsed() - last);
      last = clock.elapsed();
    });
    clock.start();
    tick.start(10);
    window_->openScan(knee);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading(), 30000);
    tick.stop();
    QVERIFY2(worst <= 100, qPrintable(QString("the event loop stalled %1 ms while loading").arg(worst)));
    QCOMPARE(window_->sliceView(0)->sliceCount(), 350);
  }

  // The one job queue: jobs run one at a time in the order asked; the one Cancel button stops the
  // running job at once (its result dropped) and drops the queued ones; `always` runs for each.
  void jobsRunInOrderAndOneCancelDropsThemAll() {
    QWidget bar;
    auto* progress = new QProgressBar(&bar);
    auto* cancel = new QPushButton("Cancel", &bar);
    cancel->move(220, 0);
    bar.resize(320, 40);
    bar.show();
    QVERIFY(QTest::qWaitForWindowExposed(&bar));
    app::JobRunner jobs(progress, cancel, nullptr);
    std::vector<QString> order;
    int always = 0;
    auto quick = [](TaskContext& ctx) -> QString {
      ctx.progress(0.5);
      return {};
    };
    jobs.enqueue("first", quick, [&](const QString& e) { order.push_back("first" + e); }, [&] { ++always; });
    jobs.enqueue("second", [](TaskContext&) -> QString { return "went wrong"; },
                 [&](const QString& e) { order.push_back("second: " + e); }, [&] { ++always; });
    QVERIFY(jobs.busy());
    QTRY_VERIFY(!jobs.busy());
    QCOMPARE(order, (std::vector<QString>{"first", "second: went wrong"}));
    QCOMPARE(always, 2);
    QVERIFY(!cancel->isVisible());
    // A job that runs until it is cancelled, and one queued behind it.
    std::atomic<bool> stopped{false};
    jobs.enqueue("long", [&](TaskContext& ctx) -> QString {
      while (!ctx.cancelled()) QThread::msleep(5);
      stopped = true;
      return {};
    }, [&](const QString&) { order.push_back("long"); }, [&] { ++always; });
    jobs.enqueue("queued", quick, [&](const QString&) { order.push_back("queued"); }, [&] { ++always; });
    QTRY_VERIFY(cancel->isVisible());
    QElapsedTimer clock;
    clock.start();
    QTest::mouseClick(cancel, Qt::LeftButton);
    QVERIFY(!jobs.busy());
    QVERIFY(clock.elapsed() < 1000);
    QCOMPARE(always, 4);
    QTRY_VERIFY(stopped.load());
    QTest::qWait(50);
    QCOMPARE(order.size(), size_t(2));  // neither the cancelled job's result nor the dropped one
    QVERIFY(!cancel->isVisible());
    QVERIFY(!progress->isVisible());
  }

  void cancelStopsLoadingWithinASecond() {
    const QString knee = QString(OSTEO_DATA) + "/vhf-knee";
    if (!QDir(knee).exists()) QSKIP("../shared/data/vhf-knee is absent: realdata GUI test skipped");
    window_->setScan(phantom::phantomScan());
    window_->openScan(knee);
    QVERIFY(window_->loading());
    QTest::qWait(50);
    QElapsedTimer cancelClock;
    cancelClock.start();
    QPushButton* cancel = nullptr;
    for (auto* b : window_->findChildren<QPushButton*>())
      if (b->text() == "Cancel") cancel = b;
    QVERIFY(cancel && cancel->isVisible());
    QTest::mouseClick(cancel, Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading(), 1000);
    QVERIFY(cancelClock.elapsed() < 1000);
    QCOMPARE(window_->sliceView(0)->sliceCount(), 96);  // the phantom stays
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
    clickAndCheckTheOthersFollow(window_.get(), 0, 180, 270);
    wheel(axial, axial->rect().center(), -20);  // scroll down 20 slices
    QCOMPARE(window_->sliceView(1)->cursor3()[2], axial->slice());
    clickAndCheckTheOthersFollow(window_.get(), 1, 250, 300);
    clickAndCheckTheOthersFollow(window_.get(), 2, 330, 120);
    QTest::mouseMove(axial, axial->widgetPoint(100, 100).toPoint());
    QVERIFY(window_->statusText().contains("HU"));
    // Slice 165 (vhf.316.dcm) is cut off: the interpolation replaces it with its neighbours' mean.
    const int16_t before = window_->volume()->at(256, 300, 165);
    window_->replaceDefectiveSlices();
    const auto* v = window_->volume();
    QCOMPARE(long(v->at(256, 300, 165)), std::lround((v->at(256, 300, 164) + v->at(256, 300, 166)) / 2.0));
    QVERIFY(before != v->at(256, 300, 165) || v->at(256, 300, 164) == before);
    QVERIFY(window_->state().replaceDefective);
    QTest::qWait(300);
    screenshot(window_.get(), "vhf-knee-2x2");
  }

 private:
  std::unique_ptr<TestWindow> fixture_;  // the session folder
  std::unique_ptr<app::MainWindow> window_;
};

int main(int argc, char** argv) { return osteo::test::guiTestMain<WorkstationTest>(argc, argv); }

#include "WorkstationTest.moc"
