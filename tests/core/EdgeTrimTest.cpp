// The edge trim: the partial-volume halo a low threshold takes comes off, the bone itself stays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline/SegmentPipeline.h"
#include "segmentation/EdgeTrim.h"

using namespace osteo;

namespace {

Geometry grid(int64_t n) {
  Geometry g;
  g.dims = {n, n, n};
  g.spacing = {1.5, 1.5, 1.5};
  return g;
}

// A ball of 1000 HU cortex, radius 6.3 voxels, in 0 HU soft tissue, each voxel reading the fraction
// of it inside the ball (4 x 4 x 4 samples): the partial volume a scan has at a bone's surface.
image::ScanVolume ballScan() {
  image::ScanVolume s(grid(24));
  for (int64_t k = 0; k < 24; ++k)
    for (int64_t j = 0; j < 24; ++j)
      for (int64_t i = 0; i < 24; ++i) {
        int inside = 0;
        for (int a = 0; a < 64; ++a)
          inside += std::hypot(i + (a % 4 + 0.5) / 4 - 12, j + (a / 4 % 4 + 0.5) / 4 - 12, k + (a / 16 + 0.5) / 4 - 12) < 6.3;
        s.at(i, j, k) = int16_t(1000 * inside / 64);
      }
  return s;
}

// Label `value` where the scan is at or above `hu`.
image::LabelVolume threshold(const image::ScanVolume& s, int hu, uint8_t value = 1) {
  image::LabelVolume l(s.geom);
  for (size_t v = 0; v < l.data.size(); ++v) l.data[v] = s.data[v] >= hu ? value : 0;
  return l;
}

}  // namespace

TEST(EdgeTrim, TakesOffTheHaloALowThresholdTookAndKeepsTheBone) {
  const image::ScanVolume scan = ballScan();
  const image::LabelVolume truth = threshold(scan, 500);  // the voxels mostly in the ball
  image::LabelVolume l = threshold(scan, 1);              // a threshold low enough for the dimmest cortex
  const auto before = l.data;
  TaskContext ctx;
  auto trimmed = segmentation::trimEdges(l, scan, {}, ctx);
  ASSERT_TRUE(trimmed) << trimmed.error().message;
  const double was = *pipeline::dice(threshold(scan, 1), 1, truth, 1), now = *pipeline::dice(l, 1, truth, 1);
  std::printf("ball: Dice %.3f -> %.3f, %lld voxels trimmed\n", was, now, static_cast<long long>(*trimmed));
  EXPECT_GT(*trimmed, 100);
  EXPECT_GT(now, was + 0.05);
  for (size_t v = 0; v < l.data.size(); ++v) {
    EXPECT_TRUE(!l.data[v] || before[v]);                       // only taken off
    if (before[v] && !l.data[v]) EXPECT_LT(scan.data[v], 150);  // below 0.15 of the way from 0 to 1000 HU
    if (truth.data[v]) EXPECT_TRUE(l.data[v]);                   // never the bone
  }
}

TEST(EdgeTrim, KeepsAThinDimPlateAndABoundaryBetweenLabels) {
  image::ScanVolume scan(grid(20));
  image::LabelVolume l(scan.geom);
  for (int64_t k = 2; k < 18; ++k)
    for (int64_t j = 2; j < 18; ++j) {
      scan.at(4, j, k) = 250;  // a plate one voxel thick, dimmed by the partial volume
      l.at(4, j, k) = 1;
      for (int64_t i = 10; i < 16; ++i) {  // two touching bones with a joint's dim seam between them
        scan.at(i, j, k) = i == 12 ? 60 : 900;
        l.at(i, j, k) = i <= 12 ? 2 : 3;
      }
    }
  const auto before = l.data;
  TaskContext ctx;
  auto trimmed = segmentation::trimEdges(l, scan, {}, ctx);
  ASSERT_TRUE(trimmed) << trimmed.error().message;
  for (int64_t k = 2; k < 18; ++k)
    for (int64_t j = 2; j < 18; ++j) {
      EXPECT_EQ(l.at(4, j, k), 1);  // the plate is its own brightest voxel
      // The seam faces the other bone, not the background, but at the bones' sides, where it does:
      // there depth_mm (two layers) of it goes.
      if (j >= 4 && j < 16 && k >= 4 && k < 16) EXPECT_EQ(l.at(12, j, k), 2);
    }
  for (size_t v = 0; v < l.data.size(); ++v)
    if (l.data[v] != before[v]) EXPECT_EQ(scan.data[v], 60);
}

TEST(EdgeTrim, GoesNoDeeperThanItsDepth) {
  // A label reaching 8 voxels into soft tissue beside a bright cube, within the neighbourhood's reach:
  // every voxel of it is below the fraction, and only depth_mm of it (two layers of 1.5 mm) comes off.
  image::ScanVolume scan(grid(24));
  image::LabelVolume l(scan.geom);
  for (int64_t k = 4; k < 20; ++k)
    for (int64_t j = 4; j < 20; ++j)
      for (int64_t i = 4; i < 20; ++i) {
        scan.at(i, j, k) = i < 12 ? 1000 : 0;
        l.at(i, j, k) = 1;
      }
  TaskContext ctx;
  segmentation::EdgeTrimParams p;
  p.reachMm = 15.0;
  auto trimmed = segmentation::trimEdges(l, scan, p, ctx);
  ASSERT_TRUE(trimmed) << trimmed.error().message;
  EXPECT_GT(*trimmed, 0);
  for (int64_t i = 4; i < 18; ++i) EXPECT_EQ(l.at(i, 12, 12), 1) << i;  // the deep voxels stay
  EXPECT_EQ(l.at(19, 12, 12), 0);
  EXPECT_EQ(l.at(18, 12, 12), 0);
}

