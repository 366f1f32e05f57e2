// Region competition, hole filling, components and table removal on analytic phantoms.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "base/Memory.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/Recipe.h"
#include "pipeline/SegmentPipeline.h"
#include "pipeline/StageMemory.h"
#include "segmentation/BubbleSuggestions.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/HoleFill.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/RegionCompetition.h"
#include "segmentation/TableRemoval.h"

using namespace osteo;
using segmentation::SnakeParams;

namespace {

// Probability +1 inside a ball of radius r (voxels) around the centre, -1 outside.
image::FloatVolume ballSpeed(int64_t n, double r) {
  Geometry g;
  g.dims = {n, n, n};
  image::FloatVolume v(g);
  const double c = (n - 1) / 2.0;
  for (int64_t k = 0; k < n; ++k)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t i = 0; i < n; ++i) {
        const double d = std::sqrt((i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c));
        v.at(i, j, k) = d < r ? 1.0f : -1.0f;
      }
  return v;
}

image::LabelVolume truthOf(const image::FloatVolume& speed) {
  image::LabelVolume t(speed.geom);
  for (size_t i = 0; i < t.data.size(); ++i) t.data[i] = speed.data[i] > 0;
  return t;
}

SnakeParams centreSeed(int64_t n) {
  SnakeParams p;
  p.bubbles = {{{n / 2, n / 2, n / 2}, 2.0}};
  return p;
}

}  // namespace

TEST(RegionCompetition, GrowsFromABubbleToTheRegion) {
  auto speed = ballSpeed(32, 10);
  const auto truth = truthOf(speed);
  auto rc = segmentation::RegionCompetition::create(speed, centreSeed(32), {0, 0, 0});
  ASSERT_TRUE(rc) << rc.error().message;
  const double before = *pipeline::dice((*rc)->mask(), 1, truth, 1);
  TaskContext ctx;
  auto st = (*rc)->run(80, ctx);
  ASSERT_TRUE(st) << st.error().message;
  EXPECT_EQ(st->iterations, 80);
  const double after = *pipeline::dice((*rc)->mask(), 1, truth, 1);
  EXPECT_LT(before, 0.1);
  EXPECT_GT(after, 0.95);
}

TEST(RegionCompetition, AdvancedExponentsChangeTheForcesButStillSegment) {
  auto speed = ballSpeed(32, 10);
  const auto truth = truthOf(speed);
  for (auto& v : speed.data) v *= 0.6f;  // |P| < 1, so that the exponents matter
  SnakeParams p = centreSeed(32);
  p.propagationExponent = 2;
  p.curvatureExponent = 1;
  auto plain = segmentation::RegionCompetition::create(speed, centreSeed(32), {0, 0, 0});
  auto powered = segmentation::RegionCompetition::create(speed, p, {0, 0, 0});
  ASSERT_TRUE(plain && powered);
  TaskContext ctx;
  ASSERT_TRUE((*plain)->run(30, ctx) && (*powered)->run(30, ctx));
  // The CFL step scales with the largest speed, so the masks may agree: the level sets do not.
  bool differ = false;
  for (int64_t v = 0; v < speed.geom.voxelCount() && !differ; ++v) differ = (*plain)->value(v) != (*powered)->value(v);
  EXPECT_TRUE(differ);
  ASSERT_TRUE((*powered)->run(120, ctx));
  EXPECT_GT(*pipeline::dice((*powered)->mask(), 1, truth, 1), 0.9);
}

