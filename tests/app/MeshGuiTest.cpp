// Meshing in the workstation driven like a user under Xvfb: from the phantom scan, segment the tibia
// with the snake, make its SDS surface and the tetrahedra with buttons, select elements from the
// quality histogram, colour by quality, clip by Ctrl-dragging in the 3D view, pick an element, export
// through the dialog and solve the deck with CalculiX. On vhf-knee (realdata) the same flow on the
// right tibia. Screenshots of each mode go to OSTEO_SCREENSHOTS.
#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QFileDialog>
#include <QMenu>
#include <QMenuBar>
#include <QStatusBar>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QScrollArea>
#include <QSpinBox>
#include <QTimer>

#include "../core/CalculixDat.h"
#include "../core/TempDir.h"
#include "ExportDialog.h"
#include "FilterPanel.h"
#include <QStandardPaths>

#include "GuiTestUtil.h"
#include "LabelPanel.h"
#include "MeshPanel.h"
#include "QualityHistogramView.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "VolumeView3D.h"
#include "VtkRenderWidget.h"
#include <vtkCamera.h>
#include <vtkRenderer.h>
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"

#include <fstream>
#include <nlohmann/json.hpp>

using namespace osteo;
using namespace osteo::test;

class MeshGuiTest : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    qputenv("OSTEOMESH_CLI", OSTEO_CLI);  // the tetgen worker
    session_ = std::make_unique<test::TempDir>();
    qputenv("OSTEO_SESSION", QByteArray::fromStdString(session_->path().string()));
    window_ = std::make_unique<app::MainWindow>();
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
  }
  void cleanupTestCase() {
    window_.reset();
    session_.reset();
  }

  // Segments the tibia: preset, bubbles, the snake to its maximum, Finish, fill holes, largest part.
  // With `clicks`, the preset is chosen by keyboard and the bubbles placed by clicks with the bubble tool.
  void segment(const std::vector<segmentation::Bubble>& bubbles, double lower, int iterations, bool clicks = false) {
    if (clicks) {
      auto* preset = window_->findChild<QDockWidget*>("intensity-region")->findChild<QComboBox*>();
      preset->setFocus();
      QTest::keyClick(preset, Qt::Key_T);
      QCOMPARE(preset->currentText(), QString("tibia"));
    } else {
      QVERIFY(window_->applyPreset("tibia"));
    }
    // The preset's filter chain (aniso, Table 9.5) applied to the scan, as the recipe does.
    window_->findChild<QDockWidget*>("filters")->raise();
    for (auto* b : window_->filterPanel()->findChildren<QPushButton*>())
      if (b->text() == "Apply to volume") click(b);
    // A bound, not a figure: on vhf-knee the diffusion takes 20-40 s alone, more beside other tests.
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 180000);
    QCOMPARE(window_->state().edits.back()["op"].get<std::string>(), std::string("filter"));
    auto* lowerBox = window_->findChild<QDoubleSpinBox*>("region-lower");
    lowerBox->setValue(lower);
    window_->findChild<QDockWidget*>("snake")->raise();
    if (clicks) {
      window_->findChild<QDockWidget*>("labels")->raise();
      click(window_->toolPanel()->button("tool-bubble"));
      window_->findChild<QDockWidget*>("snake")->raise();
      widgets::SliceView* axial = window_->sliceView(0);
      for (const auto& b : bubbles) {
        window_->snakePanel()->findChild<QDoubleSpinBox*>("bubble-radius")->setValue(b.radiusMm);
        wheel(axial, axial->rect().center(), int(b.center[2] - axial->slice()));
        QTest::mouseClick(axial, Qt::LeftButton, {}, axial->widgetPoint(double(b.center[0]), double(b.center[1])).toPoint());
      }
      QCOMPARE(window_->bubbles().size(), bubbles.size());
      for (size_t i = 0; i < bubbles.size(); ++i) {  // within a voxel of the aim: clicks land on pixels
        for (int a = 0; a < 2; ++a) QVERIFY(std::abs(window_->bubbles()[i].center[size_t(a)] - bubbles[i].center[size_t(a)]) <= 1);
        QCOMPARE(window_->bubbles()[i].center[2], bubbles[i].center[2]);
      }
      click(window_->toolPanel()->button("tool-navigate"));
    } else {
      window_->setBubbles(bubbles, 0);
    }
    window_->snakePanel()->findChild<QSpinBox*>()->setValue(iterations);  // Step size
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations > 0, 120000);
    click(window_->snakePanel()->finishButton());
    window_->findChild<QDockWidget*>("labels")->raise();
    click(window_->toolPanel()->button("fill-holes"));
    click(window_->toolPanel()->button("keep-largest"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    QVERIFY(std::count(window_->labels()->data.begin(), window_->labels()->data.end(), 6) > 1000);
  }

  void mesh(double sizeMm) {
    window_->findChild<QDockWidget*>("mesh")->raise();
    app::MeshPanel* panel = window_->meshPanel();
    QCOMPARE(panel->checkedLabels(), std::vector<uint8_t>{6});  // the active label, tibia
    click(panel->button("run-surface"));
    QVERIFY(window_->busy());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 120000);
    QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
    QCOMPARE(window_->surfaces().size(), size_t(1));
    QVERIFY(panel->stageTable()->rowCount() >= 4);  // isosurface, smooth, decimate, smooth2 (+ repair)
    QVERIFY2(panel->report()->toPlainText().contains("Watertight"), qPrintable(panel->report()->toPlainText()));
    screenshot(window_.get(), "mesh-surface-sds");
    panel->shownBox()->setCurrentIndex(3);  // side by side: iso, smoothed, final
    QCOMPARE(window_->view3D()->scene().visibleSurfaces(), 3);
    screenshot(window_.get(), "mesh-surface-side-by-side");
    panel->shownBox()->setCurrentIndex(2);
    QCOMPARE(window_->view3D()->scene().visibleSurfaces(), 1);
    // The surface follows its label's visibility in the label list.
    auto* labels = window_->labelPanel()->tableWidget();
    labels->item(5, 0)->setCheckState(Qt::Unchecked);  // tibia
    QCOMPARE(window_->view3D()->scene().visibleSurfaces(), 0);
    labels->item(5, 0)->setCheckState(Qt::Checked);
    QCOMPARE(window_->view3D()->scene().visibleSurfaces(), 1);
    // The trackball: a drag turns the camera.
    widgets::VolumeView3D* view = window_->view3D();
    double before[3], after[3];
    view->renderer()->GetActiveCamera()->GetPosition(before);
    drag(view, {view->rect().center(), view->rect().center() + QPointF(20, 0), view->rect().center() + QPointF(80, 0)});
    view->renderer()->GetActiveCamera()->GetPosition(after);
    QVERIFY(std::abs(after[0] - before[0]) + std::abs(after[1] - before[1]) + std::abs(after[2] - before[2]) > 1);
    view->viewFrom(widgets::VolumeView3D::Direction::Anterior);
    window_->setLayoutMode(app::Layout::OneLargeThreeSmall, 3);  // the 3D view large
    auto* size = window_->meshPanel()->findChild<QDoubleSpinBox*>("size_mm");
    QVERIFY(size);
    size->setValue(sizeMm);
    click(panel->button("run-tets"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 120000);
    QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
    QVERIFY(window_->tets());
    QVERIFY(window_->tets()->summary.elements > 500);
    QVERIFY(panel->findChild<QLabel*>("tet-summary")->text().contains("elements"));
  }

  void exportAndSolve(const QString& folder) {
    // The export dialog, driven by a user's clicks once it is up.
    bool driven = false;
    QTimer::singleShot(200, [&] {
      auto* dialog = qobject_cast<app::ExportDialog*>(QApplication::activeModalWidget());
      QVERIFY(dialog);
      dialog->folderEdit()->setText(folder);
      dialog->findChild<QLineEdit*>("export-name")->setText("tibia");
      for (const char* f : {"inp", "msh", "vtu", "stl", "ply", "obj"})
        if (!dialog->formatBox(f)->isChecked()) click(dialog->formatBox(f));
      screenshot(dialog, "mesh-export-dialog");
      click(dialog->findChild<QPushButton*>("export-ok"));
      driven = true;
    });
    click(window_->meshPanel()->button("export"));
    QVERIFY(driven);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 60000);
    QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
    QVERIFY(window_->lastExport().has_value());
    for (const char* f : {"tibia.inp", "tibia.msh", "tibia.vtu", "tibia.stl", "tibia.ply", "tibia.obj"})
      QVERIFY2(QFile::exists(folder + "/" + f), f);
    const auto solved = test::runCommand("cd " + folder.toStdString() + " && ccx -i tibia");
    QVERIFY2(solved.status == 0, solved.out.c_str());
    const double u = test::maxDisplacement(folder.toStdString() + "/tibia.dat");
    qInfo("CalculiX solved the exported deck: largest displacement %.4g mm", u);
    QVERIFY(u > 1e-6 && u < 10);
  }

  void phantomFromScanToSolvedDeck() {
    window_->openPhantom();
    const auto ph = phantom::makeLimbPhantom({});
    segment(ph.tibiaBubbles, 650, 300);
    mesh(3.0);
    app::MeshPanel* panel = window_->meshPanel();
    widgets::VolumeView3D* view = window_->view3D();
    // The quality warning shows exactly when an element misses the FE-ready bounds, with their count.
    int64_t offending = 0;
    for (const auto& q : window_->tets()->quality) offending += q.minDihedralDeg < 10 || q.rho < 0.15 || q.volume <= 0;
    auto* warning = panel->findChild<QLabel*>("quality-warning");
    QCOMPARE(warning->isVisible(), offending > 0);
    if (offending > 0) QVERIFY(warning->text().contains(QString::number(offending)));
    qInfo("phantom tibia at 3 mm: %lld elements miss the FE-ready bounds", (long long)offending);
    const int64_t all = view->scene().shownElements();
    QCOMPARE(all, window_->tets()->summary.elements);

    // Histogram range selection: drag over the lowest bins; those elements light up, the rest ghosted.
    auto* hist = panel->histogram();
    QElapsedTimer t;
    t.start();
    drag(hist, {hist->binCentre(0), hist->binCentre(4), hist->binCentre(9)});
    const double selectMs = double(t.nsecsElapsed()) / 1e6;
    const int64_t selected = view->scene().shownElements();
    QVERIFY(selected > 0 && selected < all);
    const auto range = *hist->selection();
    QCOMPARE(range.first, 0.0);
    QCOMPARE(range.second, 0.5);
    int64_t expected = 0;
    for (const auto& q : window_->tets()->quality) expected += q.rho >= 0 && q.rho <= 0.5;
    QCOMPARE(selected, expected);
    qInfo("histogram selection of %lld of %lld elements shown in %.0f ms", (long long)selected, (long long)all, selectMs);
    screenshot(window_.get(), "mesh-histogram-selection");
    // Colour by (keys in the combo box) keeps the selection: it used to clear it.
    panel->colourBox()->setFocus();
    QTest::keyClick(panel->colourBox(), Qt::Key_Down);
    QCOMPARE(panel->colouring(), std::optional(volmesh::QualityMeasure::Rho));
    QCOMPARE(view->scene().shownElements(), selected);
    QTest::keyClick(panel->colourBox(), Qt::Key_Up);
    QCOMPARE(view->scene().shownElements(), selected);
    QTest::mouseClick(hist, Qt::RightButton, {}, hist->binCentre(3).toPoint());
    QCOMPARE(view->scene().shownElements(), all);

    // Colour by quality.
    panel->colourBox()->setCurrentIndex(1);
    QCOMPARE(panel->colouring(), std::optional(volmesh::QualityMeasure::Rho));
    screenshot(window_.get(), "mesh-colour-by-rho");
    panel->colourBox()->setCurrentIndex(2);
    screenshot(window_.get(), "mesh-colour-by-dihedral");
    // The histogram shows the dihedral angles before the sliver removal as outlines beside the bars.
    QCOMPARE(hist->before().counts, window_->tets()->improvement.before.dihedralHistogram.counts);
    int64_t beforeTotal = 0;
    for (int64_t c : hist->before().counts) beforeTotal += c;
    QCOMPARE(beforeTotal, window_->tets()->improvement.before.elements);
    screenshot(hist, "mesh-histogram-before-after");

    // A clipping plane through the middle, then moved by Ctrl + drag: fields and kept cells follow.
    click(panel->button("add-plane"));
    QCOMPARE(panel->planes().size(), size_t(1));
    const int64_t half = view->scene().shownElements();
    QVERIFY(half > all / 5 && half < all * 4 / 5);
    const double d0 = panel->findChild<QDoubleSpinBox*>("plane-D")->value();
    QTest::mousePress(view, Qt::LeftButton, Qt::ControlModifier, view->rect().center());
    for (int dy = 5; dy <= 60; dy += 5) {
      const QPointF p = view->rect().center() + QPointF(0, dy);
      QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::ControlModifier);
      QApplication::sendEvent(view, &move);
    }
    QTest::mouseRelease(view, Qt::LeftButton, Qt::ControlModifier, (view->rect().center() + QPoint(0, 60)));
    const double d1 = panel->findChild<QDoubleSpinBox*>("plane-D")->value();
    QVERIFY2(d1 > d0 + 1, qPrintable(QString("D %1 -> %2").arg(d0).arg(d1)));
    QVERIFY(std::abs(view->scene().clipPlanes().front().d - d1) < 0.051);  // the field shows one decimal
    QVERIFY(view->scene().shownElements() > half);  // dragging down moves the plane along -normal: more kept
    view->viewFrom(widgets::VolumeView3D::Direction::Anterior);
    drag(view, {view->rect().center(), view->rect().center() + QPointF(60, -40)});  // trackball: look from above
    screenshot(window_.get(), "mesh-clipped-by-dragging");

    // Picking: a click on the mesh in the middle of the view names an element.
    view->viewFrom(widgets::VolumeView3D::Direction::Anterior);
    QTest::qWait(100);
    QTest::mouseClick(view, Qt::LeftButton, {}, view->rect().center());
    QTRY_VERIFY(window_->pickedElement() >= 0);
    QVERIFY(panel->findChild<QLabel*>("picked")->text().contains("rho"));
    QVERIFY(panel->findChild<QLabel*>("picked")->text().contains("MPa"));
    // A second plane (x >= centre) cuts further: the kept elements satisfy both.
    const auto b = view->scene().meshBounds();
    click(panel->button("add-plane"));
    panel->findChild<QDoubleSpinBox*>("plane-C")->setValue(0);
    panel->findChild<QDoubleSpinBox*>("plane-A")->setValue(1);
    panel->findChild<QDoubleSpinBox*>("plane-D")->setValue(-(b[0] + b[1]) / 2);
    QCOMPARE(view->scene().clipPlanes().size(), size_t(2));
    const int64_t quarter = view->scene().shownElements();
    QVERIFY(quarter > 0 && quarter < half);
    click(panel->button("remove-plane"));
    click(panel->button("remove-plane"));
    QCOMPARE(view->scene().shownElements(), all);
    click(panel->button("view-superior"));
    click(panel->button("view-lateral"));
    screenshot(window_.get(), "mesh-lateral-view");

    test::TempDir out;
    exportAndSolve(QString::fromStdString(out.path().string()));
  }

  // The session of the test before, plus a brush stroke across the tibia and the mesh made again,
  // saved as a project: `osteomesh-cli replay` rebuilds it headless to the same label map, voxel for
  // voxel, and with --mesh to the same number of elements.
  void replayOfThePhantomSessionGivesTheSameLabelsAndMesh() {
    const auto ph = phantom::makeLimbPhantom({});
    const auto& b = ph.tibiaBubbles[0];
    window_->findChild<QDockWidget*>("labels")->raise();
    click(window_->toolPanel()->button("tool-brush"));
    widgets::SliceView* axial = window_->sliceView(0);
    wheel(axial, axial->rect().center(), int(b.center[2] - axial->slice()));
    const int64_t before = std::count(window_->labels()->data.begin(), window_->labels()->data.end(), 6);
    drag(axial, {axial->widgetPoint(double(b.center[0]) - 20, double(b.center[1])),
                 axial->widgetPoint(double(b.center[0]) + 20, double(b.center[1]))});
    QVERIFY(window_->statusBar()->currentMessage().contains("no longer show the labels"));
    click(window_->toolPanel()->button("tool-navigate"));
    QVERIFY(std::count(window_->labels()->data.begin(), window_->labels()->data.end(), 6) > before);
    QVERIFY(window_->meshPanel()->showsStale());  // the tibia's meshes no longer show its label
    window_->findChild<QDockWidget*>("mesh")->raise();
    screenshot(window_.get(), "mesh-stale-after-a-stroke");
    mesh(3.0);
    QVERIFY(!window_->meshPanel()->showsStale());
    test::TempDir projects;
    replayMatchesTheSession(projects);
    // Reopened, the project is as it was left, meshes included: remade in jobs after the replay.
    const auto shown = window_->tets();
    const image::LabelVolume labels = *window_->labels();
    QVERIFY(window_->openProject(QString::fromStdString(projects.file("session.osteo"))));
    QTRY_VERIFY_WITH_TIMEOUT(window_->tets() && window_->tets() != shown && !window_->busy(), 60000);
    QVERIFY(window_->labels()->data == labels.data);
    QCOMPARE(window_->tets()->summary.elements, shown->summary.elements);
    QCOMPARE(window_->surfaces().size(), size_t(1));
    screenshot(window_.get(), "project-reopened-with-meshes");
    // File > Save recipe (Ctrl+Alt+S), run on a phantom of another seed: a plausible tibia.
    test::TempDir d;
    const std::string recipe = d.file("session-recipe.json");
    typeIntoNextFileDialog(QString::fromStdString(recipe), "save-recipe-dialog");  // typed, as a user would
    chooseFromMenu(window_.get(), "File", "Save recipe");
    QTRY_VERIFY2(QFile::exists(QString::fromStdString(recipe)), qPrintable(boxes_.text() + " / " + window_->statusBar()->currentMessage()));
    QVERIFY(window_->statusBar()->currentMessage().contains("1 hand edit"));
    QCOMPARE(test::runCommand(std::string(OSTEO_CLI) + " phantom --seed 7 --out " + d.file("other")).status, 0);
    const auto r = test::runCommand(std::string(OSTEO_CLI) + " run " + recipe + " --scan " + d.file("other/phantom.nii.gz") +
                                    " --out " + d.file("labels.nii.gz") + " --set export.directory=" + d.file("deck") +
                                    " --truth " + d.file("other/phantom-truth.nii.gz") + " --truth-label 6 --report " +
                                    d.file("run.json"));
    QVERIFY2(r.status == 0, (r.out + r.err).c_str());
    std::ifstream in(d.file("run.json"));
    const double dice = nlohmann::json::parse(in)["dice"].get<double>();
    qInfo("the session's recipe on the phantom of seed 7: Dice %.3f against its truth", dice);
    QVERIFY(dice >= 0.9);
    QVERIFY(QFile::exists(QString::fromStdString(d.file("deck/" + window_->lastExport()->name + ".inp"))));
    // Undoing the stroke makes the meshes stale again; so does redoing it.
    chooseFromMenu(window_.get(), "Edit", "Undo");
    QVERIFY(window_->meshPanel()->showsStale());
    mesh(3.0);
    chooseFromMenu(window_.get(), "Edit", "Redo");
    QVERIFY(window_->meshPanel()->showsStale());
    mesh(3.0);
  }

  void cancellingTetGenStopsTheJob() {
    QVERIFY(!window_->surfaces().empty());
    window_->meshPanel()->findChild<QDoubleSpinBox*>("size_mm")->setValue(0.6);  // a long run
    click(window_->meshPanel()->button("run-tets"));
    QVERIFY(window_->busy());
    QTest::qWait(300);
    QPushButton* cancel = nullptr;
    for (auto* b : window_->findChildren<QPushButton*>())
      if (b->text() == "Cancel" && b->isVisible()) cancel = b;
    QVERIFY(cancel);
    QElapsedTimer t;
    t.start();
    click(cancel);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 5000);
    QVERIFY(t.elapsed() < 2000);
    QVERIFY(window_->tets());  // the previous mesh stays
  }

  // A recipe that fails leaves something to look at (issue 16): SQCS clustering on a 6 x 6 x 6 grid
  // makes a surface the repair may not move that far. The stage table shows the stages that ran and
  // the one that failed, the report why, and the 3D view the surface it failed on, ghosted, with its
  // offending triangles in red; TetGen waits for a surface that passed. SDS again mends it.
  void aFailedSurfaceShowsWhereItFailed() {
    QVERIFY(!window_->surfaces().empty());
    window_->findChild<QDockWidget*>("mesh")->raise();
    app::MeshPanel* panel = window_->meshPanel();
    auto* recipe = panel->findChild<QComboBox*>("surface-recipe");
    recipe->setFocus();
    QTest::keyClick(recipe, Qt::Key_Down);  // SDS -> SQCS
    QCOMPARE(recipe->currentIndex(), 2);
    QVERIFY(panel->surfaceParams().recipe == surface::SurfaceRecipeKind::Sqcs);
    for (int a = 0; a < 3; ++a) {
      auto* box = panel->findChild<QDoubleSpinBox*>(QString("divisions_%1").arg(a));
      QVERIFY(box);
      box->setFocus();
      box->selectAll();
      QTest::keyClicks(box, "6");
      QTest::keyClick(box, Qt::Key_Return);
      QCOMPARE(box->value(), 6.0);
    }
    QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
    click(panel->button("run-surface"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 60000);
    QVERIFY(panel->surfaceParams().cluster.divisions == (std::array<int, 3>{6, 6, 6}));
    QTRY_VERIFY2(!boxes_.text().isEmpty(), qPrintable(panel->report()->toPlainText()));
    const QString warning = boxes_.take();
    QVERIFY2(warning.contains("SQCS") && warning.contains("in red"), qPrintable(warning));
    QVERIFY(window_->surfaces().empty());
    QVERIFY(!window_->tets());
    QCOMPARE(window_->failedSurfaces().size(), size_t(1));
    const auto& failed = window_->failedSurfaces().front().second;
    QCOMPARE(QString::fromStdString(failed.failedStage), QString("repair"));
    QVERIFY(!failed.offending.empty());
    QCOMPARE(window_->view3D()->scene().highlightedTriangles(), int64_t(failed.offending.size()));
    QCOMPARE(window_->view3D()->scene().visibleSurfaces(), 1);
    QTableWidget* stages = panel->stageTable();
    QCOMPARE(stages->rowCount(), 4);  // isosurface, smooth, quadric_clustering, then the failed repair
    QCOMPARE(stages->item(2, 1)->text(), QString("quadric_clustering"));
    QCOMPARE(stages->item(3, 1)->text(), QString("repair: failed"));
    QVERIFY2(panel->report()->toPlainText().contains("repair failed"), qPrintable(panel->report()->toPlainText()));
    // The guide says what failed and what to try, once it looks again (it polls).
    auto* hint = window_->findChild<QLabel*>("guide-hint");
    QTRY_VERIFY2(hint->text().contains("The last surface failed"), qPrintable(hint->text()));
    QCOMPARE(panel->findChild<QLabel*>("tet-summary")->text(), QString("No volume mesh yet"));
    screenshot(window_.get(), "mesh-surface-failed");
    click(panel->button("run-tets"));
    QVERIFY(!window_->busy());
    QVERIFY(window_->statusBar()->currentMessage().contains("Make the surfaces first"));
    recipe->setFocus();
    QTest::keyClick(recipe, Qt::Key_Up);  // SQCS -> SDS, its defaults
    QCOMPARE(recipe->currentIndex(), 1);
    mesh(3.0);
    QVERIFY(window_->failedSurfaces().empty());
    QCOMPARE(window_->view3D()->scene().highlightedTriangles(), int64_t(0));
  }

  // The label's voxels made fit for marching cubes: both fields reach the recipe, off the label's
  // voxels go to the iso-surface as they are, and the report says what changed when anything did.
  void theIsoSurfacesVoxelFixesAreFieldsOfTheRecipe() {
    window_->findChild<QDockWidget*>("mesh")->raise();
    app::MeshPanel* panel = window_->meshPanel();
    auto* bridge = panel->findChild<QCheckBox*>("bridge_diagonals");
    auto* plugs = panel->findChild<QSpinBox*>("plug_tunnels");
    QVERIFY(bridge && plugs);
    QVERIFY(!bridge->toolTip().isEmpty() && !plugs->toolTip().isEmpty());
    QVERIFY(bridge->isChecked());
    QCOMPARE(plugs->value(), 1);
    auto surfaceWith = [&](bool on, surface::TopologyReport& made) {
      click(bridge);
      QCOMPARE(bridge->isChecked(), on);
      plugs->setFocus();
      plugs->selectAll();
      QTest::keyClicks(plugs, on ? "1" : "0");
      QTest::keyClick(plugs, Qt::Key_Return);
      QCOMPARE(panel->surfaceParams().topology.bridge, on);
      QCOMPARE(panel->surfaceParams().topology.plugVoxels, on ? 1 : 0);
      click(panel->button("run-surface"));
      QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 120000);
      QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
      QCOMPARE(window_->surfaces().size(), size_t(1));
      made = window_->surfaces().front().second.topology;
    };
    surface::TopologyReport off, on;
    surfaceWith(false, off);
    if (QTest::currentTestFailed()) return;
    QCOMPARE(off.bridgedVoxels + off.cutVoxels + off.pluggedVoxels, int64_t(0));
    QVERIFY(!panel->report()->toPlainText().contains("before the iso-surface"));
    surfaceWith(true, on);
    if (QTest::currentTestFailed()) return;
    const bool changed = on.bridgedVoxels + on.cutVoxels + on.pluggedVoxels > 0;
    QCOMPARE(panel->report()->toPlainText().contains("before the iso-surface"), changed);
    QVERIFY2(panel->report()->toPlainText().contains("Watertight"), qPrintable(panel->report()->toPlainText()));
    for (auto* scroll : window_->findChildren<QScrollArea*>())
      if (scroll->widget() && scroll->widget()->isAncestorOf(bridge)) scroll->ensureWidgetVisible(bridge, 50, 200);
    screenshot(window_.get(), "mesh-iso-voxel-fixes");
  }

  // A bone the scan's edge cut in two (here: the label cleared over two slices): both pieces are
  // meshed, each its own closed surface, and the report counts them; with the pieces' minimum typed
  // above the smaller piece, the largest alone, and the report says how much of the label is left out.
  void bothPiecesOfACutBoneAreMeshed() {
    QVERIFY(!window_->surfaces().empty());
    window_->findChild<QDockWidget*>("mesh")->raise();
    app::MeshPanel* panel = window_->meshPanel();
    auto* minPiece = panel->findChild<QDoubleSpinBox*>("min_piece_mm3");
    QVERIFY(minPiece);
    QVERIFY(!minPiece->toolTip().isEmpty());
    QCOMPARE(minPiece->value(), 500.0);
    const uint8_t v = uint8_t(window_->surfaces().front().first);
    image::LabelVolume& l = *window_->labels();
    const Index3 n = l.geom.dims;
    int64_t lo = n[2], hi = -1;
    for (int64_t k = 0; k < n[2]; ++k)
      for (int64_t o = 0; o < n[0] * n[1]; ++o)
        if (l.data[size_t(o + k * n[0] * n[1])] == v) lo = std::min(lo, k), hi = std::max(hi, k);
    for (int64_t k = lo + (hi - lo) / 4; k <= lo + (hi - lo) / 4 + 1; ++k)
      for (int64_t o = 0; o < n[0] * n[1]; ++o)
        if (l.data[size_t(o + k * n[0] * n[1])] == v) l.data[size_t(o + k * n[0] * n[1])] = 0;
    window_->labelsEdited();
    auto surfaceWith = [&](const char* typed) {
      minPiece->setFocus();
      minPiece->selectAll();
      QTest::keyClicks(minPiece, typed);
      QTest::keyClick(minPiece, Qt::Key_Return);
      QCOMPARE(panel->surfaceParams().minPieceMm3, QString(typed).toDouble());
      click(panel->button("run-surface"));
      QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 120000);
      QVERIFY2(boxes_.text().isEmpty(), qPrintable(boxes_.text()));
      QCOMPARE(window_->surfaces().size(), size_t(1));
    };
    surfaceWith("500");
    if (QTest::currentTestFailed()) return;
    const auto& both = window_->surfaces().front().second;
    QCOMPARE(both.pieces, 2);
    QVERIFY(surface::validateSurface(both.final, 2).watertight());
    QVERIFY2(panel->report()->toPlainText().contains("2 pieces"), qPrintable(panel->report()->toPlainText()));
    for (auto* scroll : window_->findChildren<QScrollArea*>())
      if (scroll->widget() && scroll->widget()->isAncestorOf(minPiece)) scroll->ensureWidgetVisible(minPiece, 50, 200);
    screenshot(window_.get(), "mesh-cut-bone-pieces");
    surfaceWith("100000000");
    if (QTest::currentTestFailed()) return;
    QCOMPARE(window_->surfaces().front().second.pieces, 1);
    QVERIFY2(panel->report()->toPlainText().contains("one piece") &&
                 panel->report()->toPlainText().contains("% of the label kept"),
             qPrintable(panel->report()->toPlainText()));
    surfaceWith("500");
  }

  // The deck's provenance is the session: `osteomesh-cli run DECK.inp` gives the exported label map
  // voxel for voxel (issue 16: it had recorded 300 iterations where 1000 ran with Step, a filter never
  // applied, the wrong label, no ROI, no clean-up). The snake is stepped twice by amounts that are
  // not the maximum; the preset's filter chain is in the panel but never applied.
  void theDecksProvenanceReplaysTheExportedLabelMap() {
    window_->openPhantom();
    QTRY_VERIFY(window_->volume() && !window_->busy());
    const auto ph = phantom::makeLimbPhantom({});
    QVERIFY(window_->applyPreset("tibia"));
    window_->findChild<QDoubleSpinBox*>("region-lower")->setValue(650);
    window_->setBubbles({ph.tibiaBubbles[0], ph.tibiaBubbles[3], ph.tibiaBubbles[7]}, 0);
    window_->findChild<QDockWidget*>("snake")->raise();
    auto* steps = window_->snakePanel()->findChild<QSpinBox*>("step-size");
    int total = 0;
    for (int n : {37, 26}) {
      steps->setValue(n);
      click(window_->snakePanel()->stepButton());
      total += n;
      QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == total, 60000);
    }
    click(window_->snakePanel()->finishButton());
    window_->findChild<QDockWidget*>("labels")->raise();
    click(window_->toolPanel()->button("fill-holes"));
    click(window_->toolPanel()->button("keep-largest"));
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 20000);
    mesh(3.0);
    test::TempDir d;
    exportAndSolve(QString::fromStdString(d.file("deck")));
    const auto r = test::runCommand(std::string(OSTEO_CLI) + " run " + d.file("deck/tibia.inp") + " --out " + d.file("labels.nii.gz") +
                                    " --set export.directory=" + d.file("again"));
    QVERIFY2(r.status == 0, (r.out + r.err).c_str());
    auto replayed = io::readLabelMap(d.file("labels.nii.gz"));
    QVERIFY(replayed);
    const image::LabelVolume& session = *window_->labels();
    QVERIFY(replayed->labels.geom.dims == session.geom.dims);
    int64_t differ = 0, tibia = 0;
    for (size_t i = 0; i < session.data.size(); ++i) {
      differ += (session.data[i] == 6) != (replayed->labels.data[i] == 6);
      tibia += session.data[i] == 6;
    }
    qInfo("run DECK.inp: %lld of the session's %lld tibia voxels differ", (long long)differ, (long long)tibia);
    QCOMPARE(differ, int64_t(0));
    QVERIFY(QFile::exists(QString::fromStdString(d.file("again/tibia.inp"))));
  }

  void vhfKneeFromScanToSolvedDeck() {
    if (qEnvironmentVariableIsEmpty("OSTEO_REALDATA")) QSKIP("run by the mesh_gui_vhf_knee test");
    const QString knee = QString(OSTEO_DATA) + "/vhf-knee";
    if (!QDir(knee).exists()) QSKIP("../shared/data/vhf-knee is absent: realdata GUI test skipped");
    window_->openScan(knee);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading() && window_->volume()->geom.dims[2] == 350, 30000);
    // The right tibia's ROI drawn with Shift + drag in the axial view (all slices).
    widgets::SliceView* axial = window_->sliceView(0);
    shiftDrag(axial, axial->widgetPoint(80, 170), axial->widgetPoint(279, 369));
    QVERIFY(window_->roi().has_value());
    QVERIFY(std::abs(window_->roi()->lo[0] - 80) <= 1 && std::abs(window_->roi()->hi[1] - 369) <= 1);
    segment({{{200, 282, 100}, 12}, {{190, 277, 180}, 12}, {{180, 270, 260}, 12}}, 170, 300, true);
    mesh(4.0);
    screenshot(window_.get(), "vhf-knee-tibia-mesh");
    test::TempDir out;
    exportAndSolve(QString::fromStdString(out.path().string()));
    replayMatchesTheSession(out);
  }

 private:
  // Clicks a menu of the menu bar, then its action whose text starts with `action`.

  // Saves the session as a project and replays it with the command line: the same label map and,
  // meshed with the project's settings, the same number of tetrahedra as the workstation shows.
  void replayMatchesTheSession(const test::TempDir& projects) {
    QTest::qWait(600);  // settings are journalled once they settle
    const std::string project = projects.file("session.osteo"), out = projects.file("replayed");
    QVERIFY(window_->saveProjectAs(QString::fromStdString(project)));
    QElapsedTimer t;
    t.start();
    const auto r = test::runCommand(std::string(OSTEO_CLI) + " replay " + project + " --out " + out +
                                    " --mesh --formats inp --report " + projects.file("replay.json"));
    QVERIFY2(r.status == 0, (r.out + r.err).c_str());
    auto labels = io::readLabelMap(out + "/labels.nii.gz");
    QVERIFY(labels);
    QVERIFY(labels->labels.geom.dims == window_->labels()->geom.dims);
    QVERIFY(labels->labels.data == window_->labels()->data);
    std::ifstream in(projects.file("replay.json"));
    const auto report = nlohmann::json::parse(in);
    int64_t elements = -1;
    for (const auto& stage : report["stages"])
      if (stage["stage"] == "export") elements = stage["result"]["files"][0]["elements"].get<int64_t>();
    QCOMPARE(elements, window_->tets()->summary.elements);
    qInfo("replay: the same label map and %lld elements headless in %.1f s", (long long)elements, double(t.elapsed()) / 1000);
  }

  std::unique_ptr<test::TempDir> session_;
  std::unique_ptr<app::MainWindow> window_;
  MessageBoxWatch boxes_;
};

int main(int argc, char** argv) { return osteo::test::guiTestMain<MeshGuiTest>(argc, argv); }

#include "MeshGuiTest.moc"
