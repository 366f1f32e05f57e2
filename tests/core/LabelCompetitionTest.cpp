// Several bones in one snake run: bubbles carry labels, the labels compete, clean-up works per label.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "phantom/LimbPhantom.h"
#include "pipeline/Presets.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/LabelCompetition.h"

using namespace osteo;
using segmentation::SnakeParams;

namespace {

// Two bones end to end along z with no gap between them (a joint the threshold does not separate):
// a cylinder of radius 6 voxels, truth label 4 below z = 32 and 5 from it up.
struct Joint {
  image::FloatVolume speed;
  image::LabelVolume truth;
};
Joint joint() {
  Geometry g;
  g.dims = {24, 24, 64};
  Joint j{image::FloatVolume(g), image::LabelVolume(g)};
  for (int64_t k = 0; k < 64; ++k)
    for (int64_t y = 0; y < 24; ++y)
      for (int64_t x = 0; x < 24; ++x) {
        const bool bone = std::hypot(x - 11.5, y - 11.5) < 6 && k >= 4 && k < 60;
        j.speed.at(x, y, k) = bone ? 1.0f : -1.0f;
        j.truth.at(x, y, k) = bone ? (k < 32 ? 4 : 5) : 0;
      }
  return j;
}

SnakeParams twoSeeds() {
  SnakeParams p;
  p.bubbles = {{{12, 12, 14}, 3.0, 4}, {{12, 12, 50}, 3.0, 5}};
  return p;
}

// The tibia preset's recipe with the phantom's tibia bubbles (the recipe's label, 6) and its fibula
// bubbles carrying label 7.
Result<pipeline::Recipe> tibiaAndFibulaRecipe(const phantom::LimbPhantom& ph) {
  auto recipe = pipeline::loadPreset("tibia");
  if (!recipe) return recipe;
  auto* snake = recipe->find<SnakeParams>();
  if (!snake) return badInput("the tibia preset has no snake");
  snake->bubbles = ph.tibiaBubbles;
  for (auto b : ph.fibulaBubbles) {
    b.label = phantom::kFibulaLabel;
    snake->bubbles.push_back(b);
  }
  return recipe;
}

}  // namespace

TEST(LabelCompetition, TwoBonesAcrossAJointStaySeparate) {
  const Joint j = joint();
  auto lc = segmentation::LabelCompetition::create(j.speed, twoSeeds(), {0, 0, 0}, 6);
  ASSERT_TRUE(lc) << lc.error().message;
  ASSERT_EQ((*lc)->values(), (std::vector<uint8_t>{4, 5}));
  TaskContext ctx;
  auto st = (*lc)->run(120, ctx);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->iterations, 120);
  const auto labels = (*lc)->labels();
  // Each bone grew to its own end and stopped at the other: the meeting plane is within two voxels of
  // the joint (the seeds are 18 and 20 voxels from it), whatever each bone's own extent.
  const double d4 = *pipeline::dice(labels, 4, j.truth, 4), d5 = *pipeline::dice(labels, 5, j.truth, 5);
  std::printf("joint: Dice lower bone %.3f, upper bone %.3f, contested voxels %lld\n", d4, d5,
              static_cast<long long>((*lc)->contested()));
  EXPECT_GT(d4, 0.9);
  EXPECT_GT(d5, 0.9);
  int64_t low4 = 0, high5 = 0;
  for (int64_t k = 0; k < 64; ++k)
    for (int64_t y = 0; y < 24; ++y)
      for (int64_t x = 0; x < 24; ++x) {
        low4 += labels.at(x, y, k) == 4 && k >= 34;
        high5 += labels.at(x, y, k) == 5 && k < 30;
      }
  EXPECT_EQ(low4, 0);
  EXPECT_EQ(high5, 0);
  // Deterministic: the same run again gives the same labels voxel for voxel; a rewind starts over.
  auto again = segmentation::LabelCompetition::create(j.speed, twoSeeds(), {0, 0, 0}, 6);
  ASSERT_TRUE((*again)->run(120, ctx));
  EXPECT_EQ((*again)->labels().data, labels.data);
  (*again)->rewind();
  EXPECT_EQ((*again)->status().iterations, 0);
  ASSERT_TRUE((*again)->run(120, ctx));
  EXPECT_EQ((*again)->labels().data, labels.data);
  // Run in steps that are not multiples of the meeting round (the workstation's Step 33, 45, 42), the
  // fronts meet at the same iterations: the contour of one run of 120, as a recipe replays it.
  (*again)->rewind();
  for (int n : {33, 45, 42}) ASSERT_TRUE((*again)->run(n, ctx));
  EXPECT_EQ((*again)->status().iterations, 120);
  EXPECT_EQ((*again)->labels().data, labels.data);
}

