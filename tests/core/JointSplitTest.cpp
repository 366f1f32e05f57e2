// The joint split: the boundary between touching labels moves to the narrowest neck between them.
#include <gtest/gtest.h>

#include <cmath>

#include "segmentation/JointSplit.h"

using namespace osteo;

namespace {

// Two balls (radius 8 voxels, centres x = 15 and 45) joined by a neck of radius 3 along x. The
// labels meet at x = 40, inside the right ball: where two fronts might have met.
image::LabelVolume dumbbell() {
  Geometry g;
  g.dims = {60, 24, 24};
  image::LabelVolume l(g);
  for (int64_t k = 0; k < 24; ++k)
    for (int64_t j = 0; j < 24; ++j)
      for (int64_t i = 0; i < 60; ++i) {
        const double r = std::hypot(j - 11.5, k - 11.5);
        const bool bone = std::hypot(i - 15, r) < 8 || std::hypot(i - 45, r) < 8 || (r < 3 && i > 15 && i < 45);
        l.at(i, j, k) = bone ? (i < 40 ? 4 : 5) : 0;
      }
  return l;
}

}  // namespace

TEST(JointSplit, MovesTheBoundaryToTheNeck) {
  image::LabelVolume l = dumbbell();
  const auto before = l.data;
  TaskContext ctx;
  auto moved = segmentation::splitJoints(l, {6.0}, ctx);
  ASSERT_TRUE(moved) << moved.error().message;
  EXPECT_GT(*moved, 0);
  int64_t leftInRight = 0, rightInLeft = 0;
  for (int64_t k = 0; k < 24; ++k)
    for (int64_t j = 0; j < 24; ++j)
      for (int64_t i = 0; i < 60; ++i) {
        const uint8_t v = l.at(i, j, k);
        EXPECT_EQ(v != 0, before[size_t(l.geom.offset(i, j, k))] != 0);  // the union is kept
        leftInRight += v == 4 && i >= 38;  // the right ball is wholly the right bone's again
        rightInLeft += v == 5 && i <= 30;
      }
  EXPECT_EQ(leftInRight, 0);
  EXPECT_EQ(rightInLeft, 0);
  // Deterministic, and a second pass finds the boundary where it already is.
  image::LabelVolume again = dumbbell();
  ASSERT_TRUE(segmentation::splitJoints(again, {6.0}, ctx));
  EXPECT_EQ(again.data, l.data);
}

TEST(JointSplit, OneLabelOrNoBandChangesNothingAndABadBandIsRefused) {
  image::LabelVolume l = dumbbell();
  const auto before = l.data;
  TaskContext ctx;
  EXPECT_EQ(*segmentation::splitJoints(l, {0.0}, ctx), 0);
  for (auto& v : l.data) v = v ? 4 : 0;
  const auto single = l.data;
  EXPECT_EQ(*segmentation::splitJoints(l, {6.0}, ctx), 0);
  EXPECT_EQ(l.data, single);
  EXPECT_FALSE(segmentation::splitJoints(l, {std::nan("")}, ctx));
  // A bone lying wholly within the band of another keeps its voxels.
  image::LabelVolume small = dumbbell();
  for (auto& v : small.data) v = v ? 4 : 0;
  small.at(45, 12, 12) = 5;
  ASSERT_TRUE(segmentation::splitJoints(small, {6.0}, ctx));
  EXPECT_EQ(small.at(45, 12, 12), 5);
}
