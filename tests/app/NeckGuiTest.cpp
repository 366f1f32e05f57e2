// The neck and shoulders in the workstation, every bone in one run, as a user does it (realdata,
// ctest neck_gui): TotalSegmentator's s0002 opened, the neck-shoulder preset chosen with the
// keyboard, its filter chain (the cortex reach and the joint gaps) applied to the scan, the
// realdata test's bubbles (up to three a bone, each with its bone's label), the snake stepped to the
// preset's 600 iterations and finished into every label at once, Clean up as the preset (its
// solidify, two trims and components, one click), and File > Load reference labels: the label list
// shows each bone's Dice. Screenshot under OSTEO_SCREENSHOTS.
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QPushButton>
#include <QSpinBox>
#include <cstdio>

#include "../core/ClicksInParts.h"
#include "FilterPanel.h"
#include "GuiTestUtil.h"
#include "LabelPanel.h"
#include "SnakePanel.h"
#include "SnakeRunner.h"
#include "ToolPanel.h"
#include "io/LabelMapFile.h"
#include "segmentation/LabelTable.h"

using namespace osteo;
using namespace osteo::test;

class NeckGuiTest : public QObject {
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

  void everyBoneInOneRunWithItsDiceInTheLabelList() {
    const QString data = QString(OSTEO_DATA) + "/totalseg-neck-shoulder";
    if (!QDir(data).exists()) QSKIP("../shared/data/totalseg-neck-shoulder is absent: realdata GUI test skipped");
    const std::string truth = (data + "/s0002-bones.nii.gz").toStdString();
    auto ref = io::readLabelMap(truth);
    QVERIFY(ref);
    window_->openScan(data + "/s0002-ct.nii.gz");
    QTRY_VERIFY_WITH_TIMEOUT(!window_->loading() && window_->volume() && window_->volume()->geom.dims[0] == 185, 30000);

    auto* preset = window_->findChild<QDockWidget*>("intensity-region")->findChild<QComboBox*>();
    preset->setFocus();
    QTest::keyClicks(preset, "ne");
    QTRY_COMPARE(preset->currentText(), QString("neck-shoulder"));
    window_->findChild<QDockWidget*>("filters")->raise();
    QCOMPARE(window_->filterPanel()->chain().size(), size_t(2));  // the cortex reach, the joint gaps
    for (auto* b : window_->filterPanel()->findChildren<QPushButton*>())
      if (b->text() == "Apply to volume") click(b);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 30000);

    const auto bubbles = bubblesInParts(ref->labels, 3);
    window_->setBubbles(bubbles, 0);
    window_->findChild<QDockWidget*>("snake")->raise();
    window_->snakePanel()->findChild<QSpinBox*>()->setValue(600);  // the preset's iterations, one Step
    click(window_->snakePanel()->stepButton());
    QTRY_VERIFY_WITH_TIMEOUT(!window_->snakeRunner()->running() && window_->snakeRunner()->latest().status.iterations == 600, 240000);
    click(window_->snakePanel()->finishButton());

    window_->findChild<QDockWidget*>("labels")->raise();
    QPushButton* cleanup = window_->toolPanel()->button("preset-cleanup");
    QVERIFY(cleanup->isEnabled());
    QVERIFY2(cleanup->toolTip().contains("solidify, trim_edges, trim_edges, components"), qPrintable(cleanup->toolTip()));
    click(cleanup);
    QTRY_VERIFY_WITH_TIMEOUT(!window_->busy(), 60000);
    typeIntoNextFileDialog(QString::fromStdString(truth));
    chooseFromMenu(window_.get(), "File", "Load reference labels");
    QTRY_VERIFY_WITH_TIMEOUT(!window_->labelPanel()->dice().empty(), 30000);

    // Every bone the reference holds has its figure in the list, under the name the preset gave it.
    const auto& dice = window_->labelPanel()->dice();
    int reached = 0;
    for (uint8_t v : segmentation::labelsIn(ref->labels)) {
      QVERIFY2(dice.count(v), qPrintable(QString("label %1 has no Dice").arg(v)));
      const std::string ours = window_->labelPanel()->table().find(v)->name;
      std::printf("s0002 in the workstation: %-14s (%-16s) Dice %.3f\n", ours.c_str(),
                  segmentation::nameOf(v, ref->table, {}).c_str(), dice.at(v));
      QVERIFY2(dice.at(v) > 0.25, ours.c_str());  // every bone found; T2, cut by the scan, is the least
      reached += dice.at(v) >= 0.85;
    }
    for (uint8_t v : {1, 2}) QVERIFY2(dice.at(v) >= 0.85, "the clavicles");
    // The bones the issue names, as the command line's run makes them (0.83-0.95 there, 17 of 20 of
    // both scans at 0.85): the workstation's trims read the filtered scan, the run's the scan itself.
    for (uint8_t v : {3, 4, 9, 10, 11, 12, 13, 14}) QVERIFY2(dice.at(v) >= 0.8, window_->labelPanel()->table().find(v)->name.c_str());
    std::printf("s0002 in the workstation: %d of %zu bones at Dice >= 0.85\n", reached, segmentation::labelsIn(ref->labels).size());
    QCOMPARE(window_->labelPanel()->table().find(1)->name, std::string("clavicle left"));
    screenshot(window_.get(), "neck-every-bone-dice");
  }

 private:
  std::unique_ptr<TestWindow> fixture_;  // the session folder
  std::unique_ptr<app::MainWindow> window_;
};

int main(int argc, char** argv) { return osteo::test::guiTestMain<NeckGuiTest>(argc, argv); }

#include "NeckGuiTest.moc"
