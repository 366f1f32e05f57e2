// The document without Qt: its settings read back typed, every edit is journalled before it is applied (an edit that cannot be
// journalled is refused and changes nothing, a painted preview included), undo and redo revert and
// apply it and are journalled too, derived meshes go stale, and a killed session's journal recovers
// and replays to the same label map and the same undo history.
#include <gtest/gtest.h>

#include <filesystem>

#include "TempDir.h"
#include "document/Document.h"
#include "document/Replay.h"
#include "document/Settings.h"
#include "image/GaussianFilter.h"
#include "image/Crop.h"
#include "segmentation/LabelEdit.h"

using namespace osteo;

namespace {

std::shared_ptr<const image::ScanVolume> scan() {
  auto v = std::make_shared<image::ScanVolume>(Geometry{{20, 16, 12}, {0.5, 0.5, 1.0}});
  for (size_t i = 0; i < v->data.size(); ++i) v->data[i] = int16_t(i % 1000);
  return v;
}

const nlohmann::json kOpen{{"op", "open"}, {"scan", "scan.nii.gz"}, {"series_uid", ""}};

// A stroke of `value` over voxels [from, from + n) of the document's label map, painted as a tool
// paints its live preview.
segmentation::LabelDelta paint(document::Document& doc, uint8_t value, int64_t from, int64_t n) {
  segmentation::LabelStroke s(*doc.labels(), value, {});
  for (int64_t o = from; o < from + n; ++o) s.paint(o);
  return s.finish();
}

int64_t count(const image::LabelVolume& l, uint8_t value) { return std::count(l.data.begin(), l.data.end(), value); }

}  // namespace

TEST(Document, AnEditIsJournalledBeforeItIsAppliedAndUndoRedoFollow) {
  test::TempDir d;
  document::Document doc(d.file("journal.jsonl"));
  std::vector<std::string> onDisk;  // the journal's last record whenever the listener hears of a change
  doc.setListener([&](const document::Change&) {
    auto read = doc.journal().read();
    onDisk.push_back(read && !read->records.empty() ? read->records.back().value("op", "") : "");
  });
  ASSERT_TRUE(doc.open(scan(), kOpen));
  ASSERT_TRUE(doc.performPainted(paint(doc, 6, 100, 50), "Brush stroke"));
  EXPECT_EQ(count(*doc.labels(), 6), 50);
  ASSERT_TRUE(doc.perform(std::make_unique<document::LabelMapEdit>(
      segmentation::LabelDelta::fromChanges({{10, 0, 7}, {11, 0, 7}}), "Polygon fill")));
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(count(*doc.labels(), 7), 0);
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(count(*doc.labels(), 6), 0);
  EXPECT_FALSE(doc.undo());  // nothing left
  ASSERT_TRUE(doc.redo());
  EXPECT_EQ(count(*doc.labels(), 6), 50);
  EXPECT_EQ(onDisk, (std::vector<std::string>{"label", "label", "undo", "undo", "redo"}));
  EXPECT_EQ(doc.state().edits.size(), 1u);
  EXPECT_EQ(doc.state().redo.size(), 1u);
  // The journal alone rebuilds the same state.
  auto recovered = document::recover(doc.journal());
  ASSERT_TRUE(recovered);
  EXPECT_TRUE(recovered->warning.empty());
  EXPECT_EQ(recovered->state, doc.state());
  // A brush stroke's undo step holds its runs, not the volume.
  EXPECT_LT(doc.undoBytes(), 100);
}