// A vertebra-like bone at 1.5 mm: cancellous inside (400 HU) under a cortex dimmed to 300 HU, in
// 40 HU soft tissue, with two halo layers a low threshold took: 150 HU (a quarter bone, by the mix
// of 40 and 400) and outside it 100 HU. Against the extremes the halo is above 0.15 of the way and
// stays; against the tissues, the outer voxel in every face is below half bone and goes, one layer
// as depth_mm says; the second label, not listed, is not touched.
TEST(EdgeTrim, AgainstTheTissuesTakesTheVoxelsMostlySoftTissue) {
  image::ScanVolume scan(grid(40));
  image::LabelVolume l(scan.geom);
  std::fill(scan.data.begin(), scan.data.end(), int16_t(40));
  auto box = [&](int64_t i0, uint8_t label) {
    for (int64_t k = 4; k < 36; ++k)
      for (int64_t j = 4; j < 36; ++j)
        for (int64_t i = i0; i < i0 + 16; ++i) {
          const int64_t in = std::min({i - i0, i0 + 15 - i, j - 4, 35 - j, k - 4, 35 - k});  // layers from the face
          scan.at(i, j, k) = int16_t(in == 0 ? 100 : in == 1 ? 150 : in == 2 ? 300 : 400);
          l.at(i, j, k) = label;
        }
  };
  box(2, 1);
  box(22, 2);
  TaskContext ctx;
  segmentation::EdgeTrimParams extremes;
  image::LabelVolume kept = l;
  EXPECT_EQ(*segmentation::trimEdges(kept, scan, extremes, ctx), 0);  // 100 HU is 0.17 of the way from 40 to 400
  segmentation::EdgeTrimParams p;
  p.scale = "tissues";
  p.fraction = 0.5;
  p.depthMm = 1.5;
  p.labels = {1};
  const auto before = l.data;
  auto trimmed = segmentation::trimEdges(l, scan, p, ctx);
  ASSERT_TRUE(trimmed) << trimmed.error().message;
  EXPECT_GT(*trimmed, 0);
  for (size_t v = 0; v < l.data.size(); ++v) {
    if (before[v] == 2) EXPECT_EQ(l.data[v], 2);
    if (before[v] == 1 && !l.data[v]) EXPECT_EQ(scan.data[v], 100);  // only the outer layer
    if (before[v] == 1 && scan.data[v] >= 150) EXPECT_EQ(l.data[v], 1);
  }
  EXPECT_EQ(l.at(2, 20, 20), 0);  // the outer face voxel, towards the background
  EXPECT_EQ(l.at(10, 20, 4), 0);
  EXPECT_EQ(l.at(17, 20, 20), 0);  // the face towards the other bone, across 4 voxels of soft tissue
  // A plate with no inner voxels (thinner than the blur) is not measured: nothing comes off it.
  image::LabelVolume plate(scan.geom);
  for (int64_t k = 4; k < 36; ++k)
    for (int64_t j = 4; j < 36; ++j) plate.at(20, j, k) = 1;
  p.labels = {};
  EXPECT_EQ(*segmentation::trimEdges(plate, scan, p, ctx), 0);
}

TEST(EdgeTrim, RefusesBadParametersAndAnotherGrid) {
  const image::ScanVolume scan = ballScan();
  image::LabelVolume l = threshold(scan, 30);
  const auto before = l.data;
  TaskContext ctx;
  for (auto set : {+[](segmentation::EdgeTrimParams& p) { p.fraction = std::nan(""); },
                   +[](segmentation::EdgeTrimParams& p) { p.fraction = 1.5; },
                   +[](segmentation::EdgeTrimParams& p) { p.reachMm = -1; },
                   +[](segmentation::EdgeTrimParams& p) { p.depthMm = INFINITY; },
                   +[](segmentation::EdgeTrimParams& p) { p.scale = "median"; },
                   +[](segmentation::EdgeTrimParams& p) { p.labels = {0}; },
                   +[](segmentation::EdgeTrimParams& p) { p.labels = {3, 256}; }}) {
    segmentation::EdgeTrimParams p;
    set(p);
    EXPECT_FALSE(segmentation::trimEdges(l, scan, p, ctx));
  }
  image::ScanVolume other(grid(20));
  auto r = segmentation::trimEdges(l, other, {}, ctx);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("grid"), std::string::npos);
  EXPECT_EQ(l.data, before);
  segmentation::EdgeTrimParams off;
  off.depthMm = 0;
  EXPECT_EQ(*segmentation::trimEdges(l, scan, off, ctx), 0);
  // Cancelled (the GUI's job), a wide reach against the tissues stops at once and changes nothing.
  segmentation::EdgeTrimParams wide;
  wide.scale = "tissues";
  wide.reachMm = 50;
  TaskContext cancelled;
  cancelled.cancel();
  auto r2 = segmentation::trimEdges(l, scan, wide, cancelled);
  ASSERT_FALSE(r2);
  EXPECT_EQ(r2.error().kind, ErrorKind::Cancelled);
  EXPECT_EQ(l.data, before);
}
