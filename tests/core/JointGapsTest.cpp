// The joint gaps: a partial-volume joint space between two bones is opened, so that each bone's
// front stops there instead of racing into its neighbour; nothing else changes.
#include <gtest/gtest.h>

#include <cmath>

#include "JointPhantom.h"
#include "image/JointGaps.h"
#include "pipeline/SegmentPipeline.h"

using namespace osteo;
using test::inJointBlock;
using test::kJointColumn;

TEST(JointGaps, OpensTheJointSpaceBetweenTwoBonesAndNothingElse) {
  const image::FloatVolume in = test::twoBlocksAcrossAJoint();
  TaskContext ctx;
  auto out = image::openJointGaps(in, {}, ctx);
  ASSERT_TRUE(out) << out.error().message;
  int64_t opened = 0, gapVoxels = 0, elsewhere = 0;
  for (int64_t k = 0; k < in.geom.dims[2]; ++k)
    for (int64_t j = 0; j < in.geom.dims[1]; ++j)
      for (int64_t i = 0; i < in.geom.dims[0]; ++i) {
        const float a = in.at(i, j, k), b = out->at(i, j, k);
        if (i == kJointColumn && inJointBlock(j, k)) {
          ++gapVoxels;
          opened += b == image::kJointSpaceHu;
        } else if (!test::innerEdge(i, j, k)) {
          elsewhere += a != b;  // the shells, the cancellous bone, the plate and the soft tissue
        }
      }
  // All of the joint space but its rim, where the shells' corners leave one plate.
  EXPECT_GT(opened, gapVoxels * 8 / 10) << opened << " of " << gapVoxels;
  EXPECT_EQ(elsewhere, 0);
  // Slice-wise in a plane across the joint it finds the same space; bad parameters are refused.
  image::JointGapParams axial;
  axial.plane = image::Plane::Axial;
  auto slices = image::openJointGaps(in, axial, ctx);
  ASSERT_TRUE(slices);
  EXPECT_EQ(slices->at(kJointColumn, 15, 15), image::kJointSpaceHu);
  EXPECT_EQ(slices->at(kJointColumn - 5, 15, 15), in.at(kJointColumn - 5, 15, 15));
  image::JointGapParams bad;
  bad.sigmaMm = std::nan("");
  EXPECT_FALSE(image::openJointGaps(in, bad, ctx));
}

TEST(JointGaps, KeepEachBonesFrontInItsOwnBone) {
  // A bubble near the joint in the left bone and one far from it in the right: the left front
  // reaches the joint first. Without the stage it crosses and takes the right bone's near part;
  // with it each bone keeps its own.
  auto run = [](bool gaps) {
    io::Scan scan = test::jointScan();  // consumed by the run
    pipeline::Recipe r;
    if (gaps) r.stages.push_back(image::JointGapParams{});
    r.stages.push_back(segmentation::IntensityRegionParams{180, 3000, 10});
    segmentation::SnakeParams s;
    s.iterations = 120;
    s.curvature = 0.2;
    s.bubbles = {{{19, 15, 15}, 3.0, 1}, {{39, 15, 15}, 3.0, 2}};
    r.stages.push_back(s);
    TaskContext ctx;
    auto out = pipeline::runRecipe(r, {}, ctx, &scan);
    EXPECT_TRUE(out) << out.error().message;
    int64_t leftInRight = 0, right = 0;
    for (int64_t k = 0; k < 32; ++k)
      for (int64_t j = 0; j < 32; ++j)
        for (int64_t i = kJointColumn + 1; i <= 42; ++i) {
          const uint8_t l = out->labels.at(i, j, k);
          leftInRight += l == 1;
          right += l == 2 && inJointBlock(j, k);
        }
    std::printf("joint gaps %s: left label in the right bone %lld voxels, right label %lld of %lld\n", gaps ? "on" : "off",
                static_cast<long long>(leftInRight), static_cast<long long>(right), 19LL * 20 * 20);
    return std::pair{leftInRight, right};
  };
  const auto [crossedWithout, rightWithout] = run(false);
  const auto [crossedWith, rightWith] = run(true);
  EXPECT_GT(crossedWithout, 400);  // the race: more than a slice of the right bone
  EXPECT_EQ(crossedWith, 0);
  EXPECT_GT(rightWith, 19 * 20 * 20 * 9 / 10);
}