TEST(RegionCompetition, ResumesAndRewindsExactly) {
  auto rc = segmentation::RegionCompetition::create(ballSpeed(24, 8), centreSeed(24), {0, 0, 0});
  ASSERT_TRUE(rc);
  const auto initial = (*rc)->mask();
  TaskContext ctx;
  ASSERT_TRUE((*rc)->run(10, ctx));
  const auto after10 = (*rc)->mask();
  auto st = (*rc)->run(15, ctx);
  ASSERT_TRUE(st);
  EXPECT_EQ(st->iterations, 25);
  EXPECT_GT(std::count(after10.data.begin(), after10.data.end(), 1), std::count(initial.data.begin(), initial.data.end(), 1));
  (*rc)->rewind();
  EXPECT_EQ((*rc)->status().iterations, 0);
  EXPECT_EQ((*rc)->mask().data, initial.data);
  ASSERT_TRUE((*rc)->run(10, ctx));
  EXPECT_EQ((*rc)->mask().data, after10.data);  // deterministic from the bubbles
}

TEST(RegionCompetition, AHookSeesEveryIterationAndPausesWithTheStateKept) {
  auto rc = segmentation::RegionCompetition::create(ballSpeed(24, 8), centreSeed(24), {0, 0, 0});
  ASSERT_TRUE(rc);
  TaskContext ctx;
  std::vector<int> seen;
  image::LabelVolume atPause;
  auto st = (*rc)->run(100, ctx, [&](int it, double) {
    seen.push_back(it);
    if (it == 7) atPause = (*rc)->mask();
    return it < 7;
  });
  ASSERT_TRUE(st);
  EXPECT_EQ(st->iterations, 7);
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ((*rc)->mask().data, atPause.data);
  ASSERT_TRUE((*rc)->run(3, ctx));
  EXPECT_EQ((*rc)->status().iterations, 10);
}

TEST(RegionCompetition, StopsOnConvergence) {
  SnakeParams p = centreSeed(24);
  p.convergence = 0.5;  // fewer than one voxel in two iterations
  auto rc = segmentation::RegionCompetition::create(ballSpeed(24, 6), p, {0, 0, 0});
  ASSERT_TRUE(rc);
  TaskContext ctx;
  auto st = (*rc)->run(2000, ctx);
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->converged);
  EXPECT_LT(st->iterations, 2000);
}

