// Interactive segmentation figures under Xvfb (software GL) on vhf-knee: a brush stroke from mouse
// event to rendered view, the snake's screen updates per second on the right tibia's 200x200x350 ROI,
// the live aniso preview of one 512^2 slice, and the memory of 100 undo steps of brush strokes.
//   xvfb-run -a -s "-screen 0 1600x1200x24" segmentation_bench [SCAN]
#include <QApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMouseEvent>
#include <QTimer>
#include <QUndoStack>
#include <QWindow>
#include <algorithm>
#include <cstdio>

#include "FilterPanel.h"
#include "BenchEventLoop.h"
#include "MainWindow.h"
#include "SliceView.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VtkRenderWidget.h"
#include "pipeline/FilterChain.h"

using namespace osteo;
using bench::waitUntil;

namespace {


void send(QWidget* w, QEvent::Type type, QPointF p, Qt::MouseButtons buttons) {
  QMouseEvent e(type, p, w->mapToGlobal(p), type == QEvent::MouseMove ? Qt::NoButton : Qt::LeftButton, buttons,
                Qt::NoModifier);
  QApplication::sendEvent(w, &e);
}

}  // namespace

int main(int argc, char** argv) {
  widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  const QString scan = argc > 1 ? argv[1] : QString(OSTEO_DATA) + "/vhf-knee";
  app::MainWindow w;
  w.show();
  while (!w.windowHandle() || !w.windowHandle()->isExposed()) app.processEvents(QEventLoop::AllEvents, 10);
  w.openScan(scan);
  waitUntil([&] { return !w.loading(); }, 60000);
  if (!w.volume()) {
    std::fprintf(stderr, "segmentation_bench: could not open %s\n", qPrintable(scan));
    return 2;
  }
  const auto& dims = w.volume()->geom.dims;
  widgets::SliceView* axial = w.sliceView(0);

  // 1. Brush strokes: every mouse move paints and the view renders (grab) before the next event.
  w.toolPanel()->setTool(widgets::SliceTool::Brush);
  double worst = 0, total = 0;
  int moves = 0;
  QElapsedTimer t;
  for (int s = 0; s < 100; ++s) {
    const double v = 150 + 2.5 * s;
    send(axial, QEvent::MouseButtonPress, axial->widgetPoint(150, v), Qt::LeftButton);
    for (int m = 0; m <= 20; ++m) {
      t.start();
      send(axial, QEvent::MouseMove, axial->widgetPoint(150 + 10 * m, v), Qt::LeftButton);
      const QPixmap shot = axial->grab();
      const double ms = double(t.nsecsElapsed()) / 1e6;
      total += ms;
      worst = std::max(worst, ms);
      ++moves;
    }
    send(axial, QEvent::MouseButtonRelease, axial->widgetPoint(350, v), Qt::NoButton);
  }
  const int64_t undoBytes = w.document().undoBytes();
  std::printf("brush stroke to screen (9-voxel disc, %dx%d axial view of a %lldx%lld slice): mean %.2f ms, max %.2f ms "
              "per mouse move over %d moves (goal <= 16)\n",
              axial->width(), axial->height(), (long long)dims[0], (long long)dims[1], total / moves, worst, moves);
  std::printf("memory of %d undo steps of brush strokes: %.1f kB = %.4f %% of the int16 volume (%.0f MB) "
              "(goal <= 5 %%)\n",
              w.undoStack()->count(), double(undoBytes) / 1024.0, 100.0 * double(undoBytes) / double(w.volume()->bytes()),
              double(w.volume()->bytes()) / 1048576.0);
  w.toolPanel()->setTool(widgets::SliceTool::Navigate);

  // 2. Live preview of one 512^2 slice with the reference's aniso chain (N 10, kappa 40, lambda 0.25),
  // slice-wise axially so the preview slice is the 512^2 one; from the parameter change to the view.
  w.filterPanel()->setChain({image::AnisoParams{10, 40, 0.25, image::Plane::Axial}});
  w.filterPanel()->setPreviewMode(widgets::PreviewMode::After);
  waitUntil([&] { return axial->previewMode() == widgets::PreviewMode::After; }, 10000);
  double previewWorst = 0, previewTotal = 0;
  for (int i = 0; i < 5; ++i) {
    axial->setPreview(nullptr, -1, widgets::PreviewMode::Off);
    t.start();
    w.filterPanel()->setChain({image::AnisoParams{10, 40.0 + i, 0.25, image::Plane::Axial}});
    emit w.filterPanel()->chainChanged();
    waitUntil([&] { return axial->previewMode() == widgets::PreviewMode::After; }, 10000);
    axial->repaint();
    const double ms = double(t.nsecsElapsed()) / 1e6;
    previewTotal += ms;
    previewWorst = std::max(previewWorst, ms);
  }
  TaskContext ctx;
  t.start();
  auto slice = pipeline::previewSlice(*w.volume(), {image::AnisoParams{10, 40, 0.25, image::Plane::Axial}}, 2, dims[2] / 2, ctx);
  const double coreMs = double(t.nsecsElapsed()) / 1e6;
  std::printf("live aniso preview of one %lldx%lld slice: change -> shown mean %.0f ms, max %.0f ms, of which %d ms "
              "debounce; the filter itself %.0f ms (goal <= 200)\n",
              (long long)dims[0], (long long)dims[1], previewTotal / 5, previewWorst, 50, coreMs);
  w.filterPanel()->setPreviewMode(widgets::PreviewMode::Off);

  // 3. The snake on the right tibia's ROI: screen updates per second while it plays.
  w.setRoi(image::Box{{80, 170, 0}, {279, 369, 349}});
  w.setBubbles({{{200, 282, 100}, 12}, {{190, 277, 180}, 12}, {{180, 270, 260}, 12}}, 0);
  int frames = 0;
  QObject::connect(w.snakeRunner(), &app::SnakeRunner::frame, [&] { ++frames; });
  QElapsedTimer snake;
  snake.start();
  emit w.snakePanel()->playToggled(true);
  waitUntil([&] { return w.snakeRunner()->latest().status.iterations > 0; }, 60000);
  const double startup = double(snake.elapsed());
  const int framesAtStart = frames, itAtStart = w.snakeRunner()->latest().status.iterations;
  snake.start();
  waitUntil([&] { return !w.snakeRunner()->running(); }, 6000);  // 6 s, or the end of the run
  const double seconds = double(snake.elapsed()) / 1000.0;
  const int shownFrames = frames - framesAtStart;
  const int iterations = w.snakeRunner()->latest().status.iterations - itAtStart;
  emit w.snakePanel()->playToggled(false);
  waitUntil([&] { return !w.snakeRunner()->running(); }, 10000);
  std::printf("snake on a 200x200x350 ROI (3 bubbles, right tibia): %.1f screen updates/s, %.1f iterations/s over "
              "%.1f s; first moving contour %.0f ms after Play (speed map, level set, solver set-up) "
              "(goal >= 10 updates/s)\n",
              shownFrames / seconds, iterations / seconds, seconds, startup);
  return 0;
}
