// Solidify: the whole bone from its cortex. A hollow shaft open at one end and cut by the scan at the
// other, a flat bone (two cortical plates joined at a gapped rim), a porous shell, and two bones side
// by side, against their truth; the distance transform it rests on against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "image/DistanceTransform.h"
#include "segmentation/ConnectedComponents.h"
#include "segmentation/HoleFill.h"
#include "segmentation/Solidify.h"

using namespace osteo;

namespace {

image::LabelVolume grid(Index3 dims, Vec3 spacing) {
  Geometry g;
  g.dims = dims;
  g.spacing = spacing;
  return image::LabelVolume(g);
}

double dice(const image::LabelVolume& a, const image::LabelVolume& b, uint8_t label) {
  int64_t both = 0, na = 0, nb = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    na += a.data[i] == label;
    nb += b.data[i] == label;
    both += a.data[i] == label && b.data[i] == label;
  }
  return 2.0 * double(both) / double(na + nb);
}

int64_t count(const image::LabelVolume& l, uint8_t v) { return std::count(l.data.begin(), l.data.end(), v); }

// Two hollow boxes 20 voxels high, of labels 4 (i 5-22) and 5 (i 25-44), two voxels apart, on a
// 50 x 30 x 30 grid of 1 mm.
image::LabelVolume twoHollowBoxes() {
  auto labels = grid({50, 30, 30}, {1, 1, 1});
  auto box = [&](int64_t i0, int64_t i1, uint8_t v) {
    for (int64_t k = 5; k <= 24; ++k)
      for (int64_t j = 5; j <= 24; ++j)
        for (int64_t i = i0; i <= i1; ++i)
          if (k == 5 || k == 24 || j == 5 || j == 24 || i == i0 || i == i1) labels.at(i, j, k) = v;
  };
  box(5, 22, 4);
  box(25, 44, 5);
  return labels;
}

}  // namespace

TEST(DistanceTransform, MatchesBruteForceOnAnAnisotropicGrid) {
  const Index3 n{13, 9, 7};
  const Vec3 h{0.7, 1.3, 2.1};
  std::mt19937 rng(5);
  std::vector<uint8_t> mask(size_t(n[0] * n[1] * n[2]));
  for (auto& m : mask) m = rng() % 17 == 0;
  const auto d = image::squaredDistanceMm(mask, n, h);
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i) {
        double best = INFINITY;
        for (int64_t c = 0; c < n[2]; ++c)
          for (int64_t b = 0; b < n[1]; ++b)
            for (int64_t a = 0; a < n[0]; ++a)
              if (mask[size_t(a + n[0] * (b + n[1] * c))])
                best = std::min(best, std::pow((a - i) * h[0], 2) + std::pow((b - j) * h[1], 2) + std::pow((c - k) * h[2], 2));
        ASSERT_NEAR(d[size_t(i + n[0] * (j + n[1] * k))], best, 1e-3 * (1 + best)) << i << " " << j << " " << k;
      }
  std::vector<uint8_t> none(mask.size(), 0);
  EXPECT_TRUE(std::isinf(image::squaredDistanceMm(none, n, h)[0]));
}

TEST(Solidify, AHollowShaftOpenAtOneEndAndCutByTheScanAtTheOtherBecomesSolid) {
  // A tube along z: outer radius 8 voxels, wall 3; from the scan's first slice (cut there) to slice
  // 40, open at that end; the rest of the scan is soft tissue.
  auto cortex = grid({40, 40, 50}, {0.5, 0.5, 1.0});
  auto truth = cortex;
  for (int64_t k = 0; k <= 40; ++k)
    for (int64_t j = 0; j < 40; ++j)
      for (int64_t i = 0; i < 40; ++i) {
        const double r = std::hypot(double(i) - 20, double(j) - 20);
        if (r <= 8) truth.at(i, j, k) = 6;
        if (r <= 8 && r > 5) cortex.at(i, j, k) = 6;
      }
  EXPECT_LT(dice(cortex, truth, 6), 0.8);
  TaskContext ctx;
  auto solid = cortex;
  auto added = segmentation::solidify(solid, 6, {}, ctx);
  ASSERT_TRUE(added) << added.error().message;
  EXPECT_GT(*added, 0);
  const double d = dice(solid, truth, 6);
  std::printf("hollow shaft: Dice %.3f before, %.3f after solidify\n", dice(cortex, truth, 6), d);
  EXPECT_GE(d, 0.98);
  // Never past the wrap: nothing beyond the outer surface, nothing past the open end.
  for (int64_t k = 0; k < 50; ++k)
    for (int64_t j = 0; j < 40; ++j)
      for (int64_t i = 0; i < 40; ++i)
        if (solid.at(i, j, k) == 6) {
          EXPECT_LE(std::hypot(double(i) - 20, double(j) - 20), 8.0);
          EXPECT_LE(k, 40);
        }
  // Without the slice fill the open end lets the marrow out in 3D: only the cut end's closing helps.
  segmentation::SolidifyParams p;
  p.sliceFill = false;
  auto open = cortex;
  ASSERT_TRUE(segmentation::solidify(open, 6, p, ctx));
  EXPECT_LT(dice(open, truth, 6), d);
}

