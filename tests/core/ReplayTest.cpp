// A workstation project rebuilt headless (core's replayProject and `osteomesh-cli replay`): crops,
// filter chains and label edits applied in order give the label map the session left, voxel for
// voxel; an edit that does not fit its volume stops the replay and names the edit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TempDir.h"
#include "base/ParamsJson.h"
#include "document/DerivedMeshes.h"
#include "document/Replay.h"
#include "document/SessionRecipe.h"
#include "image/Crop.h"
#include "image/GaussianFilter.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/FilterChain.h"
#include "pipeline/Presets.h"
#include "segmentation/LabelEdit.h"
#include "surface/SurfaceRecipe.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

const image::Box kCrop{{20, 15, 0}, {100, 95, 95}};

// A block of label 6 inside the tibia's bounding box of the cropped grid, as a brush stroke journals it.
segmentation::LabelDelta stroke(const Geometry& g) {
  std::vector<segmentation::LabelDelta::Change> changes;
  for (int64_t k = 20; k < 50; ++k)
    for (int64_t j = 20; j < 40; ++j)
      for (int64_t i = 25; i < 45; ++i) changes.push_back({g.offset(i, j, k), 0, 6});
  return segmentation::LabelDelta::fromChanges(std::move(changes));
}

document::ProjectState session() {
  document::ProjectState p;
  p.scan = "phantom";
  Geometry cropped = phantom::phantomScan().volume.geom;
  cropped.dims = {81, 81, 96};
  pipeline::FilterChain chain{image::GaussianParams{}};
  p.edits = {document::cropRecord(kCrop),
             {{"op", "filter"}, {"chain", pipeline::chainToJson(chain)}, {"box", nullptr}},
             {{"op", "label"}, {"what", "brush"}, {"runs", stroke(cropped).toJson()}}};
  surface::SurfaceParams sp;
  sp.recipe = surface::SurfaceRecipeKind::Smooth;
  sp.smooth.iterations = 20;
  p.settings["surface"] = osteo::paramsToJson(sp);
  return p;
}

}  // namespace

TEST(Replay, ProjectGivesTheSessionsScanAndLabelMap) {
  TaskContext ctx;
  auto r = document::replayProject(session(), ctx);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->edits, 3);
  // The same edits done by hand.
  auto scan = image::crop(phantom::phantomScan().volume, kCrop);
  auto filtered = pipeline::filterScan(scan, {image::GaussianParams{}}, std::nullopt, ctx);
  ASSERT_TRUE(filtered);
  EXPECT_EQ(r->volume->geom.dims, (Index3{81, 81, 96}));
  EXPECT_EQ(r->volume->data, filtered->data);
  image::LabelVolume labels;
  labels.geom = scan.geom;
  labels.data.assign(size_t(labels.geom.voxelCount()), 0);
  stroke(labels.geom).apply(labels);
  EXPECT_EQ(r->labels->data, labels.data);
  ASSERT_TRUE(r->table.find(6));
  EXPECT_EQ(r->table.find(6)->name, "tibia");
}

TEST(Replay, AnEditThatDoesNotFitStopsTheReplayAndNamesIt) {
  TaskContext ctx;
  auto p = session();
  p.edits.insert(p.edits.begin() + 1, document::cropRecord({{0, 0, 0}, {90, 90, 120}}));  // beyond the cropped grid
  auto r = document::replayProject(p, ctx);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("edit 2 (crop)"), std::string::npos) << r.error().message;
  p = session();
  p.edits.push_back({{"op", "label"}, {"runs", {81 * 81 * 96 - 2, 5, 0, 6}}});  // runs past the last voxel
  r = document::replayProject(p, ctx);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("edit 4 (label)"), std::string::npos) << r.error().message;
}