TEST(RegionCompetition, CancelIsHonouredQuickly) {
  auto rc = segmentation::RegionCompetition::create(ballSpeed(64, 25), centreSeed(64), {0, 0, 0});
  ASSERT_TRUE(rc);
  TaskContext ctx;
  ctx.cancel();
  const auto t0 = std::chrono::steady_clock::now();
  auto st = (*rc)->run(5000, ctx);
  ASSERT_FALSE(st);
  EXPECT_EQ(st.error().kind, ErrorKind::Cancelled);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(RegionCompetition, KeepsTheLevelSetInBlocksAroundTheContourOnly) {
  // A ball of radius 40 voxels grown from a small bubble: the level set holds the blocks the band
  // passes through, not a float per voxel (the ball's inside and the outside are constant blocks).
  auto speed = ballSpeed(128, 40);
  const auto truth = truthOf(speed);
  const double full = double(speed.geom.voxelCount()) * sizeof(float);
  auto rc = segmentation::RegionCompetition::create(speed, centreSeed(128), {0, 0, 0});
  ASSERT_TRUE(rc);
  TaskContext ctx;
  ASSERT_TRUE((*rc)->run(400, ctx));
  EXPECT_GT(*pipeline::dice((*rc)->mask(), 1, truth, 1), 0.97);
  std::printf("level set %.2f MB in blocks, a float volume %.2f MB\n", double((*rc)->levelSetBytes()) / 1048576, full / 1048576);
  EXPECT_LT(double((*rc)->levelSetBytes()), 0.35 * full);
  SnakeParams itk = centreSeed(128);
  itk.solver = segmentation::LevelSetSolver::SparseField;
  EXPECT_EQ(double((*segmentation::RegionCompetition::create(speed, itk, {0, 0, 0}))->levelSetBytes()),
            double((128 + 2 * segmentation::RegionCompetition::kPad) * (128 + 2 * segmentation::RegionCompetition::kPad) *
                   (128 + 2 * segmentation::RegionCompetition::kPad)) * sizeof(float));
}

TEST(Memory, AVolumeChangesTypeWithoutBothCopiesResident) {
  // 64 M floats (256 MB) into int16 (128 MB): handed back page by page, the peak stays near the
  // float volume's (both whole would be 384 MB).
  std::vector<float> big(size_t(64) << 20);
  for (size_t i = 0; i < big.size(); ++i) big[i] = float(i % 1000) - 500.0f;
  const int64_t before = currentResidentBytes();
  std::ofstream("/proc/self/clear_refs") << "5";  // restarts the high-water mark from here
  const auto small = convertReleasing<int16_t>(std::move(big), [](float v) { return int16_t(v); });
  const double rise = double(peakResidentBytes() - before) / 1048576;
  std::printf("peak above the float volume while converting: %.0f MB\n", rise);
  EXPECT_TRUE(big.empty());
  ASSERT_EQ(small.size(), size_t(64) << 20);
  EXPECT_EQ(small[12345], int16_t(float(12345 % 1000) - 500.0f));
  EXPECT_LT(rise, 64);  // without handing pages back: 128
}

TEST(RegionCompetition, BubbleOutsideTheImageIsRefused) {
  SnakeParams p;
  p.bubbles = {{{40, 3, 3}, 2.0}};
  auto rc = segmentation::RegionCompetition::create(ballSpeed(16, 4), p, {0, 0, 0});
  ASSERT_FALSE(rc);
  EXPECT_NE(rc.error().message.find("outside"), std::string::npos);
  EXPECT_FALSE(segmentation::RegionCompetition::create(ballSpeed(16, 4), SnakeParams{}, {0, 0, 0}));
}

TEST(HoleFill, FillsEnclosedBackgroundPerAxialSlice) {
  Geometry g;
  g.dims = {12, 12, 3};
  image::LabelVolume m(g);
  for (int64_t k = 0; k < 3; ++k)
    for (int64_t j = 2; j <= 9; ++j)
      for (int64_t i = 2; i <= 9; ++i)
        if (i == 2 || i == 9 || j == 2 || j == 9) m.at(i, j, k) = 1;  // a square ring: cortex around marrow
  m.at(2, 5, 2) = 0;  // the ring is open in the last slice
  const int64_t filled = segmentation::fillHolesAxial(m, 1);
  EXPECT_EQ(filled, 2 * 36);
  EXPECT_EQ(m.at(5, 5, 0), 1);
  EXPECT_EQ(m.at(5, 5, 2), 0);
}

namespace {

// Label 1 in three pieces: a 64-voxel cube at the origin, 2 voxels at (8, 8, 7-8), 1 at (6, 0, 0).
image::LabelVolume threePieces() {
  Geometry g;
  g.dims = {10, 10, 10};
  image::LabelVolume m(g);
  for (int64_t k = 0; k < 4; ++k)
    for (int64_t j = 0; j < 4; ++j)
      for (int64_t i = 0; i < 4; ++i) m.at(i, j, k) = 1;
  m.at(8, 8, 8) = m.at(8, 8, 7) = 1;
  m.at(6, 0, 0) = 1;
  return m;
}

}  // namespace

TEST(Components, KeepsTheLargestOrDropsSmallIslands) {
  auto m = threePieces();
  auto c = segmentation::labelComponents(m, 1);
  EXPECT_EQ(c.sizes, (std::vector<int64_t>{64, 2, 1}));
  auto islands = m;
  segmentation::ComponentsParams p;
  p.keepLargest = false;
  p.minVoxels = 2;
  EXPECT_EQ(segmentation::cleanComponents(islands, 1, p), 1);
  p.keepLargest = true;
  EXPECT_EQ(segmentation::cleanComponents(m, 1, p), 3);
  EXPECT_EQ(std::count(m.data.begin(), m.data.end(), 1), 64);
}

TEST(Components, KeepsTheSeededPiecesOfABoneTheScanCutInTwo) {
  auto m = threePieces();  // the cube and the 2 voxels seeded; the single voxel a leak nobody seeded
  const Geometry& g = m.geom;
  const std::vector<int64_t> seeds{g.offset(1, 1, 1), g.offset(8, 8, 8), g.offset(9, 9, 9)};  // the last on background
  segmentation::ComponentsParams p;
  auto kept = m;
  EXPECT_EQ(segmentation::cleanComponents(kept, 1, p, seeds), 1);
  EXPECT_EQ(kept.at(8, 8, 7), 1);
  EXPECT_EQ(kept.at(6, 0, 0), 0);
  p.keepSeeded = false;  // as version 1 did: the largest only
  EXPECT_EQ(segmentation::cleanComponents(m, 1, p, seeds), 3);
}

TEST(Components, AVersionOneStageReplaysAsItRan) {
  auto stage = [](int version) {
    return pipeline::stageFromJson({{"stage", "components"}, {"version", version}, {"params", {{"keep_largest", true}}}});
  };
  auto v1 = stage(1), v2 = stage(2);
  ASSERT_TRUE(v1);
  ASSERT_TRUE(v2);
  EXPECT_FALSE(std::get<segmentation::ComponentsParams>(*v1).keepSeeded);
  EXPECT_TRUE(std::get<segmentation::ComponentsParams>(*v2).keepSeeded);
}

TEST(Solidify, EarlierVersionsReplayAsTheyRan) {
  auto stage = [](int version) {
    return pipeline::stageFromJson({{"stage", "solidify"}, {"version", version}, {"params", {{"closing_mm", 3.0}}}});
  };
  auto v1 = stage(1), v2 = stage(2), v3 = stage(3);
  ASSERT_TRUE(v1);
  ASSERT_TRUE(v2);
  ASSERT_TRUE(v3);
  EXPECT_FALSE(std::get<segmentation::SolidifyParams>(*v1).surroundFill);
  EXPECT_EQ(std::get<segmentation::SolidifyParams>(*v1).rimMm, 0);
  EXPECT_TRUE(std::get<segmentation::SolidifyParams>(*v2).surroundFill);
  EXPECT_EQ(std::get<segmentation::SolidifyParams>(*v2).rimMm, 0);  // version 2 had no rim
  EXPECT_EQ(std::get<segmentation::SolidifyParams>(*v3).rimMm, 10);
}

TEST(TableRemoval, RemovesThePhantomTableAndKeepsTheLeg) {
  phantom::LimbPhantomParams pp;
  pp.nz = 16;
  auto ph = phantom::makeLimbPhantom(pp);
  auto scan = ph.scan;
  const int64_t removed = segmentation::removeTable(scan, segmentation::TableRemovalParams{});
  EXPECT_GT(removed, 0);
  // The table plank lies at rows 101-103 under the leg; the leg's centre stays.
  for (int64_t k = 0; k < pp.nz; ++k) {
    EXPECT_GT(ph.scan.at(60, 102, k), 0) << k;
    EXPECT_EQ(scan.at(60, 102, k), -1024) << k;
    EXPECT_EQ(scan.at(60, 50, k), ph.scan.at(60, 50, k));
  }
  for (size_t i = 0; i < scan.data.size(); ++i)
    if (ph.truth.data[i]) ASSERT_EQ(scan.data[i], ph.scan.data[i]);  // no bone lost
}

TEST(Dice, EveryLabelOfEitherMapInOnePass) {
  Geometry g;
  g.dims = {10, 10, 10};
  image::LabelVolume a(g), b(g);
  for (int64_t i = 0; i < 100; ++i) a.data[size_t(i)] = 3;
  for (int64_t i = 50; i < 150; ++i) b.data[size_t(i)] = 3;
  for (int64_t i = 500; i < 520; ++i) b.data[size_t(i)] = 9;  // only in b
  auto all = pipeline::dicePerLabel(a, b);
  ASSERT_TRUE(all) << all.error().message;
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].label, 3);
  EXPECT_DOUBLE_EQ((*all)[0].dice(), 0.5);
  EXPECT_EQ((*all)[1].label, 9);
  EXPECT_EQ((*all)[1].voxelsA, 0);
  EXPECT_DOUBLE_EQ((*all)[1].dice(), 0.0);
  EXPECT_DOUBLE_EQ((*all)[0].dice(), *pipeline::dice(a, 3, b, 3));
  g.dims = {10, 10, 9};
  EXPECT_FALSE(pipeline::dicePerLabel(a, image::LabelVolume(g)));
}

