// A first session (issue 16's benchmark): the vhf-knee right tibia from a fresh start to a deck
// CalculiX solves, driven with real mouse and key events the way the user guide and the "Next step"
// bar lead a new user, counting the user's actions (a click, a key, a drag, a wheel gesture, a field
// typed and confirmed) and the seconds the user waits on computation. Goal: at most 30 actions. A
// first-time user on a head CT took about 180 actions and 18 minutes.
//   xvfb-run -a -s "-screen 0 1600x1200x24" first_session_bench
#include <QAbstractItemView>
#include <QApplication>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QStandardPaths>
#include <QTest>
#include <QTimer>
#include <QWindow>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include "BenchEventLoop.h"
#include "ExportDialog.h"
#include "FilterPanel.h"
#include "GuidePanel.h"
#include "MainWindow.h"
#include "MeshPanel.h"
#include "SliceView.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VtkRenderWidget.h"

using namespace osteo;
using bench::waitUntil;

namespace {

using Clock = std::chrono::steady_clock;

// The user: every call is one action, as a person would count it.
struct User {
  static constexpr int kPauseMs = 150;  // a person's pace between actions (the views and the guide follow)
  app::MainWindow& w;
  int actions = 0;
  double waited = 0;  // seconds between an action and the window being idle again

  void click(QWidget* on, QPoint at) {
    QTest::mouseClick(on, Qt::LeftButton, {}, at);
    ++actions;
    QTest::qWait(kPauseMs);
  }
  void click(QPushButton* b) { click(b, b->rect().center()); }
  void key(QWidget* on, Qt::Key k, Qt::KeyboardModifiers mods = {}) {
    QTest::keyClick(on, k, mods);
    ++actions;
  }
  void type(QWidget* on, const QString& text) {  // into a field, then Enter
    QTest::keyClick(on, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(on, text);
    QTest::keyClick(on, Qt::Key_Return);
    ++actions;
  }
  void shiftDrag(QWidget* on, QPointF from, QPointF to) {
    QTest::mousePress(on, Qt::LeftButton, Qt::ShiftModifier, from.toPoint());
    for (int s = 1; s <= 4; ++s) {
      const QPointF p = from + (to - from) * (s / 4.0);
      QMouseEvent move(QEvent::MouseMove, p, on->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::ShiftModifier);
      QApplication::sendEvent(on, &move);
    }
    QTest::mouseRelease(on, Qt::LeftButton, Qt::ShiftModifier, to.toPoint());
    ++actions;
  }
  void scrollTo(widgets::SliceView* v, int64_t slice) {  // one wheel gesture
    const int steps = int(slice - v->slice());
    QWheelEvent e(v->rect().center(), v->mapToGlobal(QPointF(v->rect().center())), QPoint(), QPoint(0, 120 * steps), Qt::NoButton,
                  Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(v, &e);
    ++actions;
  }
  void tab(const char* dock) {  // a click on the panel's tab
    QDockWidget* d = w.findChild<QDockWidget*>(dock);
    d->raise();  // what the tab's click does (tab bars of docks are not addressable widgets)
    ++actions;
  }
  // File > ..., two clicks; `dialog` acts in the modal dialog the action opens.
  void menu(const QString& title, const QString& item, const std::function<void()>& dialog = {}) {
    QMenuBar* bar = w.menuBar();
    QAction* top = nullptr;
    for (QAction* a : bar->actions())
      if (QString(a->text()).remove('&') == title) top = a;
    click(bar, bar->actionGeometry(top).center());
    waitUntil([&] { return top->menu()->isVisible(); }, 5000);
    QAction* chosen = nullptr;
    for (QAction* a : top->menu()->actions())
      if (QString(a->text()).remove('&').startsWith(item)) chosen = a;
    if (dialog) QTimer::singleShot(300, dialog);
    click(top->menu(), top->menu()->actionGeometry(chosen).center());
  }
  // Waits for the window's jobs and the snake; the time counts as the user's wait.
  void waitIdle(int timeoutMs, const std::function<bool()>& also = [] { return true; }) {
    const auto t0 = Clock::now();
    QTest::qWait(50);
    waitUntil([&] { return !w.busy() && !w.loading() && !w.snakeRunner()->running() && also(); }, timeoutMs, 20);
    waited += std::chrono::duration<double>(Clock::now() - t0).count();
  }
};

}  // namespace

int main(int argc, char** argv) {
  const std::string knee = std::string(OSTEO_DATA) + "/vhf-knee";
  if (!std::filesystem::exists(knee)) {
    std::printf("SKIP: %s is absent\n", knee.c_str());
    return 0;
  }
  const auto session = std::filesystem::temp_directory_path() / ("osteo-first-session-" + std::to_string(::getpid()));
  std::filesystem::create_directories(session / "journal");
  qputenv("OSTEO_SESSION", QByteArray::fromStdString((session / "journal").string()));  // a fresh start: nothing to recover
  qputenv("OSTEOMESH_CLI", OSTEO_CLI);
  widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QStandardPaths::setTestModeEnabled(true);
  app::MainWindow w;
  w.show();
  while (!w.windowHandle() || !w.windowHandle()->isExposed()) app.processEvents(QEventLoop::AllEvents, 10);
  w.activateWindow();
  if (!QTest::qWaitForWindowActive(&w)) std::fprintf(stderr, "first_session_bench: the window did not become active\n");
  // A message box would stop a user; here it is printed, counted as the action that closes it, and closed.
  User u{w};
  QTimer boxes;
  QObject::connect(&boxes, &QTimer::timeout, [&] {
    if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
      std::printf("message box: %s\n", qPrintable(box->text()));
      ++u.actions;
      box->close();
    }
  });
  boxes.start(200);
  const auto start = Clock::now();
  auto step = [&](const char* what) {
    std::printf("%-44s %2d actions, %5.1f s waited; next: %s\n", what, u.actions, u.waited,
                qPrintable(w.guidePanel()->hint().left(60)));
    std::fflush(stdout);
  };