TEST(Document, AnEditThatCannotBeJournalledIsRefusedAndChangesNothing) {
  test::TempDir d;
  std::filesystem::create_directory(d.file("journal.jsonl"));  // a folder where the journal should be
  document::Document doc(d.file("journal.jsonl"));
  EXPECT_FALSE(doc.open(scan(), kOpen));  // the scan opens; the error says recovery is off
  ASSERT_TRUE(doc.volume());
  int changes = 0;
  doc.setListener([&](const document::Change&) { ++changes; });
  auto st = doc.performPainted(paint(doc, 6, 0, 30), "Brush stroke");
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("journal cannot be written"), std::string::npos) << st.error().message;
  EXPECT_EQ(count(*doc.labels(), 6), 0);  // the preview was taken back
  EXPECT_FALSE(doc.canUndo());
  EXPECT_EQ(changes, 0);
  EXPECT_TRUE(doc.state().edits.empty());
}

TEST(Document, MeshesGoStaleWhenAnEditTouchesTheirLabelsOrReplacesTheGrid) {
  document::Document doc;
  ASSERT_TRUE(doc.open(scan(), nullptr));
  bool stale = false, replaced = false;
  doc.setListener([&](const document::Change& c) {
    stale = c.meshesBecameStale;
    replaced = c.layersReplaced;
  });
  ASSERT_TRUE(doc.performPainted(paint(doc, 6, 0, 40), "Brush stroke"));
  doc.meshes().madeFrom({6});
  ASSERT_TRUE(doc.performPainted(paint(doc, 7, 1000, 10), "Brush stroke"));  // another bone
  EXPECT_FALSE(stale);
  EXPECT_FALSE(doc.meshes().stale());
  ASSERT_TRUE(doc.undo());  // undoing the other bone's stroke leaves label 6 alone
  EXPECT_FALSE(stale);
  ASSERT_TRUE(doc.undo());  // label 6's stroke undone
  EXPECT_TRUE(stale);
  EXPECT_TRUE(doc.meshes().stale());
  doc.meshes().madeFrom({6});
  const image::Box box{{2, 2, 2}, {11, 9, 7}};
  document::Layers cropped{std::make_shared<const image::ScanVolume>(image::crop(*doc.volume(), box)),
                           std::make_shared<image::LabelVolume>(image::crop(*doc.labels(), box))};
  ASSERT_TRUE(doc.perform(std::make_unique<document::LayersEdit>(doc.layers(), cropped, document::cropRecord(box), "Crop to ROI")));
  EXPECT_TRUE(replaced);
  EXPECT_TRUE(stale);
  EXPECT_EQ(doc.volume()->geom.dims, (Index3{10, 8, 6}));
  ASSERT_TRUE(doc.undo());
  EXPECT_EQ(doc.volume()->geom.dims, (Index3{20, 16, 12}));
  EXPECT_EQ(doc.labels()->geom.dims, (Index3{20, 16, 12}));
}