TEST(BubbleSuggestions, OneBubbleInEachBoneOfThePhantomAndNoneInTheTable) {
  const auto ph = phantom::makeLimbPhantom({});
  auto p = segmentation::intensityRegion(image::convertVolume<float>(ph.scan), segmentation::IntensityRegionParams{});
  ASSERT_TRUE(p);
  TaskContext ctx;
  const auto found = segmentation::suggestBubbles(*p, {0, 0, 0}, p->geom.dims, {}, {}, ctx);
  ASSERT_TRUE(found) << found.error().message;
  const auto& bubbles = *found;
  ASSERT_GE(bubbles.size(), 2u);
  // Largest first: the tibia, then the fibula, numbered so; each seed inside its bone.
  EXPECT_EQ(ph.truth.at(bubbles[0].center[0], bubbles[0].center[1], bubbles[0].center[2]), phantom::kTibiaLabel);
  EXPECT_EQ(ph.truth.at(bubbles[1].center[0], bubbles[1].center[1], bubbles[1].center[2]), phantom::kFibulaLabel);
  for (size_t i = 0; i < bubbles.size(); ++i) {
    EXPECT_EQ(bubbles[i].label, i + 1);
    EXPECT_GT(bubbles[i].radiusMm, 0);
    EXPECT_LE(bubbles[i].radiusMm, 5.0);
  }
  // The bone the crosshair is on (the fibula, or a voxel of its marrow) comes first, to take the active
  // label; off the bones, the largest does.
  for (const Index3& on : {bubbles[1].center, ph.fibulaBubbles[0].center}) {
    const auto focused = segmentation::suggestBubbles(*p, {0, 0, 0}, p->geom.dims, {}, {}, ctx, on);
    ASSERT_TRUE(focused);
    ASSERT_EQ(focused->size(), bubbles.size());
    EXPECT_EQ(ph.truth.at((*focused)[0].center[0], (*focused)[0].center[1], (*focused)[0].center[2]), phantom::kFibulaLabel);
    EXPECT_EQ((*focused)[0].label, 1);
    EXPECT_EQ(ph.truth.at((*focused)[1].center[0], (*focused)[1].center[1], (*focused)[1].center[2]), phantom::kTibiaLabel);
  }
  const auto off = segmentation::suggestBubbles(*p, {0, 0, 0}, p->geom.dims, {}, {}, ctx, Index3{0, 0, 0});
  ASSERT_TRUE(off);
  EXPECT_EQ(*off, bubbles);
  // A shift moves them onto the scan's indices (an ROI's corner); a larger bound leaves only the tibia.
  segmentation::SuggestBubblesParams one;
  one.maxBubbles = 1;
  const auto shifted = segmentation::suggestBubbles(*p, {10, 20, 30}, {p->geom.dims[0] + 10, p->geom.dims[1] + 20, p->geom.dims[2] + 30}, one, {}, ctx);
  ASSERT_TRUE(shifted);
  ASSERT_EQ(shifted->size(), 1u);
  EXPECT_EQ((*shifted)[0].center[2], bubbles[0].center[2] + 30);
}

