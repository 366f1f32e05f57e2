// Our narrow-band solver against ITK's sparse field on the same PDE and parameters: the same
// contour (Dice between them), thread-count independence, the moved-voxel count and convergence.
#include <gtest/gtest.h>

#include <chrono>
#include <algorithm>
#include <cstdlib>

#include "phantom/LimbPhantom.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/RegionCompetition.h"

using namespace osteo;

namespace {

struct Grown {
  image::LabelVolume mask;
  segmentation::SnakeStatus status;
  double seconds = 0;
};

Grown grow(const image::FloatVolume& speed, const phantom::LimbPhantom& ph, segmentation::LevelSetSolver solver, int iterations,
         double convergence = 0, double advection = 0) {
  segmentation::SnakeParams p;
  p.advection = advection;
  p.bubbles = ph.tibiaBubbles;
  p.solver = solver;
  p.iterations = iterations;
  p.convergence = convergence;
  auto rc = segmentation::RegionCompetition::create(speed, p, {0, 0, 0});
  EXPECT_TRUE(rc) << rc.error().message;
  TaskContext ctx;
  const auto t0 = std::chrono::steady_clock::now();
  auto st = (*rc)->run(iterations, ctx);
  EXPECT_TRUE(st) << st.error().message;
  return {(*rc)->mask(), *st, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

double diceOf(const image::LabelVolume& a, const image::LabelVolume& b) {
  int64_t both = 0, na = 0, nb = 0;
  for (size_t i = 0; i < a.data.size(); ++i) {
    both += a.data[i] && b.data[i];
    na += a.data[i] != 0;
    nb += b.data[i] != 0;
  }
  return 2.0 * double(both) / double(na + nb);
}

}  // namespace

TEST(NarrowBand, GrowsTheContourItksSparseFieldGrows) {
  const auto ph = phantom::makeLimbPhantom({});
  auto speed = segmentation::intensityRegion(image::convertVolume<float>(ph.scan), {650, 2156, 10});
  ASSERT_TRUE(speed);
  image::LabelVolume truth = ph.truth;
  for (auto& v : truth.data) v = v == phantom::kTibiaLabel;
  for (int iterations : {40, 300}) {
    const Grown itk = grow(*speed, ph, segmentation::LevelSetSolver::SparseField, iterations);
    const Grown ours = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, iterations);
    const double d = diceOf(itk.mask, ours.mask);
    std::printf("%d iterations: Dice(ours, ITK) %.4f; against the truth ITK %.4f, ours %.4f; ITK %.1f it/s, ours %.1f it/s "
                "(%.2fx); moved voxels in the last iterations %.1f\n",
                iterations, d, diceOf(itk.mask, truth), diceOf(ours.mask, truth), iterations / itk.seconds,
                iterations / ours.seconds, itk.seconds / ours.seconds, ours.status.movedVoxels);
    // Early on the small bubbles' fronts differ (40 iterations: Dice 0.77 between them); once the
    // contour has reached the bone's edges they agree.
    if (iterations == 300) EXPECT_GE(d, 0.97);
    EXPECT_EQ(ours.status.iterations, iterations);
  }
}

TEST(NarrowBand, SameContourWithOneThreadOrTwoAndConvergenceStopsIt) {
  const auto ph = phantom::makeLimbPhantom({});
  auto speed = segmentation::intensityRegion(image::convertVolume<float>(ph.scan), {650, 2156, 10});
  ASSERT_TRUE(speed);
  setenv("OSTEO_THREADS", "1", 1);
  const Grown one = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, 80);
  setenv("OSTEO_THREADS", "2", 1);
  const Grown two = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, 80);
  unsetenv("OSTEO_THREADS");
  EXPECT_EQ(one.mask.data, two.mask.data);
  EXPECT_EQ(one.status.rmsChange, two.status.rmsChange);
  EXPECT_GT(one.status.movedVoxels, 0);
  // Grown long with a convergence bound: it stops before the maximum, once the contour has settled.
  const Grown settled = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, 3000, 40.0);
  std::printf("converged after %d iterations (moved %.2f voxels per iteration)\n", settled.status.iterations,
              settled.status.movedVoxels);
  EXPECT_TRUE(settled.status.converged);
  EXPECT_LT(settled.status.iterations, 3000);
  EXPECT_LT(settled.status.movedVoxels, 40.0);
}

TEST(NarrowBand, AdvectionDrawsTheContourAsItksDoes) {
  const auto ph = phantom::makeLimbPhantom({});
  auto speed = segmentation::intensityRegion(image::convertVolume<float>(ph.scan), {650, 2156, 10});
  ASSERT_TRUE(speed);
  const Grown itk = grow(*speed, ph, segmentation::LevelSetSolver::SparseField, 300, 0, 0.2);
  const Grown ours = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, 300, 0, 0.2);
  const Grown plain = grow(*speed, ph, segmentation::LevelSetSolver::NarrowBand, 300);
  const double d = diceOf(itk.mask, ours.mask);
  auto count = [](const image::LabelVolume& m) { return std::count_if(m.data.begin(), m.data.end(), [](uint8_t v) { return v != 0; }); };
  std::printf("advection 0.2, 300 iterations: Dice(ours, ITK) %.4f (%lld and %lld voxels); without advection %lld voxels\n", d,
              (long long)count(ours.mask), (long long)count(itk.mask), (long long)count(plain.mask));
  EXPECT_GE(d, 0.97);
  EXPECT_NE(plain.mask.data, ours.mask.data);
}

TEST(NarrowBand, ABubbleWhereTheSpeedIsNegativeThroughoutVanishesAndTheRunEnds) {
  // Everything background: the bubble's contour shrinks to nothing within a few iterations, and
  // the iterations after that have no contour to move (they dereferenced an empty maximum).
  Geometry g;
  g.dims = {24, 24, 24};
  image::FloatVolume speed(g);
  for (float& v : speed.data) v = -1;
  segmentation::SnakeParams p;
  p.bubbles = {{{12, 12, 12}, 2.0, 1}};
  p.iterations = 60;
  auto rc = segmentation::RegionCompetition::create(speed, p, {0, 0, 0});
  ASSERT_TRUE(rc) << rc.error().message;
  TaskContext ctx;
  auto st = (*rc)->run(p.iterations, ctx);
  ASSERT_TRUE(st) << st.error().message;
  int64_t inside = 0;
  for (uint8_t v : (*rc)->mask().data) inside += v != 0;
  EXPECT_EQ(inside, 0);
}