TEST(Solidify, AFlatBoneWithAGappedRimIsFilledBetweenItsPlates) {
  // Two cortical plates 6 voxels apart joined by a rim, with a 2-voxel gap in the rim (1 mm here).
  auto cortex = grid({60, 50, 30}, {0.5, 0.5, 0.5});
  auto truth = cortex;
  for (int64_t k = 10; k <= 17; ++k)
    for (int64_t j = 10; j <= 40; ++j)
      for (int64_t i = 10; i <= 50; ++i) {
        truth.at(i, j, k) = 3;
        const bool shell = k == 10 || k == 17 || j == 10 || j == 40 || i == 10 || i == 50;
        const bool gap = i == 10 && j >= 20 && j <= 21;
        if (shell && !gap) cortex.at(i, j, k) = 3;
      }
  TaskContext ctx;
  auto solid = cortex;
  ASSERT_TRUE(segmentation::solidify(solid, 3, {}, ctx));
  const double d = dice(solid, truth, 3);
  std::printf("flat bone: Dice %.3f before, %.3f after solidify\n", dice(cortex, truth, 3), d);
  EXPECT_GE(d, 0.97);
  // Without the closing the gap lets the inside out: the 3D fill cannot close it.
  segmentation::SolidifyParams p;
  p.closingMm = 0;
  p.sliceFill = false;
  p.surroundFill = false;
  auto unwrapped = cortex;
  ASSERT_TRUE(segmentation::solidify(unwrapped, 3, p, ctx));
  EXPECT_LT(dice(unwrapped, truth, 3), 0.9);
}

TEST(Solidify, NeverTakesOrTouchesAnotherBone) {
  // Two hollow boxes side by side, two voxels apart, and a voxel of label 5 inside label 4's cavity.
  auto labels = twoHollowBoxes();
  labels.at(14, 14, 14) = 5;
  const int64_t five = count(labels, 5);
  TaskContext ctx;
  segmentation::SolidifyParams p;
  p.closingMm = 3;
  ASSERT_TRUE(segmentation::solidify(labels, 4, p, ctx));
  EXPECT_EQ(count(labels, 5), five);
  EXPECT_EQ(count(labels, 4), 18 * 20 * 20 - 7);  // its inside filled, but for label 5's voxel and a voxel around it
  EXPECT_EQ(labels.at(14, 14, 14), 5);
  EXPECT_EQ(labels.at(13, 14, 14), 0);
  for (int64_t k = 0; k < 30; ++k)
    for (int64_t j = 0; j < 30; ++j)
      for (int64_t i = 23; i < 25; ++i) EXPECT_NE(labels.at(i, j, k), 4) << "bridged at " << i << "," << j << "," << k;
  EXPECT_FALSE(segmentation::solidify(labels, 0, p, ctx));  // the background is no bone
}