namespace {

// A bone probability map of 1 mm voxels: +1 inside `inside`, -1 elsewhere.
template <class Inside>
image::FloatVolume mapOf(const Index3& dims, Inside inside) {
  image::FloatVolume p(Geometry{dims, {1, 1, 1}});
  for (int64_t k = 0; k < dims[2]; ++k)
    for (int64_t j = 0; j < dims[1]; ++j)
      for (int64_t i = 0; i < dims[0]; ++i) p.data[size_t(i + dims[0] * (j + dims[1] * k))] = inside(i, j, k) ? 1.f : -1.f;
  return p;
}

bool inBall(int64_t i, int64_t j, int64_t k, double ci, double cj, double ck, double r) {
  return (i - ci) * (i - ci) + (j - cj) * (j - cj) + (k - ck) * (k - ck) <= r * r;
}

}  // namespace

TEST(BubbleSuggestions, TwoBonesJoinedAtANarrowNeckGetABubbleEachAndABumpNone) {
  // Two balls of radius 10 mm, 24 mm apart, joined by a rod of radius 2 (a joint the threshold
  // bridges); the second carries a bump (a ball of radius 6 whose middle is on its surface).
  const auto joined = mapOf({64, 32, 32}, [](int64_t i, int64_t j, int64_t k) {
    const bool rod = i >= 20 && i <= 44 && (j - 16) * (j - 16) + (k - 16) * (k - 16) <= 4;
    return inBall(i, j, k, 20, 16, 16, 10) || inBall(i, j, k, 44, 16, 16, 10) || inBall(i, j, k, 44, 16, 6, 6) || rod;
  });
  TaskContext ctx;
  auto two = segmentation::suggestBubbles(joined, {0, 0, 0}, joined.geom.dims, {}, {}, ctx);
  ASSERT_TRUE(two) << two.error().message;
  ASSERT_EQ(two->size(), 2u);
  EXPECT_GT((*two)[0].center[0], 32);  // the larger (with its bump) first
  EXPECT_LT((*two)[1].center[0], 32);
  // The same two in a grid five times as wide, far from its faces: the work is done on a box round
  // the bright voxels, with the same bubbles.
  image::FloatVolume wide(Geometry{{160, 96, 96}, {1, 1, 1}});
  std::fill(wide.data.begin(), wide.data.end(), -1.f);
  for (int64_t k = 0; k < 32; ++k)
    for (int64_t j = 0; j < 32; ++j)
      for (int64_t i = 0; i < 64; ++i) wide.at(i + 40, j + 30, k + 30) = joined.at(i, j, k);
  auto far = segmentation::suggestBubbles(wide, {0, 0, 0}, wide.geom.dims, {}, {}, ctx);
  ASSERT_TRUE(far);
  ASSERT_EQ(far->size(), two->size());
  for (size_t b = 0; b < far->size(); ++b) {
    EXPECT_EQ((*far)[b].center, (Index3{(*two)[b].center[0] + 40, (*two)[b].center[1] + 30, (*two)[b].center[2] + 30}));
    EXPECT_EQ((*far)[b].radiusMm, (*two)[b].radiusMm);
  }
  // Version 1, one per bright component: one.
  segmentation::SuggestBubblesParams v1;
  v1.upgradeFrom(1);
  auto one = segmentation::suggestBubbles(joined, {0, 0, 0}, joined.geom.dims, v1, {}, ctx);
  ASSERT_TRUE(one);
  EXPECT_EQ(one->size(), 1u);
  // A bone that holds a bubble gets none: the other one only (indices of the scan, the map shifted).
  const std::vector<segmentation::Bubble> placed{{{5 + 44, 16, 16}, 3, 4}};
  auto rest = segmentation::suggestBubbles(joined, {5, 0, 0}, {69, 32, 32}, {}, placed, ctx);
  ASSERT_TRUE(rest);
  ASSERT_EQ(rest->size(), 1u);
  EXPECT_LT((*rest)[0].center[0], 5 + 32);
  // A hollow bone (a shell 3 mm thick round marrow 10 mm deep) is one: the marrow is filled first.
  const auto hollow = mapOf({40, 40, 40}, [](int64_t i, int64_t j, int64_t k) {
    return inBall(i, j, k, 20, 20, 20, 16) && !inBall(i, j, k, 20, 20, 20, 13);
  });
  auto shell = segmentation::suggestBubbles(hollow, {0, 0, 0}, hollow.geom.dims, {}, {}, ctx);
  ASSERT_TRUE(shell);
  EXPECT_EQ(shell->size(), 1u);
  // The same two in an ROI drawn tight round them (1 mm of margin): the soft tissue the ROI cuts is
  // no pocket, though no deeper than marrow (the ROI's faces inside the scan are open).
  const auto tight = mapOf({47, 23, 23}, [](int64_t i, int64_t j, int64_t k) {
    const bool rod = i >= 11 && i <= 35 && (j - 11) * (j - 11) + (k - 11) * (k - 11) <= 4;
    return inBall(i, j, k, 11, 11, 11, 10) || inBall(i, j, k, 35, 11, 11, 10) || rod;
  });
  auto inRoi = segmentation::suggestBubbles(tight, {20, 20, 20}, {100, 100, 100}, {}, {}, ctx);
  ASSERT_TRUE(inRoi);
  EXPECT_EQ(inRoi->size(), 2u);
  segmentation::SuggestBubblesParams bad;
  bad.neckRatio = std::nan("");
  EXPECT_FALSE(segmentation::suggestBubbles(joined, {0, 0, 0}, joined.geom.dims, bad, {}, ctx));
}