TEST(LabelCompetition, OneLabelIsPlainRegionCompetitionAndLeaksAcrossTheJoint) {
  // Without competition the one front fills both bones: the case the labels are for.
  const Joint j = joint();
  SnakeParams p = twoSeeds();
  p.bubbles.pop_back();
  p.bubbles[0].label = 0;  // the run's own label
  auto lc = segmentation::LabelCompetition::create(j.speed, p, {0, 0, 0}, 6);
  ASSERT_TRUE(lc);
  TaskContext ctx;
  ASSERT_TRUE((*lc)->run(400, ctx));
  const auto labels = (*lc)->labels();
  EXPECT_EQ((*lc)->values(), std::vector<uint8_t>{6});
  int64_t upper = 0;
  for (int64_t k = 34; k < 64; ++k) upper += labels.at(12, 12, k) == 6;
  EXPECT_GT(upper, 20);
  // The hook sees the running label map and can pause; the run then reports fewer iterations.
  (*lc)->rewind();
  int calls = 0;
  auto paused = (*lc)->run(50, ctx, [&](const segmentation::SnakeStatus& s, const auto& map) {
    const auto around = map();  // the box around both bones, inside the grid
    for (int a = 0; a < 3; ++a) EXPECT_LE(around.first[a] + around.map.geom.dims[a], j.speed.geom.dims[a]);
    EXPECT_GT(std::count_if(around.map.data.begin(), around.map.data.end(), [](uint8_t v) { return v != 0; }), 0);
    return ++calls < 5 && s.iterations < 5;
  });
  ASSERT_TRUE(paused);
  EXPECT_EQ(paused->iterations, 5);
}

TEST(LabelCompetition, TheScansHuThroughTheRegionGrowTheBonesItsFloatMapGrows) {
  // The workstation's speed (the scan's HU through the intensity region's table, on a box of the
  // scan) against the pipeline's (the region's float map of the box, in 16-bit fractions): the same
  // tibia and fibula of the phantom.
  const auto ph = phantom::makeLimbPhantom({});
  auto scan = std::make_shared<const image::ScanVolume>(ph.scan);
  const Index3 d = ph.scan.geom.dims;
  const image::Box box{{4, 4, 0}, {d[0] - 5, d[1] - 5, d[2] - 1}};
  const segmentation::IntensityRegionParams region{650, 2156, 10};
  SnakeParams p;
  for (const auto& b : ph.tibiaBubbles) p.bubbles.push_back({b.center, b.radiusMm, phantom::kTibiaLabel});
  for (const auto& b : ph.fibulaBubbles) p.bubbles.push_back({b.center, b.radiusMm, phantom::kFibulaLabel});
  auto fromMap = segmentation::LabelCompetition::create(*segmentation::intensityRegionIn(ph.scan, box, region), p, box.lo, 6);
  auto fromScan = segmentation::LabelCompetition::create(segmentation::ScanRegion{scan, box, region}, p, box.lo, 6);
  ASSERT_TRUE(fromMap && fromScan);
  TaskContext ctx;
  ASSERT_TRUE((*fromMap)->run(120, ctx) && (*fromScan)->run(120, ctx));
  const auto a = (*fromMap)->labels(), b = (*fromScan)->labels();
  ASSERT_EQ(a.geom.dims, b.geom.dims);
  for (uint8_t label : {phantom::kTibiaLabel, phantom::kFibulaLabel}) {
    const double dice = *pipeline::dice(a, label, b, label);
    std::printf("label %d: Dice(scan's HU, float map) %.5f\n", label, dice);
    EXPECT_GT(dice, 0.999);
  }
  // The labels around the bones are the whole map's, on a smaller box.
  const auto around = (*fromScan)->labelsAround();
  int64_t inAround = 0, inWhole = 0;
  for (uint8_t v : around.map.data) inAround += v != 0;
  for (uint8_t v : b.data) inWhole += v != 0;
  EXPECT_EQ(inAround, inWhole);
  EXPECT_LT(around.map.geom.voxelCount(), b.geom.voxelCount());
  // A box off the scan is refused.
  EXPECT_FALSE(segmentation::LabelCompetition::create(segmentation::ScanRegion{scan, {{0, 0, 0}, {d[0], 1, 1}}, region}, p, {0, 0, 0}, 6));
}