TEST(Solidify, ACavityWhoseShellHasAWideGapIsFilledAndAFossaIsNot) {
  // A hollow box (wall one voxel, 1 mm) with a 12 x 12 window in one face: wider than the wrap
  // bridges, as where the snake left an epiphysis's thin cortex open. Beside it, a fossa: a dish 30
  // wide and 10 deep, open to the same side, which must stay open.
  auto labels = grid({80, 40, 40}, {1, 1, 1});
  auto truth = labels;
  for (int64_t k = 5; k <= 34; ++k)
    for (int64_t j = 5; j <= 34; ++j)
      for (int64_t i = 5; i <= 34; ++i) {
        const bool shell = k == 5 || k == 34 || j == 5 || j == 34 || i == 5 || i == 34;
        const bool window = j == 34 && i >= 14 && i <= 25 && k >= 14 && k <= 25;
        truth.at(i, j, k) = 1;
        if (shell && !window) labels.at(i, j, k) = 1;
      }
  for (int64_t k = 5; k <= 34; ++k)
    for (int64_t j = 25; j <= 34; ++j)
      for (int64_t i = 45; i <= 74; ++i)
        if (k == 5 || k == 34 || j == 25 || i == 45 || i == 74) truth.at(i, j, k) = labels.at(i, j, k) = 2;
  TaskContext ctx;
  segmentation::SolidifyParams p;
  p.sliceFill = false;  // the surround fill alone
  auto solid = labels;
  ASSERT_TRUE(segmentation::solidify(solid, 1, p, ctx));
  ASSERT_TRUE(segmentation::solidify(solid, 2, p, ctx));
  const double box = dice(solid, truth, 1), fossa = dice(solid, truth, 2);
  p.surroundFill = false;
  auto wrapped = labels;
  ASSERT_TRUE(segmentation::solidify(wrapped, 1, p, ctx));
  ASSERT_TRUE(segmentation::solidify(wrapped, 2, p, ctx));
  std::printf("box with a 12 mm window: Dice %.3f with the surround fill, %.3f with the wrap alone; fossa %.3f\n", box,
              dice(wrapped, truth, 1), fossa);
  EXPECT_GE(box, 0.9);
  EXPECT_LT(dice(wrapped, truth, 1), 0.5);  // the wrap alone leaves the cavity open through the window
  EXPECT_EQ(count(solid, 2), count(wrapped, 2));  // the fossa: nothing more than the wrap's rounded inner edges
}

TEST(Solidify, TheRimClosesAThinCortexTheLabelLeftOutAndLeavesANeighboursMarrow) {
  // A tube along z, cut by the scan at both ends: cortex 9-12 mm from its axis (800 HU), marrow 60 HU,
  // soft tissue 40 HU. The label holds the cortex except a window 90 degrees wide facing +x (18 mm of arc, each half within the rim's reach), where
  // the scan's cortex is one voxel thin (400 HU), as where the snake left a plateau's side out.
  // Against the window, touching it, an unlabelled neighbour: a tube of radius 4 with a one-voxel
  // cortex (400 HU) around its marrow.
  Geometry g;
  g.dims = {64, 44, 30};
  g.spacing = {1, 1, 1};
  image::ScanVolume scan(g);
  auto labels = grid(g.dims, g.spacing);
  auto truth = labels;
  int64_t neighbour = 0;
  std::vector<uint8_t> isNeighbour(labels.data.size(), 0);
  const double pi = std::acos(-1.0);
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const double r = std::hypot(double(i) - 22, double(j) - 22), angle = std::atan2(double(j) - 22, double(i) - 22);
        const double rb = std::hypot(double(i) - 38, double(j) - 22);
        const bool window = std::abs(angle) < 45 * pi / 180;
        int16_t hu = 40;
        if (r <= 12) {
          truth.at(i, j, k) = 1;
          hu = 60;
          if (r > 9 && !window) {
            hu = 800;
            labels.at(i, j, k) = 1;
          }
          if (r > 11 && window) hu = 400;
        } else if (rb <= 4) {
          hu = rb > 3 ? 400 : 60;
          isNeighbour[size_t(g.offset(i, j, k))] = 1;
          ++neighbour;
        }
        scan.at(i, j, k) = hu;
      }
  TaskContext ctx;
  const segmentation::SolidifyParams p;  // rim 10 mm at 170 HU
  auto without = labels;
  ASSERT_TRUE(segmentation::solidify(without, 1, p, ctx));  // a label map alone: no rim
  auto with = labels;
  ASSERT_TRUE(segmentation::solidify(with, 1, p, ctx, segmentation::brightIn(scan, {0, 0, 0}, p.rimHu)));
  int64_t taken = 0;
  for (size_t o = 0; o < with.data.size(); ++o) taken += isNeighbour[o] && with.data[o] == 1;
  std::printf("tube with a thin-cortex window: Dice %.3f with the rim, %.3f without; %lld of the neighbour's %lld voxels taken\n",
              dice(with, truth, 1), dice(without, truth, 1), (long long)taken, (long long)neighbour);
  EXPECT_LT(dice(without, truth, 1), 0.9);
  EXPECT_GE(dice(with, truth, 1), 0.97);
  EXPECT_LT(taken, neighbour / 10);  // at most where it touches: not its marrow
  // The neighbour's marrow, bounded by its own cortex, stays out whatever the rim reaches.
  for (size_t o = 0; o < with.data.size(); ++o)
    if (isNeighbour[o] && scan.data[o] == 60) ASSERT_EQ(with.data[o], 0) << o;
}