TEST(BubbleSuggestions, NotOnASpeckInTheMarrow) {
  // A shaft (a capped tube, cortex 4 mm, its marrow filled as a pocket) with a bright speck on its axis
  // (a ball of radius 3, deeper than the cortex) joined to the cortex by a strand one voxel thin.
  const auto shaft = mapOf({40, 40, 70}, [](int64_t i, int64_t j, int64_t k) {
    const int64_t r2 = (i - 20) * (i - 20) + (j - 20) * (j - 20);
    const bool tube = k >= 5 && k <= 65 && r2 <= 144 && (r2 >= 64 || k <= 8 || k >= 62);
    const bool strand = i == 20 && k == 35 && j >= 20 && j <= 28;
    return tube || strand || inBall(i, j, k, 20, 20, 35, 3);
  });
  auto onSpeck = [](const segmentation::Bubble& b) { return inBall(b.center[0], b.center[1], b.center[2], 20, 20, 35, 3); };
  TaskContext ctx;
  auto found = segmentation::suggestBubbles(shaft, {0, 0, 0}, shaft.geom.dims, {}, {}, ctx);
  ASSERT_TRUE(found) << found.error().message;
  ASSERT_EQ(found->size(), 1u);
  EXPECT_FALSE(onSpeck(found->front()));
  // Version 2 put it on the speck, the deepest bright voxel.
  segmentation::SuggestBubblesParams v2;
  v2.upgradeFrom(2);
  EXPECT_EQ(v2.pieceRatio, 0);
  auto old = segmentation::suggestBubbles(shaft, {0, 0, 0}, shaft.geom.dims, v2, {}, ctx);
  ASSERT_TRUE(old);
  ASSERT_EQ(old->size(), 1u);
  EXPECT_TRUE(onSpeck(old->front()));
  segmentation::SuggestBubblesParams bad;
  bad.pieceRatio = 2;
  EXPECT_FALSE(segmentation::suggestBubbles(shaft, {0, 0, 0}, shaft.geom.dims, bad, {}, ctx));
}