TEST(Document, AKilledSessionRecoversAndReplaysToTheSameLabelsAndHistory) {
  test::TempDir d;
  const auto volume = scan();
  image::LabelVolume expected;
  std::vector<std::string> history;
  {
    document::Document doc(d.file("journal.jsonl"));
    ASSERT_TRUE(doc.open(volume, kOpen));
    ASSERT_TRUE(doc.note({{"op", "set"}, {"key", "snake"}, {"value", {{"iterations", 300}}}}));
    const image::Box box{{1, 1, 1}, {18, 14, 10}};
    document::Layers cropped{std::make_shared<const image::ScanVolume>(image::crop(*doc.volume(), box)),
                             std::make_shared<image::LabelVolume>(image::crop(*doc.labels(), box))};
    ASSERT_TRUE(doc.perform(std::make_unique<document::LayersEdit>(doc.layers(), cropped, document::cropRecord(box), "Crop to ROI")));
    ASSERT_TRUE(doc.performPainted(paint(doc, 6, 200, 80), "Brush stroke"));
    ASSERT_TRUE(doc.performPainted(paint(doc, 0, 220, 10), "Erase stroke"));
    ASSERT_TRUE(doc.performPainted(paint(doc, 8, 900, 30), "Brush stroke"));
    ASSERT_TRUE(doc.undo());  // the last stroke stays undone, redoable
    expected = *doc.labels();
    for (const auto& e : doc.done()) history.push_back(e->what());
    history.push_back("undone: " + doc.undone().back()->what());
  }  // killed: the journal is all that is left
  auto recovered = document::recover(document::Journal(d.file("journal.jsonl")));
  ASSERT_TRUE(recovered);
  EXPECT_EQ(recovered->state.scan, "scan.nii.gz");
  EXPECT_EQ(recovered->state.settings.at("snake").at("iterations"), 300);
  document::Document again(d.file("journal2.jsonl"));
  ASSERT_TRUE(again.open(volume, nullptr));
  TaskContext ctx;
  const auto filters = document::replayFilters(volume, document::replayedRecords(recovered->state, true), ctx);
  ASSERT_TRUE(again.replay(recovered->state, filters, true));
  EXPECT_EQ(again.labels()->data, expected.data);
  EXPECT_EQ(again.labels()->geom.dims, expected.geom.dims);
  std::vector<std::string> replayed;
  for (const auto& e : again.done()) replayed.push_back(e->what());
  replayed.push_back("undone: " + again.undone().back()->what());
  EXPECT_EQ(replayed, history);
  EXPECT_EQ(again.state(), recovered->state);
  ASSERT_TRUE(again.redo());  // the undone stroke comes back
  EXPECT_EQ(count(*again.labels(), 8), 30);
  // The new journal starts from the replayed state.
  auto restarted = document::recover(again.journal());
  ASSERT_TRUE(restarted);
  EXPECT_EQ(restarted->state, again.state());
}

TEST(Document, AReplayStopsAtAnEditThatDoesNotApplyAndKeepsTheEditsBeforeIt) {
  document::Document doc;
  ASSERT_TRUE(doc.open(scan(), nullptr));
  document::ProjectState s;
  s.scan = "scan.nii.gz";
  s.edits = {{{"op", "label"}, {"what", "Brush stroke"}, {"runs", {0, 10, 0, 6}}},
             document::cropRecord({{0, 0, 0}, {40, 4, 4}}),  // beyond the grid
             {{"op", "label"}, {"what", "Brush stroke"}, {"runs", {20, 10, 0, 6}}}};
  auto st = doc.replay(s, {}, true);
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("edit 2 (crop) does not apply"), std::string::npos) << st.error().message;
  EXPECT_EQ(count(*doc.labels(), 6), 10);
  EXPECT_EQ(doc.done().size(), 1u);
  EXPECT_EQ(doc.state().edits.size(), 1u);
}