TEST(LabelCompetition, ABubbleOutsideTheImageIsRefused) {
  const Joint j = joint();
  SnakeParams p = twoSeeds();
  p.bubbles[1].center = {12, 12, 99};
  EXPECT_FALSE(segmentation::LabelCompetition::create(j.speed, p, {0, 0, 0}, 6));
  EXPECT_FALSE(segmentation::LabelCompetition::create(j.speed, twoSeeds(), {0, 0, 0}, 0));
}

TEST(LabelCompetition, ABubbleOnNoBoneIsNamedAndGrowsNothing) {
  // Bubble 2 (label 5) in the background beside the bone; bubble 3 (label 7) centred beside it too
  // but reaching into the bone: only bubble 2 is on no bone, and its label ends with no voxel.
  const Joint j = joint();
  SnakeParams p;
  p.bubbles = {{{12, 12, 14}, 3.0, 4}, {{2, 2, 40}, 1.5, 5}, {{19, 12, 50}, 3.0, 7}};
  auto lc = segmentation::LabelCompetition::create(j.speed, p, {0, 0, 0}, 6);
  ASSERT_TRUE(lc) << lc.error().message;
  EXPECT_EQ((*lc)->bubblesOffBone(), std::vector<size_t>{1});
  TaskContext ctx;
  ASSERT_TRUE((*lc)->run(60, ctx));
  const auto labels = (*lc)->labels();
  EXPECT_EQ(std::count(labels.data.begin(), labels.data.end(), uint8_t(5)), 0);
  EXPECT_GT(std::count(labels.data.begin(), labels.data.end(), uint8_t(7)), 100);
  // On a region of the scan (a shifted grid) the same bubble is found; a sphere larger than the grid is read within it.
  Geometry g = j.speed.geom;
  g.dims = {24, 24, 40};
  image::FloatVolume upper(g);
  for (int64_t k = 0; k < 40; ++k)
    for (int64_t y = 0; y < 24; ++y)
      for (int64_t x = 0; x < 24; ++x) upper.at(x, y, k) = j.speed.at(x, y, k + 24);
  p.bubbles.erase(p.bubbles.begin());
  p.bubbles.push_back({{2, 2, 60}, 1e9, 8});
  auto shifted = segmentation::LabelCompetition::create(upper, p, {0, 0, 24}, 6);
  ASSERT_TRUE(shifted) << shifted.error().message;
  EXPECT_EQ((*shifted)->bubblesOffBone(), std::vector<size_t>{0});
}

TEST(SegmentPipeline, TibiaAndFibulaInOneRunKeepTheirLargestComponentEach) {
  // The tibia preset's recipe with the phantom's tibia bubbles (the recipe's label, 6) and fibula
  // bubbles carrying label 7: both bones come out, each named, no voxel shared, each near its truth.
  const auto ph = phantom::makeLimbPhantom({});
  auto recipe = tibiaAndFibulaRecipe(ph);
  ASSERT_TRUE(recipe) << recipe.error().message;
  recipe->stages.insert(recipe->stages.begin(), segmentation::TableRemovalParams{});  // as the phantom's recipe
  recipe->labelTable.labels = {{phantom::kFibulaLabel, "fibula (phantom)", {1, 2, 3}}};
  io::Scan scan = phantom::phantomScan();
  TaskContext ctx;
  auto r = pipeline::runRecipe(*recipe, {}, ctx, &scan);
  ASSERT_TRUE(r) << r.error().message;
  auto overlaps = pipeline::dicePerLabel(r->labels, ph.truth);
  ASSERT_TRUE(overlaps);
  ASSERT_EQ(overlaps->size(), 2u);
  for (const auto& o : *overlaps) {
    std::printf("phantom label %d: Dice %.4f (%lld voxels, truth %lld)\n", o.label, o.dice(),
                static_cast<long long>(o.voxelsA), static_cast<long long>(o.voxelsB));
    EXPECT_GT(o.dice(), 0.85) << int(o.label);  // as each alone with this preset: 0.931 and 0.865
  }
  ASSERT_EQ(r->table.labels.size(), 2u);
  EXPECT_EQ(r->table.labels[0].name, "tibia");
  EXPECT_EQ(r->table.labels[1].name, "fibula (phantom)");
  const auto& per = r->report["voxels_per_label"];
  EXPECT_EQ(per.size(), 2u);
  for (const auto& s : r->report["stages"])
    if (s["stage"] == "components") EXPECT_EQ(s["result"]["voxels_per_label"].size(), 2u);  // both kept
}