TEST(BubbleSuggestions, EachBoneTakesALabelNoBubbleHas) {
  // Bubbles of bones 1, 1, 2, 3 (the suggestion's numbering).
  const std::vector<segmentation::Bubble> numbered{{{0, 0, 0}, 5, 1}, {{9, 0, 0}, 5, 1}, {{0, 9, 0}, 5, 2}, {{0, 0, 9}, 5, 3}};
  // Bubbles placed with these labels, and a label table naming these values.
  auto placed = [](std::vector<uint8_t> labels) {
    std::vector<segmentation::Bubble> out;
    for (uint8_t l : labels) out.push_back({{0, 0, 0}, 5, l});
    return out;
  };
  auto table = [](std::vector<uint8_t> values) {
    segmentation::LabelTable t;
    for (uint8_t v : values) t.labels.push_back({v, "label " + std::to_string(v)});
    return t;
  };
  // The preferred label is free: the first bone's, then the values above all in use or named.
  auto found = numbered;
  segmentation::labelSuggestions(found, 6, placed({7}), table({4, 5, 6, 7}), true);
  ASSERT_EQ(found.size(), 4u);
  EXPECT_EQ(found[0].label, 6);
  EXPECT_EQ(found[1].label, 6);
  EXPECT_EQ(found[2].label, 8);
  EXPECT_EQ(found[3].label, 9);
  // A bubble has it already: new values only.
  auto again = numbered;
  segmentation::labelSuggestions(again, 6, placed({6, 20}), table({6}), true);
  EXPECT_EQ(again[0].label, 21);
  EXPECT_EQ(again[2].label, 22);
  // A placed bubble without a label grows the preferred one: taken too.
  auto unlabelled = numbered;
  segmentation::labelSuggestions(unlabelled, 6, placed({0}), {}, true);
  EXPECT_EQ(unlabelled[0].label, 7);
  // Past 255: the bones left without a value lose their bubbles.
  auto full = numbered;
  segmentation::labelSuggestions(full, 6, placed({6, 254}), {}, true);
  ASSERT_EQ(full.size(), 2u);
  EXPECT_EQ(full[0].label, 255);
  EXPECT_EQ(full[1].label, 255);
  // One label for all.
  auto same = numbered;
  segmentation::labelSuggestions(same, 6, placed({6}), {}, false);
  ASSERT_EQ(same.size(), 4u);
  for (const auto& b : same) EXPECT_EQ(b.label, 6);
}