TEST(Settings, RoundTripAndKeysAProjectDoesNotHoldOrCannotReadKeepTheirValues) {
  document::Settings s;
  s.filters = {image::GaussianParams{}};
  s.region.lower = 250;
  s.regionShown = true;
  s.snake.bubbles = {{{10, 12, 14}, 3.5}};
  s.activeLabel = 8;
  s.drawOver = {segmentation::DrawOver::OneLabel, 6};
  s.surface.recipe = surface::SurfaceRecipeKind::Smooth;
  s.meshed.surface = s.surface;
  s.meshed.surface->smooth.iterations = 40;
  const nlohmann::json j = document::settingsToJson(s);
  auto back = document::settingsFromJson(j);
  EXPECT_TRUE(back.problems.empty()) << back.problems;
  EXPECT_EQ(document::settingsToJson(back.settings), j);
  EXPECT_EQ(back.settings.surfaceToMake().smooth.iterations, 40);  // as the shown meshes were made
  EXPECT_EQ(back.settings.tetgenToMake().sizeMm, s.tetgen.sizeMm);  // no tetrahedra made: as the panel says
  EXPECT_TRUE(back.settings.surfaceToMake().topology.bridge);
  // Meshes shown by a project saved before the iso-surface's voxel fixes are made as they were then.
  nlohmann::json old = j;
  old["meshed"]["surface"].erase("bridge_diagonals");
  old["meshed"]["surface"].erase("plug_tunnels");
  auto before = document::settingsFromJson(old);
  EXPECT_TRUE(before.problems.empty()) << before.problems;
  EXPECT_FALSE(before.settings.surfaceToMake().topology.bridge);
  EXPECT_EQ(before.settings.surfaceToMake().topology.plugVoxels, 0);
  EXPECT_TRUE(before.settings.surface.topology.bridge);  // the panel's own: today's defaults
  EXPECT_EQ(before.settings.surfaceToMake().minPieceMm3, surface::SurfaceParams::kLargestPieceOnly);
  // Saved before a cut bone's pieces were all meshed: the largest piece alone, the voxel fixes kept.
  nlohmann::json largest = j;
  largest["meshed"]["surface"].erase("min_piece_mm3");
  auto onePiece = document::settingsFromJson(largest);
  EXPECT_TRUE(onePiece.problems.empty()) << onePiece.problems;
  EXPECT_EQ(onePiece.settings.surfaceToMake().minPieceMm3, surface::SurfaceParams::kLargestPieceOnly);
  EXPECT_TRUE(onePiece.settings.surfaceToMake().topology.bridge);
  EXPECT_EQ(onePiece.settings.surface.minPieceMm3, 500);

  document::Settings base;
  base.region.upper = 1800;
  nlohmann::json partial = {{"region", {{"lower", 300}, {"upper", 1500}, {"smoothness", 5}, {"shown", true}}},
                            {"snake", {{"itesations", 10}}}};
  auto read = document::settingsFromJson(partial, base);
  EXPECT_EQ(read.settings.region.upper, 1500);
  EXPECT_TRUE(read.settings.regionShown);
  EXPECT_EQ(read.settings.surface.recipe, base.surface.recipe);  // absent: the base's
  EXPECT_NE(read.problems.find("snake: "), std::string::npos) << read.problems;
  EXPECT_NE(read.problems.find("itesations"), std::string::npos) << read.problems;
}

TEST(Document, SettingsAreTheDocumentsJournalledPerChangedKeyBeforeTheyAreKept) {
  test::TempDir d;
  document::Document doc(d.file("journal.jsonl"));
  ASSERT_TRUE(doc.open(scan(), kOpen));
  document::Settings s = doc.settings();
  s.region.lower = 250;
  s.labels.labels[0].name = "left humerus";
  auto changed = doc.changeSettings(s);
  ASSERT_TRUE(changed);
  EXPECT_EQ(*changed, 12);  // the first time, every key: the journal holds none yet
  s.region.upper = 1500;
  changed = doc.changeSettings(s);
  ASSERT_TRUE(changed);
  EXPECT_EQ(*changed, 1);  // only the region
  EXPECT_EQ(doc.settings().region.upper, 1500);
  auto read = doc.journal().read();
  ASSERT_TRUE(read);
  EXPECT_EQ(read->records.back().value("key", ""), "region");
  EXPECT_EQ(*doc.changeSettings(s), 0);  // nothing changed, nothing written
  // Recovered and replayed, the settings come back typed.
  auto recovered = document::recover(doc.journal());
  ASSERT_TRUE(recovered);
  document::Document again;
  ASSERT_TRUE(again.open(scan(), nullptr));
  ASSERT_TRUE(again.replay(recovered->state, {}, true));
  EXPECT_EQ(again.settings().region.lower, 250);
  EXPECT_EQ(again.settings().labels.labels[0].name, "left humerus");
  // A journal that cannot be written refuses the change: the settings stay as they were.
  std::filesystem::remove(d.file("journal.jsonl"));
  std::filesystem::create_directory(d.file("journal.jsonl"));
  s.region.smoothness = 33;
  EXPECT_FALSE(doc.changeSettings(s));
  EXPECT_EQ(doc.settings().region.smoothness, 10);
}
