// Workstation figures under Xvfb (software GL): launch to the first vhf-knee image, memory after
// opening it, slice-scrolling frame time at 512^2 with the crosshair, the longest event-loop gap
// while the scan loads, and the memory of a snake session on the whole scan (vhf-knee: both tibiae
// and fibulae competing).   xvfb-run -a -s "-screen 0 1600x1200x24" gui_bench [SCAN]
#include <QApplication>
#include <QPushButton>
#include <QSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QTimer>
#include <QWheelEvent>
#include <QWindow>
#include <algorithm>
#include <cstdio>

#include "MainWindow.h"
#include "SliceView.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "VtkRenderWidget.h"
#include "base/Memory.h"

int main(int argc, char** argv) {
  QElapsedTimer launch;
  launch.start();
  osteo::widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  const QString scan = argc > 1 ? argv[1] : QString(OSTEO_DATA) + "/vhf-knee";
  osteo::app::MainWindow w;
  w.show();
  while (!w.windowHandle() || !w.windowHandle()->isExposed()) app.processEvents(QEventLoop::AllEvents, 10);
  for (int i = 0; i < 20; ++i) app.processEvents(QEventLoop::AllEvents, 10);  // first paint, GL context
  const qint64 shown = launch.elapsed();
  const double baseMb = double(osteo::currentResidentBytes()) / 1048576.0;
  qint64 last = launch.elapsed(), worst = 0;
  QTimer tick;
  QObject::connect(&tick, &QTimer::timeout, [&] {
    if (w.loading()) worst = std::max(worst, launch.elapsed() - last);
    last = launch.elapsed();
  });
  tick.start(10);
  w.openScan(scan);
  {  // wait in a real event loop (a processEvents spin would itself take a core from the job)
    QEventLoop loop;
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, [&] {
      if (!w.loading()) loop.quit();
    });
    poll.start(10);
    loop.exec();
  }
  auto* axial = w.sliceView(0);
  axial->repaint();
  const qint64 firstImage = launch.elapsed();
  tick.stop();
  if (axial->sliceCount() == 0) {
    std::fprintf(stderr, "gui_bench: could not open %s\n", qPrintable(scan));
    return 2;
  }
  const double rssMb = double(osteo::currentResidentBytes()) / 1048576.0;
  const double volMb = double(w.volume()->bytes()) / 1048576.0;
  // Scroll 100 slices, rendering each frame synchronously.
  QElapsedTimer frame;
  double total = 0, maxMs = 0;
  for (int i = 0; i < 100; ++i) {
    const QPointF c = axial->rect().center();
    QWheelEvent e(c, axial->mapToGlobal(c), QPoint(), QPoint(0, i < 50 ? 120 : -120), Qt::NoButton, Qt::NoModifier,
                  Qt::NoScrollPhase, false);
    frame.start();
    QApplication::sendEvent(axial, &e);
    const QPixmap shot = axial->grab();  // renders the whole view (slice image, crosshair, overlays)
    const double ms = double(frame.nsecsElapsed()) / 1e6;
    total += ms;
    maxMs = std::max(maxMs, ms);
  }
  // A snake session on the whole scan (no ROI): four competing bones, 50 iterations, as the
  // segment benchmark's bubbles place them in vhf-knee.
  double sessionMb = 0, sessionPeakMb = 0;
  if (!(argc > 1)) {
    std::vector<osteo::segmentation::Bubble> bubbles;
    const int seeds[12][5] = {{200, 282, 100, 12, 6}, {190, 277, 180, 12, 6},  {180, 270, 260, 12, 6},
                              {300, 270, 60, 12, 16}, {315, 265, 150, 12, 16}, {326, 256, 250, 12, 16},
                              {189, 311, 105, 4, 7},  {177, 313, 195, 4, 7},   {167, 311, 255, 4, 7},
                              {325, 294, 105, 4, 17}, {338, 295, 195, 4, 17},  {347, 293, 255, 4, 17}};
    for (const auto& b : seeds) bubbles.push_back({{b[0], b[1], b[2]}, double(b[3]), uint8_t(b[4])});
    w.setBubbles(bubbles, 0);
    w.snakePanel()->findChild<QSpinBox*>()->setValue(50);
    w.snakePanel()->stepButton()->click();
    QEventLoop loop;
    QTimer poll;
    QObject::connect(&poll, &QTimer::timeout, [&] {
      if (!w.snakeRunner()->running() && w.snakeRunner()->latest().status.iterations >= 50) loop.quit();
    });
    poll.start(20);
    loop.exec();
    sessionMb = double(osteo::currentResidentBytes()) / 1048576.0;
    sessionPeakMb = double(osteo::peakResidentBytes()) / 1048576.0;
  }
  std::printf("launch to first image: %lld ms (window shown at %lld ms) (goal <= 3000)\n", (long long)firstImage,
              (long long)shown);
  std::printf("memory after opening: %.0f MB resident = %.2f x the int16 volume (%.0f MB) (goal <= 2x); "
              "%.0f MB before opening, so the scan costs %.2f x\n",
              rssMb, rssMb / volMb, volMb, baseMb, (rssMb - baseMb) / volMb);
  std::printf("slice scroll frame (axial %dx%d widget, 512^2 slice + crosshair): mean %.1f ms, max %.1f ms (goal <= 16)\n",
              axial->width(), axial->height(), total / 100, maxMs);
  std::printf("longest event-loop gap while loading: %lld ms (goal <= 100)\n", (long long)worst);
  if (sessionMb > 0)
    std::printf("snake session on the whole scan (four bones, 50 iterations): %.0f MB resident, peak %.0f MB = the empty "
                "process (%.0f MB) + %.2f x the int16 volume (goal <= 2.5x)\n",
                sessionMb, sessionPeakMb, baseMb, (sessionPeakMb - baseMb) / volMb);
  return 0;
}