  // Open the DICOM folder: File > Open DICOM folder, the folder's path typed in the dialog.
  u.menu("File", "Open DICOM folder", [&] {
    auto* dialog = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
    if (!dialog) return;
    u.type(dialog->findChild<QLineEdit*>("fileNameEdit"), QString::fromStdString(knee));
  });
  u.waitIdle(60000, [&] { return w.volume() != nullptr; });
  // Xvfb has no window manager to give the window back its focus once the dialog closes.
  w.activateWindow();
  if (!QTest::qWaitForWindowActive(&w)) std::fprintf(stderr, "first_session_bench: the window did not become active\n");
  step("open the scan");
  // The defective slice 165 the slice check flags: the Next step bar offers to mend it.
  waitUntil([&] { return w.guidePanel()->step() == app::GuidePanel::Mend; }, 3000);
  u.click(w.guidePanel()->findChild<QPushButton*>("guide-show-me"));
  u.waitIdle(30000);
  step("replace the defective slice");
  // The right tibia's box in the axial view.
  widgets::SliceView* axial = w.sliceView(0);
  u.shiftDrag(axial, axial->widgetPoint(80, 170), axial->widgetPoint(279, 369));
  step("draw the ROI");
  // The preset: a click opens its list, a click picks the tibia.
  auto* preset = w.findChild<QDockWidget*>("intensity-region")->findChild<QComboBox*>();
  u.click(preset, preset->rect().center());
  waitUntil([&] { return preset->view()->isVisible(); }, 3000);
  QTest::qWait(400);  // the list ignores a release right after it opens (so a press-drag-release picks)
  const QModelIndex tibia = preset->model()->index(preset->findText("tibia"), 0);
  preset->view()->scrollTo(tibia);
  u.click(preset->view()->viewport(), preset->view()->visualRect(tibia).center());
  if (preset->currentText() != "tibia") {
    std::printf("the preset list did not take the click (%s)\n", qPrintable(preset->currentText()));
    return 1;
  }
  u.waitIdle(5000);
  step("choose the tibia preset");
  // Its filter chain applied to the volume (Filters panel).
  u.tab("filters");
  for (auto* b : w.filterPanel()->findChildren<QPushButton*>())
    if (b->text() == "Apply to volume") u.click(b);
  u.waitIdle(300000);
  step("apply the preset's filters");
  // Bubbles: the bubble tool's key, their radius, three clicks along the shaft.
  u.tab("snake");
  u.key(axial, Qt::Key_S);
  auto* radius = w.snakePanel()->findChild<QDoubleSpinBox*>("bubble-radius");
  u.click(radius, radius->rect().center());
  u.type(radius, "12");
  for (const Index3& c : {Index3{200, 282, 100}, Index3{190, 277, 180}, Index3{180, 270, 260}}) {
    u.scrollTo(axial, c[2]);
    u.click(axial, axial->widgetPoint(double(c[0]), double(c[1])).toPoint());
  }
  step("place three bubbles");
  if (w.bubbles().size() != 3) {
    std::printf("%zu bubbles placed, not 3\n", w.bubbles().size());
    return 1;
  }
  // Play to the preset's maximum, then Finish.
  u.click(w.snakePanel()->playButton());
  u.waitIdle(600000, [&] { return w.snakeRunner()->latest().status.iterations > 0; });
  step("play the snake");
  u.click(w.snakePanel()->finishButton());
  u.tab("labels");
  u.click(w.toolPanel()->button("keep-largest"));
  u.waitIdle(30000);
  step("finish and keep the largest part");
  // Surfaces, tetrahedra, export.
  u.tab("mesh");
  u.click(w.meshPanel()->button("run-surface"));
  u.waitIdle(600000);
  step("make the surface");
  u.click(w.meshPanel()->button("run-tets"));
  u.waitIdle(600000);
  step("make the tetrahedra");
  const std::string deck = (session / "deck").string();
  std::filesystem::create_directories(deck);
  QTimer::singleShot(300, [&] {
    auto* dialog = qobject_cast<app::ExportDialog*>(QApplication::activeModalWidget());
    if (!dialog) return;
    u.click(dialog->folderEdit(), dialog->folderEdit()->rect().center());
    QTest::keyClick(dialog->folderEdit(), Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(dialog->folderEdit(), QString::fromStdString(deck));
    ++u.actions;
    u.click(dialog->findChild<QPushButton*>("export-ok"));
  });
  u.click(w.meshPanel()->button("export"));
  u.waitIdle(120000);
  step("export the deck");
  const double total = std::chrono::duration<double>(Clock::now() - start).count();

  const std::string name = w.lastExport() ? w.lastExport()->name : "";
  if (w.tets()) std::printf("%lld tetrahedra\n", (long long)w.tets()->summary.elements);
  const int solved = name.empty() ? -1 : std::system(("cd '" + deck + "' && ccx -i " + name + " > ccx.log 2>&1").c_str());
  const bool ok = solved == 0 && std::filesystem::exists(deck + "/" + name + ".dat");
  std::printf("\nvhf-knee right tibia, fresh start to a solved deck: %d user actions (goal <= 30; a first-time user on a "
              "head CT: about 180), %.0f s waiting on computation, %.0f s in all; deck %s/%s.inp %s\n",
              u.actions, u.waited, total, deck.c_str(), name.c_str(), ok ? "solved by CalculiX" : "NOT SOLVED");
  w.close();
  std::filesystem::remove_all(session);
  return ok ? 0 : 1;
}
