// The edit journal and the project state it rebuilds.
#include <gtest/gtest.h>

#include <fstream>

#include "TempDir.h"
#include "document/Journal.h"
#include "document/Project.h"

using namespace osteo;

TEST(Journal, ReplaysEditsAndDropsATornLastLine) {
  test::TempDir dir;
  document::Journal j(dir.file("journal.jsonl"));
  EXPECT_TRUE(j.empty());
  ASSERT_TRUE(j.append({{"op", "open"}, {"scan", "phantom"}}));
  ASSERT_TRUE(j.append(document::cropRecord({{1, 2, 3}, {40, 50, 60}})));
  ASSERT_TRUE(j.append(document::cropRecord({{0, 0, 0}, {10, 10, 10}})));
  ASSERT_TRUE(j.append({{"op", "undo"}}));
  ASSERT_TRUE(j.append({{"op", "window_level"}, {"window", 400}, {"level", 40}}));
  std::ofstream(dir.file("journal.jsonl"), std::ios::app) << R"({"op": "crop", "bo)";  // killed mid-write
  auto read = j.read();
  ASSERT_TRUE(read);
  EXPECT_EQ(read->damagedLine, 0);  // a torn last line is expected after a kill: no warning
  const auto& records = read->records;
  ASSERT_EQ(records.size(), 5u);
  document::ProjectState s;
  for (const auto& r : records) ASSERT_TRUE(document::applyRecord(s, r));
  EXPECT_EQ(s.scan, "phantom");
  ASSERT_EQ(s.edits.size(), 1u);
  EXPECT_EQ(s.edits[0]["box"][5], 60);
  ASSERT_EQ(s.redo.size(), 1u);
  EXPECT_EQ(s.window, 400);
}

TEST(Journal, ResetKeepsOneStateRecordAndProjectsRoundTrip) {
  test::TempDir dir;
  document::ProjectState s;
  s.scan = "/data/knee";
  s.edits = {document::cropRecord({{1, 1, 1}, {9, 9, 9}}), {{"op", "label"}, {"what", "brush"}, {"runs", {5, 3, 0, 6}}}};
  s.settings["snake"] = {{"propagation", 2.0}};
  s.roi = image::Box{{2, 2, 2}, {5, 5, 5}};
  s.replaceDefective = true;
  document::Journal j(dir.file("journal.jsonl"));
  ASSERT_TRUE(j.append({{"op", "open"}, {"scan", "x"}}));
  ASSERT_TRUE(j.reset({{"op", "state"}, {"project", document::toJson(s)}}));
  auto read = j.read();
  ASSERT_EQ(read->records.size(), 1u);
  document::ProjectState back;
  ASSERT_TRUE(document::applyRecord(back, read->records.front()));
  EXPECT_TRUE(back == s);
  ASSERT_TRUE(document::saveProject(s, dir.file("p.osteo")));
  auto loaded = document::loadProject(dir.file("p.osteo"));
  ASSERT_TRUE(loaded);
  EXPECT_TRUE(*loaded == s);
  EXPECT_FALSE(document::loadProject(dir.file("missing.osteo")));
  EXPECT_FALSE(document::applyRecord(back, {{"op", "teleport"}}));
}

TEST(Journal, LabelEditsUndoAndSettingsReplay) {
  document::ProjectState s;
  ASSERT_TRUE(document::applyRecord(s, {{"op", "open"}, {"scan", "phantom"}}));
  ASSERT_TRUE(document::applyRecord(s, {{"op", "label"}, {"what", "brush"}, {"runs", {1, 2, 0, 3}}}));
  ASSERT_TRUE(document::applyRecord(s, {{"op", "filter"}, {"chain", nlohmann::json::array()}, {"box", nullptr}}));
  ASSERT_TRUE(document::applyRecord(s, {{"op", "undo"}}));
  ASSERT_TRUE(document::applyRecord(s, {{"op", "set"}, {"key", "stretch"}, {"value", {{"points", {{0, 0}, {1, 1}}}}}}));
  EXPECT_EQ(s.edits.size(), 1u);
  EXPECT_EQ(s.redo.size(), 1u);
  EXPECT_EQ(s.settings["stretch"]["points"][1][0], 1);
  EXPECT_EQ(s.cropCount(), 0);
  ASSERT_TRUE(document::applyRecord(s, {{"op", "redo"}}));
  EXPECT_EQ(s.edits.size(), 2u);
  // replacing defective slices is allowed after label edits but not after a crop
  EXPECT_TRUE(document::applyRecord(s, {{"op", "replace_defective"}}));
  ASSERT_TRUE(document::applyRecord(s, document::cropRecord({{0, 0, 0}, {3, 3, 3}})));
  EXPECT_FALSE(document::applyRecord(s, {{"op", "replace_defective"}}));
}

TEST(Journal, ADamagedLineBeforeTheEndIsReportedWithWhatPrecedesIt) {
  test::TempDir dir;
  document::Journal j(dir.file("journal.jsonl"));
  ASSERT_TRUE(j.append({{"op", "open"}, {"scan", "phantom"}}));
  ASSERT_TRUE(j.append({{"op", "window_level"}, {"window", 400}, {"level", 40}}));
  std::ofstream(dir.file("journal.jsonl"), std::ios::app) << "{\"op\": garbage\n";
  ASSERT_TRUE(j.append({{"op", "undo"}}));
  ASSERT_TRUE(j.append({{"op", "window_level"}, {"window", 10}, {"level", 4}}));
  auto read = j.read();
  ASSERT_TRUE(read);
  EXPECT_EQ(read->records.size(), 2u);
  EXPECT_EQ(read->damagedLine, 3);
  EXPECT_EQ(read->linesLost, 3);
}

// Found by fuzz_journal: a box coordinate beyond int64 (nlohmann parses it as a float) was cast to an
// integer. It is an error now, as a fraction is.
TEST(Journal, BoxCoordinatesMustBeWholeNumbersInRange) {
  document::ProjectState s;
  ASSERT_TRUE(document::applyRecord(s, {{"op", "open"}, {"scan", "phantom"}}));
  const auto huge = nlohmann::json::parse(R"({"op": "crop", "box": [5, 2, 3, 401111111111111111111111111111111, 50, 60]})");
  EXPECT_FALSE(document::applyRecord(s, huge));
  EXPECT_FALSE(document::applyRecord(s, {{"op", "crop"}, {"box", {1, 2, 3, 4.5, 5, 6}}}));
  EXPECT_FALSE(document::boxFromJson(nlohmann::json::array({1, 2, 3})));
  EXPECT_TRUE(document::boxFromJson(nlohmann::json::array({1, 2, 3, 4, 5, 6})));
}
