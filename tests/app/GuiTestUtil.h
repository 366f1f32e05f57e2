#pragma once
// Helpers of the GUI tests: real mouse, wheel and key events on widgets, menus and file dialogs, and screenshots.
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLineEdit>
#include <QMenuBar>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPushButton>
#include <QStandardPaths>
#include <QStyle>
#include <QStyleOptionButton>
#include <QTimer>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <memory>
#include <utility>

#include "../core/TempDir.h"
#include "MainWindow.h"
#include "SliceView.h"
#include "VtkRenderWidget.h"

namespace osteo::test {

using widgets::SliceView;

inline void wheel(QWidget* w, QPointF at, int steps, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QWheelEvent e(at, w->mapToGlobal(at), QPoint(), QPoint(0, 120 * steps), Qt::NoButton, mods, Qt::NoScrollPhase, false);
  QApplication::sendEvent(w, &e);
}

// A left-button drag through `points` with real press, move and release events.
inline void drag(QWidget* w, const std::vector<QPointF>& points, Qt::KeyboardModifiers mods = Qt::NoModifier) {
  QTest::mousePress(w, Qt::LeftButton, mods, points.front().toPoint());
  for (const QPointF& p : points) {
    QMouseEvent move(QEvent::MouseMove, p, w->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, mods);
    QApplication::sendEvent(w, &move);
  }
  QTest::mouseRelease(w, Qt::LeftButton, mods, points.back().toPoint());
}

inline void click(QAbstractButton* b) { QTest::mouseClick(b, Qt::LeftButton, {}, b->rect().center()); }
// A check box: on its indicator (the box may be wider than its text, and a click past the text misses).
inline void click(QCheckBox* c) {
  QStyleOptionButton o;
  o.initFrom(c);
  QTest::mouseClick(c, Qt::LeftButton, {}, c->style()->subElementRect(QStyle::SE_CheckBoxIndicator, &o, c).center());
}

inline void shiftDrag(QWidget* w, QPointF from, QPointF to) {
  std::vector<QPointF> points;
  for (int s = 0; s <= 4; ++s) points.push_back(from + (to - from) * (s / 4.0));
  drag(w, points, Qt::ShiftModifier);
}

// Clicks the in-plane voxel (u, v) of slice view `which` (0 axial, 1 sagittal, 2 coronal) and checks
// that the views normal to u and to v now show slices u and v.
inline void clickAndCheckTheOthersFollow(app::MainWindow* w, int which, int u, int v) {
  static constexpr int kNormal[3] = {2, 0, 1}, kU[3] = {0, 1, 0}, kV[3] = {1, 2, 2};
  SliceView* view = w->sliceView(which);
  const QPoint at = view->widgetPoint(u, v).toPoint();
  // Where voxels are smaller than a pixel the click lands on the voxel under that pixel.
  const QPointF uv = view->inPlane(at);
  const auto hitU = int64_t(std::floor(uv.x() + 0.5)), hitV = int64_t(std::floor(uv.y() + 0.5));
  QVERIFY(std::abs(hitU - u) <= 1 && std::abs(hitV - v) <= 1);
  QTest::mouseClick(view, Qt::LeftButton, {}, at);
  for (int other = 0; other < 3; ++other) {
    if (kNormal[other] == kU[which]) QCOMPARE(w->sliceView(other)->slice(), hitU);
    if (kNormal[other] == kV[which]) QCOMPARE(w->sliceView(other)->slice(), hitV);
  }
}

// Types `hu` into the intensity region's lower threshold and confirms it with Return, as a user does.
// Types a value into the spin box named `name`, as a user does: select its number, type, Return.
inline void typeIntoSpinBox(QWidget* w, const char* name, double value) {
  auto* box = w->findChild<QDoubleSpinBox*>(name);
  QVERIFY(box);
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, QString::number(value));
  QTest::keyClick(box, Qt::Key_Return);
  QCOMPARE(box->value(), value);
}

inline void typeLowerThreshold(app::MainWindow* w, double hu) { typeIntoSpinBox(w, "region-lower", hu); }

inline void screenshot(QWidget* w, const QString& name) {
  // As the window looks once the event loop has run: widgets replaced meanwhile (a table's cell
  // widgets) are deleted only then, and would show at their old places.
  QCoreApplication::sendPostedEvents(nullptr, QEvent::DeferredDelete);
  QCoreApplication::processEvents();
  QDir().mkpath(OSTEO_SCREENSHOTS);
  QVERIFY(w->grab().save(QString(OSTEO_SCREENSHOTS) + "/" + name + ".png"));
}

// Opens a menu of the window's menu bar and picks the action whose text starts with `action`, by mouse.
inline void chooseFromMenu(QMainWindow* window, const QString& menu, const QString& action) {
  QMenuBar* bar = window->menuBar();
  QAction* title = nullptr;
  for (QAction* a : bar->actions())
    if (QString(a->text()).remove('&') == QString(menu).remove('&')) title = a;
  QVERIFY2(title, qPrintable(menu));
  QTest::mouseClick(bar, Qt::LeftButton, {}, bar->actionGeometry(title).center());
  QTRY_VERIFY(title->menu()->isVisible());
  QAction* chosen = nullptr;
  for (QAction* a : title->menu()->actions())
    if (QString(a->text()).remove('&').startsWith(QString(action).remove('&'))) chosen = a;
  QVERIFY2(chosen && chosen->isEnabled(), qPrintable(action));
  QTest::mouseClick(title->menu(), Qt::LeftButton, {}, title->menu()->actionGeometry(chosen).center());
}

// Types `path` into the file dialog that opens within the next moment and accepts it, by keys.
inline void typeIntoNextFileDialog(const QString& path, const QString& shot = {}) {
  QTimer::singleShot(300, [path, shot] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    QVERIFY(dialog);
    auto* name = dialog->findChild<QLineEdit*>("fileNameEdit");  // Qt's own dialog under Xvfb
    QVERIFY(name);
    name->selectAll();
    QTest::keyClicks(name, path);
    if (!shot.isEmpty()) screenshot(dialog, shot);
    QTest::keyClick(name, Qt::Key_Return);
  });
}


// Closes any message box that opens (a test must not hang on a modal error) and keeps its text,
// so the test can fail with it.
class MessageBoxWatch : public QObject {
 public:
  MessageBoxWatch() {
    timer_.setInterval(100);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
        text_ += box->text() + "\n";
        box->close();
      }
    });
    timer_.start();
  }
  const QString& text() const { return text_; }
  QString take() { return std::exchange(text_, QString()); }  // the boxes' text so far, then none

 private:
  QTimer timer_;
  QString text_;
};

// A window of its own session folder (so no test sees another's journal), shown and exposed.
struct TestWindow {
  std::unique_ptr<TempDir> session = std::make_unique<TempDir>();
  std::unique_ptr<app::MainWindow> window;
  TestWindow() {
    qputenv("OSTEO_SESSION", QByteArray::fromStdString(session->path().string()));
    window = std::make_unique<app::MainWindow>();
    window->show();
    if (!QTest::qWaitForWindowExposed(window.get())) qWarning("the test window was not exposed");
  }
};

// main() of a GUI test program: VTK's GL format, the application, settings kept out of the user's.
template <class Test>
int guiTestMain(int argc, char** argv) {
  widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);  // settings (recent files) under ~/.qttest
  Test t;
  return QTest::qExec(&t, argc, argv);
}

}  // namespace osteo::test
