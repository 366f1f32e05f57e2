// The classification presegmentation: strokes of bone and not bone teach a forest to tell the
// phantom's cortex from a contrast-filled vessel as bright as it, which no threshold can.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>

#include "TempDir.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/Presets.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/Classifier.h"
#include "segmentation/IntensityRegion.h"

using namespace osteo;

namespace {

// The limb phantom with an artery of the cortex's brightness (1300 HU) in the muscle along the whole
// leg: a threshold takes it for bone.
phantom::LimbPhantom vesselLimb() {
  phantom::LimbPhantomParams p;
  p.vesselHu = 1300;
  return phantom::makeLimbPhantom(p);
}

// Strokes on a few slices: bone on the tibia's truth, not bone on the vessel and on the muscle
// and marrow beside them (as a user paints a few lines).
image::LabelVolume strokes(const phantom::LimbPhantom& v) {
  image::LabelVolume s(v.scan.geom);
  const Index3 d = s.geom.dims;
  for (int64_t k = 10; k < d[2]; k += 25)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        const int16_t hu = v.scan.at(i, j, k);
        if (v.truth.at(i, j, k) == phantom::kTibiaLabel && hu > 600) s.at(i, j, k) = 1;
        else if (v.vessel.at(i, j, k) || (j % 7 == 0 && !v.truth.at(i, j, k) && hu > -200)) s.at(i, j, k) = 2;
      }
  return s;
}

double fractionPositive(const image::FloatVolume& speed, const image::LabelVolume& where) {
  int64_t n = 0, positive = 0;
  for (size_t o = 0; o < where.data.size(); ++o)
    if (where.data[o]) {
      ++n;
      positive += speed.data[o] > 0;
    }
  return double(positive) / double(n);
}

}  // namespace

TEST(Classifier, TellsCortexFromAVesselAsBright) {
  const phantom::LimbPhantom v = vesselLimb();
  const image::FloatVolume img = image::convertVolume<float>(v.scan);
  image::LabelVolume cortex(img.geom);
  for (size_t o = 0; o < cortex.data.size(); ++o)
    cortex.data[o] = v.truth.data[o] == phantom::kTibiaLabel && v.scan.data[o] > 600;
  // The threshold cannot: the vessel is as bright as bone.
  auto region = segmentation::intensityRegion(img, {650, 2156, 10});
  ASSERT_TRUE(region);
  EXPECT_GT(fractionPositive(*region, v.vessel), 0.9);
  TaskContext ctx;
  segmentation::ClassifyParams p;
  const auto t0 = std::chrono::steady_clock::now();
  auto forest = segmentation::trainForest(img, strokes(v), p, ctx);
  ASSERT_TRUE(forest) << forest.error().message;
  auto speed = segmentation::classify(img, *forest, ctx);
  ASSERT_TRUE(speed) << speed.error().message;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double onVessel = fractionPositive(*speed, v.vessel), onCortex = fractionPositive(*speed, cortex);
  std::printf("classifier: %.1f%% of the vessel and %.1f%% of the cortex called bone (threshold: %.1f%% of the "
              "vessel); %.2f s train + predict on %lld voxels\n",
              100 * onVessel, 100 * onCortex, 100 * fractionPositive(*region, v.vessel), seconds,
              static_cast<long long>(img.geom.voxelCount()));
  EXPECT_LT(onVessel, 0.1);
  EXPECT_GT(onCortex, 0.9);
  for (float s : speed->data) ASSERT_TRUE(s >= -1 && s <= 1);
  // The slice preview is the volume's slice, and the same strokes give the same forest.
  const auto slice = segmentation::classifySlice(img, *forest, 37);
  const int64_t plane = img.geom.dims[0] * img.geom.dims[1];
  for (int64_t q = 0; q < plane; ++q) ASSERT_FLOAT_EQ(slice[size_t(q)], speed->data[size_t(37 * plane + q)]);
  auto again = segmentation::trainForest(img, strokes(v), p, ctx);
  EXPECT_EQ(nlohmann::json(*again), nlohmann::json(*forest));
  // A model survives its JSON: the recipe carries it to a scan without strokes.
  const segmentation::Forest back = nlohmann::json(*forest).get<segmentation::Forest>();
  auto replay = segmentation::classify(img, back, ctx);
  EXPECT_EQ(replay->data, speed->data);
}