TEST(Replay, CommandLineWritesTheLabelMapAndMeshesWithTheProjectsSettings) {
  test::TempDir d;
  const std::string project = d.file("leg.osteo");
  ASSERT_TRUE(document::saveProject(session(), project));
  TaskContext ctx;
  auto expected = document::replayProject(session(), ctx);
  ASSERT_TRUE(expected);
  auto r = test::cli("replay " + project + " --out " + d.file("out"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto labels = io::readLabelMap(d.file("out/labels.nii.gz"));
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->labels.data, expected->labels->data);
  EXPECT_EQ(labels->labels.geom.dims, expected->labels->geom.dims);
  r = test::cli("replay " + project + " --out " + d.file("mesh") + " --mesh --formats stl --report " + d.file("r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d.file("mesh/labels.nii.gz")));
  EXPECT_TRUE(fs::exists(d.file("mesh/bone.stl")));
  std::ifstream report(d.file("r.json"));
  EXPECT_EQ(nlohmann::json::parse(report)["recipe"]["stages"][0]["params"]["recipe"], "smooth");  // the project's, not SDS
  // A failing mesh leaves nothing, not even the label map.
  r = test::cli("replay " + project + " --out " + d.file("bad") + " --mesh --formats stl,bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(d.file("bad")));
}

namespace {

// A session as the workstation journals it on the phantom: the preset's filters applied, a crop, the
// snake run from the phantom's tibia bubbles and finished into label 6, its holes filled and its
// largest part kept, and one brush stroke. Label runs are left empty: the recipe is made from what
// each edit came from, not from the voxels it changed.
document::ProjectState snakeSession(const std::vector<segmentation::Bubble>& fullGridBubbles) {
  auto preset = pipeline::loadPreset("tibia");
  EXPECT_TRUE(preset);
  pipeline::FilterChain chain;
  segmentation::IntensityRegionParams region;
  segmentation::SnakeParams snake;
  for (const auto& s : preset->stages)
    std::visit(
        [&](const auto& p) {
          using P = std::decay_t<decltype(p)>;
          if constexpr (std::is_constructible_v<pipeline::FilterStage, P>) chain.push_back(p);
          if constexpr (std::is_same_v<P, segmentation::IntensityRegionParams>) region = p;
          if constexpr (std::is_same_v<P, segmentation::SnakeParams>) snake = p;
        },
        s);
  region.lower = 650;  // as the phantom's own recipe: the midpoint of its blurred cortex edge
  for (auto b : fullGridBubbles) {  // the workstation's bubbles live on the cropped grid
    for (size_t a = 0; a < 3; ++a) b.center[a] -= kCrop.lo[a];
    snake.bubbles.push_back(b);
  }
  const nlohmann::json none = nlohmann::json::array();
  document::ProjectState p;
  p.scan = "phantom";
  p.edits = {{{"op", "filter"}, {"chain", pipeline::chainToJson(chain)}, {"box", nullptr}},
             document::cropRecord(kCrop),
             {{"op", "label"}, {"what", "Snake result"}, {"runs", none},
              {"from", {{"label", 6}, {"roi", document::boxJson({{0, 0, 0}, {80, 80, 95}})},
                        {"stages", {pipeline::stageToJson(region), pipeline::stageToJson(snake)}}}}},
             {{"op", "label"}, {"what", "Fill holes"}, {"runs", none},
              {"from", {{"label", 6}, {"stages", {pipeline::stageToJson(segmentation::HoleFillParams{})}}}}},
             {{"op", "label"}, {"what", "Keep largest component"}, {"runs", none},
              {"from", {{"label", 6}, {"stages", {pipeline::stageToJson(segmentation::ComponentsParams{})}}}}},
             {{"op", "label"}, {"what", "Brush stroke"}, {"runs", none}}};
  return p;
}

}  // namespace

TEST(SessionRecipe, PositionsInWorldMillimetresAndTheSnakeAsItRan) {
  const auto ph = phantom::makeLimbPhantom({});
  const Geometry grid = phantom::phantomScan().volume.geom;
  auto r = document::recipeFromProject(snakeSession(ph.tibiaBubbles), grid);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->handEdits, 1);
  std::vector<std::string> ids;
  for (const auto& s : r->recipe.stages) ids.push_back(pipeline::stageId(s));
  EXPECT_EQ(ids, (std::vector<std::string>{"crop", "aniso", "intensity_region", "region_competition", "fill_holes",
                                           "components"}));
  EXPECT_EQ(r->recipe.label.value, 6);
  // The crop is the snake's ROI, the whole cropped grid here: its world corners are kCrop's.
  const auto* crop = r->recipe.find<image::CropParams>();
  const Vec3 lo = grid.toWorld({double(kCrop.lo[0]), double(kCrop.lo[1]), double(kCrop.lo[2])});
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(crop->roiMm[size_t(a)], lo[a], 1e-9);
  auto box = image::resolveBox(*crop, grid);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->lo, kCrop.lo);
  EXPECT_EQ(box->hi, kCrop.hi);
  // The bubbles, in world mm, land on the voxels they were placed on.
  const auto* snake = r->recipe.find<segmentation::SnakeParams>();
  EXPECT_TRUE(snake->bubbles.empty());
  ASSERT_EQ(snake->bubblesMm.size(), ph.tibiaBubbles.size());
  for (size_t i = 0; i < ph.tibiaBubbles.size(); ++i) {
    const Vec3 ix = grid.toIndex({snake->bubblesMm[i].center[0], snake->bubblesMm[i].center[1], snake->bubblesMm[i].center[2]});
    for (size_t a = 0; a < 3; ++a) EXPECT_NEAR(ix[a], double(ph.tibiaBubbles[i].center[a]), 1e-6);
  }
  // Without a snake result there is nothing to make a recipe of.
  auto p = snakeSession(ph.tibiaBubbles);
  p.edits.erase(p.edits.begin() + 2);
  EXPECT_FALSE(document::recipeFromProject(p, grid));
}

TEST(SessionRecipe, RunsOnAnotherPhantomToAPlausibleTibia) {
  test::TempDir d;
  const std::string project = d.file("leg.osteo");
  ASSERT_TRUE(document::saveProject(snakeSession(phantom::makeLimbPhantom({}).tibiaBubbles), project));
  ASSERT_EQ(test::cli("phantom --seed 7 --out " + d.file("other")).status, 0);
  auto r = test::cli("replay " + project + " --scan " + d.file("other/phantom.nii.gz") + " --out " + d.file("out") +
                     " --truth " + d.file("other/phantom-truth.nii.gz") + " --truth-label 6 --report " + d.file("r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 hand edit(s)"), std::string::npos) << r.out;
  std::ifstream in(d.file("r.json"));
  const double dice = nlohmann::json::parse(in)["dice"].get<double>();
  EXPECT_GE(dice, 0.9);
  std::printf("the session's recipe on the phantom of seed 7: Dice %.3f against its truth\n", dice);
}

TEST(SessionRecipe, AProjectStoresItsScanGridSoReplayOnAnotherScanDoesNotNeedItsOwn) {
  test::TempDir d;
  auto session = snakeSession(phantom::makeLimbPhantom({}).tibiaBubbles);
  session.scan = d.file("moved-away/scan.nii.gz");  // the project's own scan is gone
  auto j = document::toJson(session);
  EXPECT_TRUE(j.at("scan_grid").is_null());
  session.scanGrid = phantom::phantomScan().volume.geom;
  auto back = document::projectFromJson(document::toJson(session));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->scanGrid->dims, session.scanGrid->dims);
  EXPECT_EQ(back->scanGrid->origin, session.scanGrid->origin);
  const std::string project = d.file("leg.osteo");
  ASSERT_TRUE(document::saveProject(session, project));
  ASSERT_EQ(test::cli("phantom --seed 7 --out " + d.file("other")).status, 0);
  auto r = test::cli("replay " + project + " --scan " + d.file("other/phantom.nii.gz") + " --out " + d.file("out") +
                     " --truth " + d.file("other/phantom-truth.nii.gz") + " --truth-label 6 --report " + d.file("r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(d.file("r.json"));
  EXPECT_GE(nlohmann::json::parse(in)["dice"].get<double>(), 0.9);
  // The journal's open record carries the grid too; a grid that lies is refused.
  document::ProjectState s;
  ASSERT_TRUE(document::applyRecord(s, document::openRecord("scan.nii.gz", "", *session.scanGrid)));
  EXPECT_EQ(s.scanGrid->spacing, session.scanGrid->spacing);
  auto bad = document::gridJson(*session.scanGrid);
  bad["spacing"][1] = -0.5;
  EXPECT_FALSE(document::gridFromJson(bad));
  j = document::toJson(session);
  j["scan_grid"]["dims"] = {512, 512};
  EXPECT_FALSE(document::projectFromJson(j));
}

TEST(DerivedMeshes, StaleOnceAnEditTouchesTheirLabelsOrTheGrid) {
  image::LabelVolume labels;
  labels.geom.dims = {10, 10, 10};
  labels.data.assign(1000, 0);
  auto paint = [&](uint8_t value, int64_t from) {
    std::vector<segmentation::LabelDelta::Change> c;
    for (int64_t o = from; o < from + 5; ++o) c.push_back({o, labels.data[size_t(o)], value});
    auto d = segmentation::LabelDelta::fromChanges(std::move(c));
    d.apply(labels);
    return d;
  };
  document::DerivedMeshes m;
  EXPECT_FALSE(m.labelsEdited(paint(6, 0)));  // no meshes: nothing to make stale
  m.madeFrom({6});
  EXPECT_TRUE(m.exist());
  EXPECT_FALSE(m.stale());
  EXPECT_FALSE(m.labelsEdited(paint(7, 100)));  // another bone
  EXPECT_FALSE(m.stale());
  EXPECT_TRUE(m.labelsEdited(paint(7, 2)));  // voxels of label 6 become 7: 6 changed
  EXPECT_TRUE(m.stale());
  EXPECT_FALSE(m.labelsEdited(paint(6, 200)));  // already stale: reported once
  m.madeFrom({6, 7});
  EXPECT_TRUE(m.labelsEdited(paint(0, 100)));  // erasing label 7
  m.madeFrom({6});
  EXPECT_TRUE(m.gridReplaced());
  m.clear();
  EXPECT_FALSE(m.exist());
  EXPECT_FALSE(m.gridReplaced());
}
