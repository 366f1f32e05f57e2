// osteomesh-cli end to end: phantom segmentation accuracy, replay, and every bad-input case
// (exit status 2, one line on stderr, no output file).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "DicomFixtures.h"
#include "TempDir.h"
#include "io/ImageFile.h"
#include "io/LabelMapFile.h"
#include "pipeline/Recipe.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

using test::cli;

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The stages of a report's recipe, by name, in order.
std::vector<std::string> stageIds(const nlohmann::json& report) {
  std::vector<std::string> ids;
  for (const auto& s : report["recipe"]["stages"]) ids.push_back(s["stage"]);
  return ids;
}

void expectBadInput(const test::CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

class CliPhantom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    auto r = cli("phantom --out " + dir_->path().string());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string file(const std::string& n) { return dir_->file(n); }
  static test::TempDir* dir_;
};
test::TempDir* CliPhantom::dir_ = nullptr;

}  // namespace

TEST_F(CliPhantom, RunRecipeSegmentsTheTibiaWithDiceAbove095) {
  auto r = cli("run " + file("phantom-recipe.json") + " --truth " + file("phantom-truth.nii.gz") + " --report " +
               file("report.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = readJson(file("report.json"));
  EXPECT_GE(report["dice"].get<double>(), 0.95);
  EXPECT_EQ(report["recipe"]["format"], "osteomesh-recipe");
  ASSERT_GE(report["stages"].size(), 6u);
  for (const auto& s : report["stages"]) {
    EXPECT_TRUE(s.contains("seconds"));
    EXPECT_GT(s["peak_rss_mb"].get<double>(), 0);
  }
  auto labels = io::readLabelMap(file("phantom-labels.nii.gz"));
  ASSERT_TRUE(labels);
  auto scan = io::readImageHeader(file("phantom.nii.gz"));
  EXPECT_TRUE(labels->labels.geom.sameGrid(scan->geom));
  EXPECT_EQ(labels->table.labels.at(0).name, "tibia");
}

TEST_F(CliPhantom, SegmentWithRoiAndFlagsKeepsTheFullGridAndReplays) {
  auto recipe = pipeline::loadRecipe(file("phantom-recipe.json"));
  ASSERT_TRUE(recipe);
  std::string bubbles;
  for (const auto& b : recipe->find<segmentation::SnakeParams>()->bubbles)
    bubbles += " --bubble " + std::to_string(b.center[0]) + "," + std::to_string(b.center[1]) + "," +
               std::to_string(b.center[2]) + "," + std::to_string(b.radiusMm);
  auto r = cli("segment " + file("phantom.nii.gz") + " --out " + file("roi.nii.gz") +
               " --preset tibia --roi 20,15,0,90,80,95 --lower 650 --iterations 300" + bubbles + " --truth " +
               file("phantom-truth.nii.gz") + " --report " + file("roi.json") + " --save-recipe " + file("roi-recipe.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = readJson(file("roi.json"));
  EXPECT_GE(report["dice"].get<double>(), 0.95);
  EXPECT_EQ(report["stages"][1]["stage"], "crop");
  auto labels = io::readLabelMap(file("roi.nii.gz"));
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->labels.geom.dims, (Index3{128, 128, 96}));
  // The saved recipe replays to the same label map.
  auto replay = pipeline::loadRecipe(file("roi-recipe.json"));
  ASSERT_TRUE(replay);
  replay->output = file("replay.nii.gz");
  ASSERT_TRUE(pipeline::saveRecipe(*replay, file("replay.json")));
  ASSERT_EQ(cli("run " + file("replay.json")).status, 0);
  EXPECT_EQ(io::readLabelMap(file("replay.nii.gz"))->labels.data, labels->labels.data);
}

// A bubble in the air beside the limb grows nothing: segment says which on stderr and in the report,
// and writes the tibia its other bubble grew.
TEST_F(CliPhantom, ABubbleOnNoBoneIsNamedAndTheRunGoesOn) {
  auto recipe = pipeline::loadRecipe(file("phantom-recipe.json"));
  ASSERT_TRUE(recipe);
  const auto& tibia = recipe->find<segmentation::SnakeParams>()->bubbles.front();
  const std::string c = std::to_string(tibia.center[0]) + "," + std::to_string(tibia.center[1]) + "," +
                        std::to_string(tibia.center[2]);
  auto r = cli("segment " + file("phantom.nii.gz") + " --preset tibia --lower 650 --iterations 100 --bubble " + c + "," +
               std::to_string(tibia.radiusMm) + ",6 --bubble 3,3,40,2,7 --out " + file("off-bone.nii.gz") +
               " --report " + file("off-bone.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: bubble 2 (label 7) at voxel 3,3,40 lies on no bone"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("bubble 1 "), std::string::npos) << r.err;
  const auto report = readJson(file("off-bone.json"));
  const auto stages = report["stages"];
  const auto rc = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s["stage"] == "region_competition"; });
  ASSERT_NE(rc, stages.end());
  const auto off = (*rc)["result"]["bubbles_off_bone"];
  ASSERT_EQ(off.size(), 1u) << off.dump();
  EXPECT_EQ(off[0]["bubble"], 2);
  EXPECT_EQ(off[0]["label"], 7);
  EXPECT_EQ(off[0]["center"], (nlohmann::json{3, 3, 40}));
  EXPECT_FALSE((*rc)["result"]["voxels_per_label"].contains("7"));
  EXPECT_NE(r.out.find(" label voxels\n"), std::string::npos) << r.out;  // one label: its own count
}

TEST_F(CliPhantom, SetChangesAnyParameterOfTheRecipe) {
  const std::string out = file("set-out");
  auto r = cli("mesh " + file("phantom-truth.nii.gz") + " --label 6 --no-tets --out " + out +
               " --set export.name=shin --set surface.smooth_iterations=20 --set 'export.formats=[\"stl\",\"ply\"]'" +
               " --report " + file("set.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/shin.stl"));
  EXPECT_TRUE(fs::exists(out + "/shin.ply"));
  const auto report = readJson(file("set.json"));
  EXPECT_EQ(report["recipe"]["stages"][0]["params"]["smooth_iterations"], 20);
  expectBadInput(cli("mesh " + file("phantom-truth.nii.gz") + " --label 6 --no-tets --out " + out + " --set tetgen.size_mm=3"),
                 "no tetgen stage (it has: surface, export; osteomesh-cli stages lists every stage)");
}

// A deck below the FE-ready bounds is written (the workstation shows where), but the command line
// says so on stderr and in the report; without the sliver removal TetGen leaves the fibula's at 9 degrees.
TEST_F(CliPhantom, MeshSaysWhenTheDeckIsNotFeReady) {
  const std::string out = file("fe-ready");
  for (const bool improve : {false, true}) {
    auto r = cli("mesh " + file("phantom-truth.nii.gz") + " --label 7 --out " + out + " --formats inp --set tetgen.improve=" +
                 (improve ? "true" : "false") + " --report " + file("fe-ready.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(fs::exists(out + "/fibula.inp"));
    const auto report = readJson(file("fe-ready.json"));
    const auto stages = report["stages"];
    const auto tetgen = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s["stage"] == "tetgen"; });
    ASSERT_NE(tetgen, stages.end());
    const auto& after = (*tetgen)["result"]["quality"];
    EXPECT_EQ(after["fe_ready"], improve) << after.dump();
    EXPECT_EQ(after["below_fe_ready"].get<int64_t>() > 0, !improve);
    EXPECT_EQ(r.err.find("warning: not FE-ready: ") != std::string::npos, !improve) << r.err;
  }
}

TEST_F(CliPhantom, InfoPrintsTheMetadataTables) {
  auto r = cli("info " + file("phantom.nii.gz"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"Modality", "KVP", "PixelSpacing", "Rows", "NumberOfSlices", "BitDepth", "VolumeMemoryUsage",
                          "SLICE CHECK"})
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
}

TEST_F(CliPhantom, BubbleOutsideTheImage) {
  auto r = cli("segment " + file("phantom.nii.gz") + " --out " + file("bad.nii.gz") + " --bubble 500,10,10,3");
  expectBadInput(r, "outside");
  EXPECT_FALSE(fs::exists(file("bad.nii.gz")));
}

TEST_F(CliPhantom, NanValues) {
  image::FloatVolume v(io::readImageHeader(file("phantom.nii.gz"))->geom, 0.0f);
  v.data[100] = std::nanf("");
  ASSERT_TRUE(io::writeImage(v, file("nan.nrrd")));  // ITK's NIfTI writer would turn NaN into 0
  auto r = cli("segment " + file("nan.nrrd") + " --out " + file("nan-labels.nii.gz") + " --bubble 10,10,10,3");
  expectBadInput(r, "NaN");
  EXPECT_FALSE(fs::exists(file("nan-labels.nii.gz")));
}

TEST(CliBadInput, MissingFolder) {
  test::TempDir dir;
  auto r = cli("segment /nonexistent/scan --out " + dir.file("x.nii.gz") + " --bubble 1,1,1,1");
  expectBadInput(r, "no such file");
  EXPECT_TRUE(fs::is_empty(dir.path()));
  expectBadInput(cli("info /nonexistent/scan"), "no such file");
}

TEST(CliBadInput, TruncatedDicom) {
  test::TempDir dir;
  test::writeDicomSeries(test::rampSeries(5, 1.0), dir.file("series"));
  fs::resize_file(dir.file("series/slice3.dcm"), 300);
  expectBadInput(cli("info " + dir.file("series")), "slice3.dcm");
  auto r = cli("segment " + dir.file("series") + " --out " + dir.file("x.nii.gz") + " --bubble 1,1,1,1");
  expectBadInput(r, "slice3.dcm");
  EXPECT_FALSE(fs::exists(dir.file("x.nii.gz")));
}

TEST(CliBadInput, NonImageFile) {
  test::TempDir dir;
  std::ofstream(dir.file("scan.dcm")) << std::string(128, '\0') << "DICMnot really";
  expectBadInput(cli("info " + dir.file("scan.dcm")), "scan.dcm");
  std::ofstream(dir.file("notes.txt")) << "hello";
  expectBadInput(cli("info " + dir.file("notes.txt")), "not a DICOM file");
}

TEST(CliBadInput, MixedSeries) {
  test::TempDir dir;
  auto a = test::rampSeries(3, 1.0), b = test::rampSeries(3, 1.0);
  b.seriesUid = "1.2.826.0.1.3680043.2.1125.99.3";
  for (auto& s : b.slices) s.fileName = "b" + s.fileName;
  test::writeDicomSeries(a, dir.file("s"));
  test::writeDicomSeries(b, dir.file("s"));
  auto r = cli("segment " + dir.file("s") + " --out " + dir.file("x.nii.gz") + " --bubble 1,1,1,1");
  expectBadInput(r, "pick one");
  EXPECT_FALSE(fs::exists(dir.file("x.nii.gz")));
  auto listed = cli("series " + dir.file("s"));
  EXPECT_EQ(listed.status, 0);
  EXPECT_NE(listed.out.find(b.seriesUid), std::string::npos);
  EXPECT_EQ(cli("info " + dir.file("s") + " --series " + b.seriesUid).status, 0);
}

TEST(CliBadInput, UnknownOptionsAndBadNumbers) {
  expectBadInput(cli("segment x --out y --frobnicate 3"), "frobnicate");
  expectBadInput(cli("segment x --out y --bubble 1,2,three,4"), "three");
  expectBadInput(cli("run /nonexistent/recipe.json"), "recipe");
}

TEST_F(CliPhantom, SegmentSolidifyRunsAfterTheSnakeAndKeepsTheTibia) {
  auto plain = cli("segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") + " --out " +
                   file("plain.nii.gz") + " --truth " + file("phantom-truth.nii.gz") + " --truth-label 6 --report " +
                   file("plain.json"));
  ASSERT_EQ(plain.status, 0) << plain.err;
  auto solid = cli("segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") + " --solidify --out " +
                   file("solid.nii.gz") + " --truth " + file("phantom-truth.nii.gz") + " --truth-label 6 --report " +
                   file("solid.json") + " --set solidify.closing_mm=2 --lower 640");
  ASSERT_EQ(solid.status, 0) << solid.err;
  const auto report = readJson(file("solid.json"));
  const std::vector<std::string> ids = stageIds(report);
  const auto at = std::find(ids.begin(), ids.end(), "solidify");
  ASSERT_NE(at, ids.end());
  EXPECT_EQ(*(at - 1), "fill_holes");  // after the snake and its hole filling, before the clean-up
  EXPECT_EQ(report["recipe"]["stages"][at - ids.begin()]["params"]["closing_mm"], 2.0);
  double lower = 0;  // the rim at the recipe's bone threshold, which --lower moved
  for (const auto& s : report["recipe"]["stages"])
    if (s["stage"] == "intensity_region") lower = s["params"]["lower"];
  EXPECT_EQ(report["recipe"]["stages"][at - ids.begin()]["params"]["rim_hu"], lower);
  const double before = readJson(file("plain.json"))["dice"], after = report["dice"];
  std::printf("phantom tibia: Dice %.4f without solidify, %.4f with\n", before, after);
  EXPECT_GE(after, before - 0.005);
  EXPECT_GE(after, 0.95);
}