// The wrap's radius: closing_mm, or twice the coarsest spacing where that is more (thick slices),
// with a header's float noise in the spacing read as the spacing it means.
TEST(Solidify, TheWrapSpansTwoOfTheCoarsestVoxels) {
  segmentation::SolidifyParams p;
  EXPECT_EQ(segmentation::wrapRadiusMm(p, {1, 1, 1}), 3.0);
  EXPECT_EQ(segmentation::wrapRadiusMm(p, {1.5, 1.5000001192, 1.5}), 3.0);
  EXPECT_EQ(segmentation::wrapRadiusMm(p, {0.75, 0.75, 2.5}), 5.0);
  p.closingMm = 0;
  EXPECT_EQ(segmentation::wrapRadiusMm(p, {0.75, 0.75, 2.5}), 0.0);
}

// A closing's ball holds the voxels at its radius: two planes 4 voxels apart on a grid of 1.5 mm
// read as 1.5000001 across them are bridged by a 3 mm ball (two voxels each way), as on a grid of
// exactly 1.5 mm.
TEST(Solidify, AClosingBallKeepsItsTipsOnAFloatSpacing) {
  for (const double h : {1.5, 1.5000001192}) {
    const Index3 d{6, 9, 6};
    std::vector<uint8_t> mask(size_t(d[0] * d[1] * d[2]), 0);
    for (int64_t k = 0; k < d[2]; ++k)
      for (int64_t i = 0; i < d[0]; ++i)
        for (int64_t j : {2, 6}) mask[size_t(i + d[0] * (j + d[1] * k))] = 1;
    image::closeMm(mask, d, {1.5, h, 1.5}, 3.0);
    for (int64_t j = 2; j <= 6; ++j) EXPECT_EQ(mask[size_t(2 + d[0] * (j + d[1] * 2))], 1) << h << " " << j;
  }
}

TEST(Solidify, TheLabelsAStageNamesAndNoOther) {
  // Two hollow boxes of labels 4 and 5: the stage with labels [5] fills box 5's inside only, with no
  // labels both; fill_holes and components choose by the same list; a value outside 1..255 is refused.
  auto labels = twoHollowBoxes();
  const image::LabelVolume hollow = labels;
  TaskContext ctx;
  segmentation::SolidifyParams p;
  p.labels = {5};
  auto added = segmentation::solidifyLabels(labels, p, ctx);
  ASSERT_TRUE(added);
  EXPECT_EQ(*added, 18 * 18 * 18);
  EXPECT_EQ(labels.at(14, 14, 14), 0);
  EXPECT_EQ(labels.at(34, 14, 14), 5);
  p.labels = {};
  EXPECT_EQ(*segmentation::solidifyLabels(labels, p, ctx), 16 * 18 * 18);
  EXPECT_EQ(labels.at(14, 14, 14), 4);

  labels = hollow;
  labels.at(1, 1, 1) = 4;  // a speck of each
  labels.at(48, 1, 1) = 5;
  segmentation::ComponentsParams c;
  c.labels = {4};
  EXPECT_EQ(*segmentation::cleanLabels(labels, c, [](uint8_t) { return std::vector<int64_t>{}; }), 1);
  EXPECT_EQ(labels.at(1, 1, 1), 0);
  EXPECT_EQ(labels.at(48, 1, 1), 5);
  segmentation::HoleFillParams h;
  h.labels = {4};
  EXPECT_EQ(*segmentation::fillHoles(labels, h), 16 * 18 * 18);  // each axial slice of box 4's inside, not box 5's
  EXPECT_EQ(labels.at(34, 14, 14), 0);

  p.labels = {0};
  EXPECT_FALSE(segmentation::solidifyLabels(labels, p, ctx));
  c.labels = {256};
  EXPECT_FALSE(segmentation::cleanLabels(labels, c, [](uint8_t) { return std::vector<int64_t>{}; }));
}