// A model replayed on a scan of finer voxels (the same leg at 0.6 x 0.6 x 0.83 mm instead of 0.9 x
// 0.9 x 1.25): its neighbourhoods span the millimetres it learned on, not the voxels, so the widest
// still reaches past a vessel's wall into the muscle around it. A model from before the spacing was
// kept reads as it was and keeps its voxels.
TEST(Classifier, AStoredModelSpansTheSameMillimetresOnAFinerScan) {
  const phantom::LimbPhantom coarse = vesselLimb();
  phantom::LimbPhantomParams fp;
  fp.vesselHu = 1300;
  fp.nx = fp.ny = 192;
  fp.nz = 144;
  fp.pixelMm = 0.6;
  fp.sliceMm = 1.25 * 96 / 144;
  const phantom::LimbPhantom fine = phantom::makeLimbPhantom(fp);
  TaskContext ctx;
  auto forest = segmentation::trainForest(image::convertVolume<float>(coarse.scan), strokes(coarse), {}, ctx);
  ASSERT_TRUE(forest) << forest.error().message;
  const image::FloatVolume img = image::convertVolume<float>(fine.scan);
  image::LabelVolume cortex(img.geom);
  for (size_t o = 0; o < cortex.data.size(); ++o)
    cortex.data[o] = fine.truth.data[o] == phantom::kTibiaLabel && fine.scan.data[o] > 600;
  auto speed = segmentation::classify(img, *forest, ctx);
  ASSERT_TRUE(speed) << speed.error().message;
  segmentation::Forest voxels = *forest;
  voxels.spacingMm = {0, 0, 0};
  auto asVoxels = segmentation::classify(img, voxels, ctx);
  ASSERT_TRUE(asVoxels);
  const double onVessel = fractionPositive(*speed, fine.vessel), onCortex = fractionPositive(*speed, cortex);
  std::printf("model of 0.9 mm voxels on 0.6 mm ones: %.1f%% of the vessel and %.1f%% of the cortex called bone; "
              "with its boxes in voxels %.1f%% and %.1f%%\n",
              100 * onVessel, 100 * onCortex, 100 * fractionPositive(*asVoxels, fine.vessel), 100 * fractionPositive(*asVoxels, cortex));
  EXPECT_LT(onVessel, 0.1);
  EXPECT_GT(onCortex, 0.9);
  // Its JSON keeps the spacing; a model without one (as stored before) reads and classifies as it did.
  const segmentation::Forest back = nlohmann::json(*forest).get<segmentation::Forest>();
  EXPECT_EQ(back.spacingMm, forest->spacingMm);
  const nlohmann::json bare = nlohmann::json(*forest)["trees"];
  const segmentation::Forest old = bare.get<segmentation::Forest>();
  EXPECT_EQ(old.spacingMm, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(segmentation::classify(img, old, ctx)->data, asVoxels->data);
  // Voxels more than four times finer or coarser than it learned on: refused, saying so.
  image::FloatVolume tiny(Geometry{{8, 8, 8}, {0.2, 0.2, 0.2}, {0, 0, 0}});
  auto refused = segmentation::classify(tiny, *forest, ctx);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("train it on this scan"), std::string::npos) << refused.error().message;
}

TEST(Classifier, RefusesStrokesOfOneClassAndBrokenModels) {
  const phantom::LimbPhantom v = vesselLimb();
  const image::FloatVolume img = image::convertVolume<float>(v.scan);
  image::LabelVolume onlyBone(img.geom);
  onlyBone.at(60, 50, 10) = 1;
  TaskContext ctx;
  EXPECT_FALSE(segmentation::trainForest(img, onlyBone, {}, ctx));
  EXPECT_FALSE(segmentation::classify(img, segmentation::Forest{}, ctx));
  for (const char* bad : {R"([[0, 100.0, 0, 0.5]])",             // a child pointing at itself: a walk would not end
                          R"([[0, 100.0, 1, 0.5, -1, 0, 0, 1]])",  // a right child outside the tree
                          R"([[9, 1.0, 1, 0.5, -1, 0, 0, 1, -1, 0, 0, 0]])",  // no such feature
                          R"([[-1, 0, 0, 1.5]])", R"({"trees": 1})",
                          R"({"spacing_mm": [1, 1], "trees": [[-1, 0, 0, 1]]})",     // two axes
                          R"({"spacing_mm": [1, 0, 1], "trees": [[-1, 0, 0, 1]]})",  // a voxel of no size
                          R"({"trees": [[-1, 0, 0, 1]]})"})
    EXPECT_THROW(nlohmann::json::parse(bad).get<segmentation::Forest>(), std::exception) << bad;
}

TEST(Classifier, SegmentWithStrokesReplacesTheThresholdsAndRecordsTheModel) {
  const phantom::LimbPhantom v = vesselLimb();
  test::TempDir dir;
  ASSERT_TRUE(io::writeLabelMap({strokes(v), {}}, dir.file("strokes.nii.gz")));
  auto recipe = pipeline::loadPreset("tibia");
  ASSERT_TRUE(recipe);
  for (auto& s : recipe->stages)
    if (std::holds_alternative<segmentation::IntensityRegionParams>(s)) {
      segmentation::ClassifyParams c;
      c.strokes = dir.file("strokes.nii.gz");
      s = c;
    }
  recipe->find<segmentation::SnakeParams>()->bubbles = v.tibiaBubbles;
  io::Scan scan;
  scan.volume = v.scan;
  TaskContext ctx;
  auto r = pipeline::runRecipe(*recipe, {}, ctx, &scan);
  ASSERT_TRUE(r) << r.error().message;
  nlohmann::json model;
  for (const auto& s : r->report["stages"])
    if (s["stage"] == "classify") model = s["result"]["model"];
  ASSERT_TRUE(model.is_object());
  EXPECT_EQ(model["trees"].size(), 8u);
  EXPECT_EQ(model["spacing_mm"], nlohmann::json(v.scan.geom.spacing));  // what its neighbourhoods' millimetres are
  int64_t inVessel = 0;
  for (size_t o = 0; o < v.vessel.data.size(); ++o) inVessel += v.vessel.data[o] && r->labels.data[o];
  EXPECT_EQ(inVessel, 0);
  const double d = *pipeline::dice(r->labels, phantom::kTibiaLabel, v.truth, phantom::kTibiaLabel);
  std::printf("tibia from strokes: Dice %.3f\n", d);
  EXPECT_GT(d, 0.85);
}