// The phantom's edge is blurred: at a bone threshold of 250 HU the snake takes a halo the truth
// (which lies at the half-way HU) does not; the trim at 0.4 of the way takes it off again.
TEST_F(CliPhantom, TrimEdgesGoesBeforeTheCleanupAndTakesOffTheHalo) {
  const std::string common = "segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") +
                             " --lower 250 --truth " + file("phantom-truth.nii.gz") + " --truth-label 6";
  auto plain = cli(common + " --out " + file("untrimmed.nii.gz") + " --report " + file("untrimmed.json"));
  ASSERT_EQ(plain.status, 0) << plain.err;
  auto trimmed = cli(common + " --trim-edges --set trim_edges.fraction=0.4 --out " + file("trimmed.nii.gz") + " --report " +
                     file("trimmed.json"));
  ASSERT_EQ(trimmed.status, 0) << trimmed.err;
  const auto report = readJson(file("trimmed.json"));
  const std::vector<std::string> ids = stageIds(report);
  const auto at = std::find(ids.begin(), ids.end(), "trim_edges");
  ASSERT_NE(at, ids.end());
  EXPECT_EQ(*(at + 1), "components");
  EXPECT_EQ(report["recipe"]["stages"][at - ids.begin()]["params"]["fraction"], 0.4);
  int64_t off = -1;
  for (const auto& s : report["stages"])
    if (s["stage"] == "trim_edges") off = s["result"]["voxels_trimmed"].get<int64_t>();
  const double before = readJson(file("untrimmed.json"))["dice"], after = report["dice"];
  std::printf("phantom tibia at 250 HU: Dice %.4f untrimmed, %.4f trimmed (%lld voxels)\n", before, after,
              static_cast<long long>(off));
  EXPECT_GT(off, 1000);
  EXPECT_GE(after, before + 0.03);
  EXPECT_GE(after, 0.98);
  // The report's recipe with a second trim after the first (the scan is kept until the last has run)
  // replays; the second finds nothing left to trim at the same fraction.
  auto twice = pipeline::recipeFromJson(report["recipe"]);
  ASSERT_TRUE(twice) << twice.error().message;
  twice->stages.insert(twice->stages.begin() + (at - ids.begin()) + 1, twice->stages[size_t(at - ids.begin())]);
  twice->output = file("twice.nii.gz");
  ASSERT_TRUE(pipeline::saveRecipe(*twice, file("twice.json")));
  auto again = cli("run " + file("twice.json") + " --report " + file("twice-report.json"));
  ASSERT_EQ(again.status, 0) << again.err;
  std::vector<int64_t> trims;
  const auto replayed = readJson(file("twice-report.json"));
  for (const auto& s : replayed["stages"])
    if (s["stage"] == "trim_edges") trims.push_back(s["result"]["voxels_trimmed"].get<int64_t>());
  EXPECT_EQ(trims, (std::vector<int64_t>{off, 0}));
}