TEST(StageMemory, AWholeScanThatCannotFitStopsBeforeTheSnakeStarts) {
  // The whole vhf-knee volume with four competing bones: `segment` with our narrow band peaks at
  // 390 MB, 40 MB of it the process itself (tests/bench/README.md); with ITK's sparse field 9,572 MB.
  const int64_t voxels = 512LL * 512 * 350;
  segmentation::SnakeParams snake;
  for (uint8_t label : {6, 7, 16, 17}) snake.bubbles.push_back({{256, 256, 100}, 5, label});
  const pipeline::Stage stage = snake;
  auto estimateMb = [&](const pipeline::Stage& s) { return double(pipeline::stageMemoryEstimate(s, voxels)) / (1024.0 * 1024.0); };
  EXPECT_NEAR(estimateMb(stage), 390 - 40, 0.1 * 350);
  segmentation::SnakeParams itk = snake;
  itk.solver = segmentation::LevelSetSolver::SparseField;
  EXPECT_NEAR(estimateMb(itk), 9572, 0.1 * 9572);
  EXPECT_TRUE(pipeline::checkStageMemory(stage, voxels, int64_t(24) << 30));
  EXPECT_TRUE(pipeline::checkStageMemory(stage, voxels, 0));  // unknown: not checked
  auto refused = pipeline::checkStageMemory(stage, voxels, int64_t(256) << 20);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("region_competition needs about"), std::string::npos) << refused.error().message;
  EXPECT_NE(refused.error().message.find("crop to a ROI"), std::string::npos);
  EXPECT_EQ(pipeline::stageMemoryEstimate(pipeline::Stage{surface::SurfaceParams{}}, voxels), 0);  // bounded by element caps
}
