// The cortex reach: a contrast-filled vessel that touches a bone is taken away where no cortex is
// near, so the bone's front stops at the bone; the bone itself, shell and cancellous core, is left.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "VeinPhantom.h"
#include "image/CortexReach.h"
#include "image/SliceWise.h"
#include "pipeline/FilterChain.h"
#include "pipeline/SegmentPipeline.h"

using namespace osteo;
using namespace osteo::test;

namespace {

// Whether a voxel at least cortexHu lies within reachMm of (i, j, k): every voxel of the box around it.
bool cortexNear(const image::FloatVolume& v, int64_t i, int64_t j, int64_t k, const image::CortexReachParams& p) {
  const auto& g = v.geom;
  const int64_t r = int64_t(std::ceil(p.reachMm / g.spacing[0]));
  for (int64_t c = std::max<int64_t>(0, k - r); c <= std::min(g.dims[2] - 1, k + r); ++c)
    for (int64_t b = std::max<int64_t>(0, j - r); b <= std::min(g.dims[1] - 1, j + r); ++b)
      for (int64_t a = std::max<int64_t>(0, i - r); a <= std::min(g.dims[0] - 1, i + r); ++a)
        if (v.at(a, b, c) >= p.cortexHu &&
            std::hypot((a - i) * g.spacing[0], (b - j) * g.spacing[1], (c - k) * g.spacing[2]) <= p.reachMm)
          return true;
  return false;
}

}  // namespace

TEST(CortexReach, TakesTheVeinAwayWhereNoCortexIsNearAndLeavesTheBone) {
  const image::FloatVolume in = boneAndVein();
  const image::CortexReachParams p;
  TaskContext ctx;
  auto out = image::dropFarFromCortex(in, p, ctx);
  ASSERT_TRUE(out) << out.error().message;
  int64_t bodyChanged = 0, vein = 0, veinTaken = 0, wrong = 0;
  for (int64_t k = 0; k < kVeinNz; ++k)
    for (int64_t j = 0; j < kVeinNy; ++j)
      for (int64_t i = 0; i < kVeinNx; ++i) {
        const float a = in.at(i, j, k), b = out->at(i, j, k);
        if (inBody(i, j, k)) bodyChanged += a != b;
        if (inVein(i, j, k)) {
          ++vein;
          veinTaken += b == image::kOffCortexHu;
        }
        // Slab by slab as the whole volume at once: exactly the bone-bright voxels with no cortex in reach.
        const bool taken = a >= p.boneHu && !cortexNear(in, i, j, k, p);
        wrong += taken ? b != image::kOffCortexHu : b != a;
      }
  std::printf("cortex reach: %lld of the vein's %lld voxels taken, %lld of the bone's changed\n",
              static_cast<long long>(veinTaken), static_cast<long long>(vein), static_cast<long long>(bodyChanged));
  EXPECT_EQ(bodyChanged, 0);  // its core lies 4.5-9 mm inside the shell
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(veinTaken, vein * 7 / 10);  // all but the 12 mm beside the body
  // The vein beside the body, within reach of its shell, is kept: the bone's own surroundings are not judged here.
  EXPECT_EQ(out->at(kVeinI, kVeinJ, kBodyHi), 220.f);

  // Slice by slice in the axial plane the reach is measured in the slice: the vein's slices beyond
  // the body have no cortex at all.
  image::CortexReachParams axial;
  axial.plane = image::Plane::Axial;
  auto slices = image::dropFarFromCortex(in, axial, ctx);
  ASSERT_TRUE(slices);
  EXPECT_EQ(slices->at(kVeinI, kVeinJ, kBodyHi + 2), image::kOffCortexHu);
  EXPECT_EQ(slices->at(kVeinI, kVeinJ, kBodyHi - 2), 220.f);
  EXPECT_EQ(slices->at(10, 10, 10), 250.f);

  image::CortexReachParams bad;
  bad.reachMm = std::nan("");
  EXPECT_FALSE(image::dropFarFromCortex(in, bad, ctx));
  bad = {};
  bad.boneHu = 500;  // brighter than the cortex
  EXPECT_FALSE(image::dropFarFromCortex(in, bad, ctx));
}

TEST(CortexReach, ThePreviewOfASliceIsTheFilteredVolumesSlice) {
  // An axial slice 9 mm past the body: the vein there is within reach of the shell six slices down,
  // farther than the few slices a preview reads for the other filters.
  const io::Scan scan = veinScan();
  const pipeline::FilterChain chain{image::CortexReachParams{}};
  TaskContext ctx;
  auto full = pipeline::applyChain(image::convertVolume<float>(scan.volume), chain, ctx);
  ASSERT_TRUE(full);
  const int64_t k = kBodyHi + 6;
  auto slice = pipeline::previewSlice(scan.volume, chain, 2, k, ctx);
  ASSERT_TRUE(slice);
  EXPECT_EQ(slice->data, image::extractSlice(*full, 2, k).data);
  EXPECT_EQ(slice->at(kVeinI - kVeinRadius + 1, kVeinJ, 0), 220.f);  // the vein's side nearest the body: kept
}

TEST(CortexReach, KeepsTheBonesFrontOutOfTheVein) {
  // A bubble in the body, the thresholds of the neck preset: without the stage the front runs down
  // the vein to the scan's end; with it the label stays within the body and the vein's first 12 mm.
  auto run = [](bool reach) {
    io::Scan scan = veinScan();  // consumed by the run
    pipeline::Recipe r;
    if (reach) r.stages.push_back(image::CortexReachParams{});
    r.stages.push_back(segmentation::IntensityRegionParams{180, 3000, 10});
    segmentation::SnakeParams s;
    s.iterations = 200;
    s.curvature = 0.2;
    s.bubbles = {{{12, 12, 12}, 4.0, 1}};
    r.stages.push_back(s);
    TaskContext ctx;
    auto out = pipeline::runRecipe(r, {}, ctx, &scan);
    EXPECT_TRUE(out) << out.error().message;
    int64_t body = 0, past = 0, bodyVoxels = 0, top = 0;
    for (int64_t k = 0; k < kVeinNz; ++k)
      for (int64_t j = 0; j < kVeinNy; ++j)
        for (int64_t i = 0; i < kVeinNx; ++i) {
          const bool l = out && out->labels.at(i, j, k) == 1;
          bodyVoxels += inBody(i, j, k);
          body += l && inBody(i, j, k);
          past += l && k > kBodyHi + 8;  // 12 mm past the body
          if (l) top = std::max(top, k);
        }
    std::printf("cortex reach %s: the body %lld of %lld voxels, %lld voxels more than 12 mm past it, up to %.1f mm past\n",
                reach ? "on" : "off", static_cast<long long>(body), static_cast<long long>(bodyVoxels),
                static_cast<long long>(past), (top - kBodyHi) * 1.5);
    return std::tuple{body * 100 / bodyVoxels, past, top};
  };
  const auto [bodyWithout, pastWithout, topWithout] = run(false);
  const auto [bodyWith, pastWith, topWith] = run(true);
  EXPECT_GT(topWithout, kBodyHi + 16);  // the run down the vein, 24 mm and more
  EXPECT_GT(pastWithout, 300);
  EXPECT_EQ(pastWith, 0);
  EXPECT_LE(topWith, kBodyHi + 8);
  EXPECT_GE(bodyWith, 95);
  EXPECT_GE(bodyWith, bodyWithout);
}