TEST_F(CliPhantom, DiceWithoutALabelReportsEveryLabelAtOnce) {
  auto r = cli("dice " + file("phantom-truth.nii.gz") + " " + file("phantom-truth.nii.gz"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("tibia"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fibula"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean Dice of 2 labels: 1.0000"), std::string::npos) << r.out;
}

// With a truth, every label is scored after each stage that changes the labels (the report's
// dice_per_label per stage, the last with names and counts, and a table on stdout): how each step
// moved each bone. The tibia from the recipe's bubbles, the fibula from three on its cortex.
TEST_F(CliPhantom, TruthScoresEveryLabelAfterEachStage) {
  auto truth = io::readLabelMap(file("phantom-truth.nii.gz"));
  auto scan = io::readImage<float>(file("phantom.nii.gz"));
  ASSERT_TRUE(truth && scan);
  std::string bubbles;  // --bubble replaces the recipe's bubbles: the tibia's given again
  const auto recipe = readJson(file("phantom-recipe.json"));
  for (const auto& s : recipe["stages"])
    if (s["stage"] == "region_competition")
      for (const auto& b : s["params"]["bubbles"])
        bubbles += " --bubble " + std::to_string(b["center"][0].get<int>()) + "," + std::to_string(b["center"][1].get<int>()) +
                   "," + std::to_string(b["center"][2].get<int>()) + "," + std::to_string(b["radius_mm"].get<double>());
  const Index3 d = truth->labels.geom.dims;
  int64_t fibulaVoxels = 0;
  for (uint8_t v : truth->labels.data) fibulaVoxels += v == 7;
  for (int64_t k : {d[2] / 4, d[2] / 2, 3 * d[2] / 4}) {
    bool placed = false;
    for (int64_t j = 0; j < d[1] && !placed; ++j)
      for (int64_t i = 0; i < d[0] && !placed; ++i)
        if (truth->labels.at(i, j, k) == 7 && scan->at(i, j, k) > 1000) {
          bubbles += " --bubble " + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) + ",3,7";
          placed = true;
        }
    ASSERT_TRUE(placed) << k;
  }
  auto r = cli("segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") + bubbles +
               " --solidify --out " + file("scored.nii.gz") + " --truth " + file("phantom-truth.nii.gz") + " --report " +
               file("scored.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = readJson(file("scored.json"));
  std::vector<std::string> scored;
  nlohmann::json last;
  for (const auto& s : report["stages"])
    if (s.contains("dice_per_label")) {
      scored.push_back(s["stage"]);
      last = s["dice_per_label"];
      for (const char* label : {"6", "7"}) {
        ASSERT_TRUE(last.contains(label)) << s["stage"] << " " << label;
        EXPECT_GT(last[label].get<double>(), 0.1) << s["stage"] << " " << label;  // the snake grew each
        EXPECT_LE(last[label].get<double>(), 1.0);
      }
    }
  EXPECT_EQ(scored, (std::vector<std::string>{"region_competition", "fill_holes", "solidify", "components"}));
  ASSERT_EQ(report["dice_per_label"].size(), 2u);
  for (const auto& l : report["dice_per_label"]) {
    const int label = l["label"];
    EXPECT_EQ(l["name"], label == 6 ? "tibia" : "fibula");
    EXPECT_DOUBLE_EQ(l["dice"].get<double>(), last[std::to_string(label)].get<double>());
    if (label == 7) EXPECT_EQ(l["truth_voxels"].get<int64_t>(), fibulaVoxels);
  }
  EXPECT_DOUBLE_EQ(report["dice"].get<double>(), last["6"].get<double>());  // --truth-label: the recipe's label
  EXPECT_GE(report["dice"].get<double>(), 0.95);
  EXPECT_NE(r.out.find("Dice per label after each stage"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fibula"), std::string::npos) << r.out;

  // A truth bone the run seeded none of keeps the name the recipe gives it (not the bones' table's).
  auto named = recipe;
  named["label_table"] = nlohmann::json::array({{{"value", 7}, {"name", "left fibula"}, {"color", {200, 200, 60}}}});
  std::ofstream(file("named-recipe.json")) << named.dump();
  r = cli("segment " + file("phantom.nii.gz") + " --recipe " + file("named-recipe.json") + " --out " +
          file("tibia-only.nii.gz") + " --truth " + file("phantom-truth.nii.gz") + " --report " + file("tibia-only.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto fibula = readJson(file("tibia-only.json"))["dice_per_label"][1];
  EXPECT_EQ(fibula["label"], 7);
  EXPECT_EQ(fibula["name"], "left fibula");
  EXPECT_EQ(fibula["voxels"], 0);
  EXPECT_NE(r.out.find("left fibula"), std::string::npos) << r.out;

  // A truth on another grid is refused before any stage runs, and nothing is written.
  const std::string other = file("other-grid.nii.gz");
  image::LabelVolume small(Geometry{{4, 4, 4}, {1, 1, 1}, {0, 0, 0}});
  ASSERT_TRUE(io::writeLabelMap({small, {}}, other));
  expectBadInput(cli("segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") + " --out " +
                     file("refused.nii.gz") + " --truth " + other),
                 "not on the scan's grid");
  EXPECT_FALSE(fs::exists(file("refused.nii.gz")));
}

TEST_F(CliPhantom, SegmentAutoBubblesSeedsTheSnakeWithoutAnyBubbleGiven) {
  auto r = cli("segment " + file("phantom.nii.gz") + " --recipe " + file("phantom-recipe.json") +
               " --set 'region_competition.bubbles=[]' --auto-bubbles --set suggest_bubbles.max_bubbles=1 --out " +
               file("auto.nii.gz") + " --report " + file("auto.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = readJson(file("auto.json"));
  nlohmann::json bubble, snake;
  for (const auto& s : report["stages"]) {
    if (s["stage"] == "suggest_bubbles") bubble = s["result"]["bubbles"].at(0);
    if (s["stage"] == "region_competition") snake = s["result"];
  }
  ASSERT_TRUE(bubble.is_array());
  auto truth = io::readLabelMap(file("phantom-truth.nii.gz"));
  ASSERT_TRUE(truth);
  EXPECT_EQ(truth->labels.at(bubble[0].get<int64_t>(), bubble[1].get<int64_t>(), bubble[2].get<int64_t>()), 6);  // in the tibia
  EXPECT_GT(snake["voxels_per_label"]["6"].get<int64_t>(), 1000);  // the snake grew from it
}