TEST(SegmentPipeline, TheCleanUpOnALabelMapIsTheRunsOwn) {
  // The tibia preset's run with both bones' bubbles, and the same run without its clean-up stages
  // followed by cleanUpLabels with them (what the workstation's "Clean up as the preset" runs on
  // the snake's result): the same voxels.
  const auto ph = phantom::makeLimbPhantom({});
  auto recipe = tibiaAndFibulaRecipe(ph);
  ASSERT_TRUE(recipe) << recipe.error().message;
  std::vector<segmentation::Bubble> seeds = recipe->find<SnakeParams>()->bubbles;
  for (auto& b : seeds)
    if (!b.label) b.label = recipe->label.value;
  pipeline::Recipe snakeOnly = *recipe;
  std::vector<pipeline::Stage> cleanup;
  std::erase_if(snakeOnly.stages, [&](const pipeline::Stage& s) {
    if (!pipeline::isCleanup(s)) return false;
    cleanup.push_back(s);
    return true;
  });
  ASSERT_GE(cleanup.size(), 2u);  // solidify and components
  TaskContext ctx;
  io::Scan scan = phantom::phantomScan();
  auto whole = pipeline::runRecipe(*recipe, {}, ctx, &scan);
  ASSERT_TRUE(whole) << whole.error().message;
  io::Scan again = phantom::phantomScan();
  auto grown = pipeline::runRecipe(snakeOnly, {}, ctx, &again);
  ASSERT_TRUE(grown) << grown.error().message;
  image::LabelVolume labels = grown->labels;
  auto figures = pipeline::cleanUpLabels(labels, phantom::phantomScan().volume, cleanup, seeds, ctx);
  ASSERT_TRUE(figures) << figures.error().message;
  EXPECT_EQ(figures->size(), cleanup.size());
  EXPECT_EQ((*figures)[0]["stage"], pipeline::stageId(cleanup[0]));
  EXPECT_NE(labels.data, grown->labels.data);
  EXPECT_EQ(labels.data, whole->labels.data);
  // Only clean-up stages, and on the scan's grid.
  image::LabelVolume before = grown->labels;
  EXPECT_FALSE(pipeline::cleanUpLabels(labels, phantom::phantomScan().volume, {segmentation::IntensityRegionParams{}}, seeds, ctx));
  image::ScanVolume smaller(Geometry{{4, 4, 4}});
  EXPECT_FALSE(pipeline::cleanUpLabels(before, smaller, cleanup, seeds, ctx));
  EXPECT_EQ(before.data, grown->labels.data);
}

// The labels a bubble on bone seeded that the result lacks; a label with any voxel, or seeded only
// by bubbles on no bone (named as such), is not one; bubbles without a label seed the default.
TEST(LabelCompetition, LabelsGrownNothingAreTheSeededOnesTheResultLacks) {
  Geometry g;
  g.dims = {8, 8, 8};
  image::LabelVolume grown(g);
  grown.at(1, 1, 1) = 4;
  const std::vector<segmentation::Bubble> bubbles = {
      {{1, 1, 1}, 2.0, 4}, {{5, 5, 5}, 2.0, 5}, {{6, 6, 6}, 2.0, 5}, {{2, 6, 2}, 2.0, 7}, {{6, 2, 2}, 2.0, 0}};
  EXPECT_EQ(segmentation::labelsGrownNothing(grown, bubbles, {}, 9), (std::vector<uint8_t>{5, 7, 9}));
  EXPECT_EQ(segmentation::labelsGrownNothing(grown, bubbles, {3}, 9), (std::vector<uint8_t>{5, 9}));  // 7: on no bone
  EXPECT_EQ(segmentation::labelsGrownNothing(grown, bubbles, {1}, 4), (std::vector<uint8_t>{5, 7}));  // 5's other bubble
}
