// Mesh inspection figures under Xvfb (software GL): the phantom tibia's truth meshed to about 200k
// tetrahedra, then the frame rate of rotating it clipped by a plane, the time from a histogram
// selection to the rendered 3D view, and the SDS surface recipe run in the GUI against
// `osteomesh-cli mesh --surface sds --no-tets` on the same label map, in the same run.
//   xvfb-run -a -s "-screen 0 1600x1200x24" mesh_gui_bench
#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QMouseEvent>
#include <QPushButton>
#include <QTimer>
#include <QWindow>
#include <vtkCamera.h>
#include <vtkRenderer.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "LabelPanel.h"
#include "BenchEventLoop.h"
#include "MainWindow.h"
#include "MeshPanel.h"
#include "QualityHistogramView.h"
#include "VolumeView3D.h"
#include "VtkRenderWidget.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"

using namespace osteo;
using bench::waitUntil;

namespace {


double seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  widgets::VtkRenderWidget::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  qputenv("OSTEOMESH_CLI", OSTEO_CLI);
  app::MainWindow w;
  w.show();
  while (!w.windowHandle() || !w.windowHandle()->isExposed()) app.processEvents(QEventLoop::AllEvents, 10);
  w.openPhantom();
  const auto ph = phantom::makeLimbPhantom({});
  *w.labels() = ph.truth;
  w.labelsEdited();
  w.labelPanel()->setActiveLabel(phantom::kTibiaLabel);
  w.setLayoutMode(app::Layout::OneLargeThreeSmall, 3);
  app::MeshPanel* panel = w.meshPanel();

  // SDS in the GUI (button to table) against the CLI on the same label map.
  double gui = 1e9, cli = 1e9;  // the best of three runs each
  for (int i = 0; i < 3; ++i)
    gui = std::min(gui, seconds([&] {
      panel->button("run-surface")->click();
      waitUntil([&] { return !w.busy(); }, 120000);
    }));
  const auto dir = std::filesystem::temp_directory_path() / "osteo-mesh-gui-bench";
  std::filesystem::create_directories(dir);
  const std::string labels = (dir / "truth.nii.gz").string();
  if (!io::writeLabelMap({ph.truth, segmentation::LabelTable::bones()}, labels)) return 2;
  const std::string cmd = std::string(OSTEO_CLI) + " mesh " + labels + " --label 6 --surface sds --no-tets --out " +
                          (dir / "cli").string() + " > /dev/null";
  for (int i = 0; i < 3; ++i) cli = std::min(cli, seconds([&] { (void)std::system(cmd.c_str()); }));
  double sdsStages = 0;
  for (const auto& st : w.surfaces().front().second.stages) sdsStages += st.seconds;
  std::printf("SDS surface recipe, phantom tibia (%lld iso triangles), best of 3: GUI job %.2f s (stages %.2f s), CLI mesh --no-tets "
              "%.2f s (it also reads the label map and writes files): GUI/CLI %.2f (goal <= 1)\n",
              (long long)w.surfaces().front().second.stages.front().stats.elements, gui, sdsStages, cli, gui / cli);

  // About 200k tetrahedra: L = 1.1 mm on the tibia's 34.5 cm^3.
  auto* size = panel->findChild<QDoubleSpinBox*>("size_mm");
  size->setValue(argc > 1 ? std::atof(argv[1]) : 1.1);
  const double tetSeconds = seconds([&] {
    panel->button("run-tets")->click();
    waitUntil([&] { return !w.busy(); }, 600000);
  });
  if (!w.tets()) {
    std::fprintf(stderr, "mesh_gui_bench: TetGen failed\n");
    return 2;
  }
  widgets::VolumeView3D* view = w.view3D();
  panel->button("add-plane")->click();  // through the middle: half the elements, cut faces shown
  view->repaint();
  const int64_t elements = w.tets()->summary.elements, shown = view->scene().shownElements();
  // Rotate the clipped mesh: each frame a camera step and a full render (grab) of the view.
  QElapsedTimer t;
  double total = 0, worst = 0;
  for (int i = 0; i < 60; ++i) {
    t.start();
    view->renderer()->GetActiveCamera()->Azimuth(3);
    const QImage frame = view->grabFramebuffer();
    const double ms = double(t.nsecsElapsed()) / 1e6;
    if (i >= 5) {  // the first frames upload the geometry
      total += ms;
      worst = std::max(worst, ms);
    }
  }
  std::printf("clipped mesh rotation (%lld tetrahedra, %lld kept by the plane, %lld triangles drawn, %dx%d view): "
              "%.1f frames/s mean, slowest frame %.0f ms (goal >= 20 frames/s); TetGen took %.1f s\n",
              (long long)elements, (long long)shown, (long long)view->scene().shownTriangles(), view->width(), view->height(),
              55 / (total / 1000), worst, tetSeconds);

  // Histogram selection to the rendered view: the lowest half of the rho bins, and the clear.
  auto* hist = panel->histogram();
  double selWorst = 0, selTotal = 0;
  for (int i = 0; i < 5; ++i) {
    t.start();
    QMouseEvent press(QEvent::MouseButtonPress, hist->binCentre(0), hist->mapToGlobal(hist->binCentre(0)), Qt::LeftButton,
                      Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(hist, &press);
    QMouseEvent release(QEvent::MouseButtonRelease, hist->binCentre(9 + i), hist->mapToGlobal(hist->binCentre(9 + i)),
                        Qt::LeftButton, Qt::NoButton, Qt::NoModifier);
    QApplication::sendEvent(hist, &release);
    const QImage frame = view->grabFramebuffer();
    const double ms = double(t.nsecsElapsed()) / 1e6;
    selTotal += ms;
    selWorst = std::max(selWorst, ms);
  }
  std::printf("histogram selection to rendered 3D view (%lld tetrahedra): mean %.0f ms, max %.0f ms (goal <= 200)\n",
              (long long)elements, selTotal / 5, selWorst);
  std::filesystem::remove_all(dir);
  return 0;
}
