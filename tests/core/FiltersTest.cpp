// Each image stage against its equation on small arrays (reference ch. 5, eqs. 5.1-5.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "image/AnisotropicDiffusion.h"
#include "image/ContrastStretch.h"
#include "image/Crop.h"
#include "image/GaussianFilter.h"
#include "image/MedianFilter.h"
#include "image/WienerFilter.h"
#include "pipeline/FilterChain.h"
#include "segmentation/IntensityRegion.h"

using namespace osteo;
using image::FloatVolume;
using image::Plane;

namespace {

FloatVolume randomVolume(Index3 dims, uint32_t seed, double lo = -100, double hi = 100) {
  Geometry g;
  g.dims = dims;
  FloatVolume v(g);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  for (auto& x : v.data) x = float(u(rng));
  return v;
}

float clampedAt(const FloatVolume& v, int64_t i, int64_t j, int64_t k) {
  auto c = [](int64_t x, int64_t n) { return std::clamp<int64_t>(x, 0, n - 1); };
  return v.at(c(i, v.geom.dims[0]), c(j, v.geom.dims[1]), c(k, v.geom.dims[2]));
}

}  // namespace

TEST(Aniso, OneIterationMatchesEquation54With55) {
  FloatVolume in = randomVolume({6, 5, 1}, 1);
  image::AnisoParams p;
  p.iterations = 1;
  p.conductance = 30;
  p.step = 0.2;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::anisotropicDiffusion(in, p, ctx);
  ASSERT_TRUE(out);
  for (int64_t j = 0; j < 5; ++j)
    for (int64_t i = 0; i < 6; ++i) {
      const double c0 = in.at(i, j, 0);
      double sum = 0;
      const int64_t nb[4][2] = {{i - 1, j}, {i + 1, j}, {i, j - 1}, {i, j + 1}};
      for (auto& n : nb) {
        if (n[0] < 0 || n[0] >= 6 || n[1] < 0 || n[1] >= 5) continue;  // no flux through the border
        const double d = in.at(n[0], n[1], 0) - c0;
        sum += std::exp(-(d / 30) * (d / 30)) * d;
      }
      EXPECT_NEAR(out->at(i, j, 0), c0 + 0.2 * sum, 1e-3) << i << "," << j;
    }
}

TEST(Aniso, KeepsStrongEdgesAndSmoothsNoise) {
  Geometry g;
  g.dims = {20, 20, 1};
  FloatVolume in(g);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 10);
  for (int64_t j = 0; j < 20; ++j)
    for (int64_t i = 0; i < 20; ++i) in.at(i, j, 0) = float((i < 10 ? 0 : 1000) + n(rng));
  image::AnisoParams p;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::anisotropicDiffusion(in, p, ctx);
  ASSERT_TRUE(out);
  double varIn = 0, varOut = 0, edge = 0;
  for (int64_t j = 0; j < 20; ++j) {
    for (int64_t i = 2; i < 8; ++i) {
      varIn += in.at(i, j, 0) * in.at(i, j, 0);
      varOut += out->at(i, j, 0) * out->at(i, j, 0);
    }
    edge += out->at(10, j, 0) - out->at(9, j, 0);
  }
  EXPECT_LT(varOut, 0.3 * varIn);
  EXPECT_GT(edge / 20, 950);
}

TEST(Aniso, SagittalSlicesDoNotMixAcrossTheSagittalNormal) {
  Geometry g;
  g.dims = {4, 6, 6};
  FloatVolume in(g);
  for (int64_t k = 0; k < 6; ++k)
    for (int64_t j = 0; j < 6; ++j)
      for (int64_t i = 0; i < 4; ++i) in.at(i, j, k) = float(i * 25);  // varies only along i
  image::AnisoParams p;  // sagittal by default
  TaskContext ctx;
  auto sag = image::anisotropicDiffusion(in, p, ctx);
  ASSERT_TRUE(sag);
  EXPECT_EQ(sag->data, in.data);
  p.plane = Plane::Axial;
  auto ax = image::anisotropicDiffusion(in, p, ctx);
  ASSERT_TRUE(ax);
  EXPECT_NE(ax->data, in.data);
}

TEST(Aniso, RejectsAnUnstableStepIn3D) {
  image::AnisoParams p;
  p.plane = Plane::Volume3D;  // 6 neighbours: lambda must be <= 1/6
  TaskContext ctx;
  auto out = image::anisotropicDiffusion(randomVolume({4, 4, 4}, 2), p, ctx);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().message.find("1/6"), std::string::npos);
  p.step = 1.0 / 6.0;
  EXPECT_TRUE(image::anisotropicDiffusion(randomVolume({4, 4, 4}, 2), p, ctx));
}

TEST(Gaussian, ImpulseResponseIsTheNormalisedMaskOfEquation51) {
  Geometry g;
  g.dims = {9, 9, 1};
  FloatVolume in(g);
  in.at(4, 4, 0) = 1000;
  image::GaussianParams p;
  p.size = 5;
  p.sigma = 2;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::gaussianFilter(in, p, ctx);
  ASSERT_TRUE(out);
  double norm = 0;
  for (int y = -2; y <= 2; ++y)
    for (int x = -2; x <= 2; ++x) norm += std::exp(-(x * x + y * y) / 8.0);
  for (int y = -3; y <= 3; ++y)
    for (int x = -3; x <= 3; ++x) {
      const double expect = (std::abs(x) <= 2 && std::abs(y) <= 2) ? 1000 * std::exp(-(x * x + y * y) / 8.0) / norm : 0;
      EXPECT_NEAR(out->at(4 + x, 4 + y, 0), expect, 1e-3) << x << "," << y;
    }
}

TEST(Gaussian, EvenSizeIsRefused) {
  image::GaussianParams p;
  p.size = 4;
  TaskContext ctx;
  EXPECT_FALSE(image::gaussianFilter(randomVolume({4, 4, 4}, 1), p, ctx));
}

TEST(Median, MatchesABruteForceMedianWithReplicatedBorders) {
  FloatVolume in = randomVolume({7, 6, 1}, 5);
  image::MedianParams p;
  p.size = 3;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::medianFilter(in, p, ctx);
  ASSERT_TRUE(out);
  for (int64_t j = 0; j < 6; ++j)
    for (int64_t i = 0; i < 7; ++i) {
      std::vector<float> w;
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) w.push_back(clampedAt(in, i + x, j + y, 0));
      std::sort(w.begin(), w.end());
      EXPECT_EQ(out->at(i, j, 0), w[4]);
    }
}

TEST(Median, RemovesImpulseNoise) {
  Geometry g;
  g.dims = {11, 11, 1};
  FloatVolume in(g, 40.0f);
  in.at(5, 5, 0) = 3000;
  in.at(2, 7, 0) = -1000;
  image::MedianParams p;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::medianFilter(in, p, ctx);
  ASSERT_TRUE(out);
  for (float v : out->data) EXPECT_EQ(v, 40.0f);
}

TEST(Wiener, MatchesEquation53WithTheMeanLocalVarianceAsNoise) {
  FloatVolume in = randomVolume({8, 7, 1}, 9, 0, 500);
  image::WienerParams p;
  p.size = 3;
  p.plane = Plane::Axial;
  TaskContext ctx;
  auto out = image::wienerFilter(in, p, ctx);
  ASSERT_TRUE(out);
  std::vector<double> mean(56), var(56);
  for (int64_t j = 0; j < 7; ++j)
    for (int64_t i = 0; i < 8; ++i) {
      double s = 0, s2 = 0;
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const double v = clampedAt(in, i + x, j + y, 0);
          s += v;
          s2 += v * v;
        }
      mean[i + 8 * j] = s / 9;
      var[i + 8 * j] = s2 / 9 - (s / 9) * (s / 9);
    }
  double n = 0;
  for (double v : var) n += v;
  n /= 56;
  for (int64_t idx = 0; idx < 56; ++idx) {
    const double m = mean[idx], v = var[idx];
    const double expect = m + std::max(0.0, v - n) / std::max(v, n) * (in.data[idx] - m);
    EXPECT_NEAR(out->data[idx], expect, 0.05) << idx;
  }
}

TEST(Wiener, GivenNoiseIsUsed) {
  FloatVolume in = randomVolume({6, 6, 1}, 4);
  image::WienerParams p;
  p.plane = Plane::Axial;
  p.size = 3;
  p.noise = 0;  // no noise: the filter returns the image
  TaskContext ctx;
  auto out = image::wienerFilter(in, p, ctx);
  ASSERT_TRUE(out);
  for (size_t i = 0; i < in.data.size(); ++i) EXPECT_NEAR(out->data[i], in.data[i], 1e-3);
}

TEST(Stretch, PiecewiseLinearWithSaturation) {
  image::StretchParams p;
  p.points = {{-200, 0}, {100, 300}, {400, 1000}};
  EXPECT_EQ(image::stretchValue(p, -1000), 0);
  EXPECT_EQ(image::stretchValue(p, -200), 0);
  EXPECT_NEAR(image::stretchValue(p, -50), 150, 1e-9);
  EXPECT_NEAR(image::stretchValue(p, 250), 650, 1e-9);
  EXPECT_EQ(image::stretchValue(p, 3000), 1000);
  auto lw = image::StretchParams::fromLevelWindow(108, 297, 0, 1);  // Table 9.6, tibia
  EXPECT_NEAR(image::stretchValue(lw, 108 + 297 / 2.0), 0.5, 1e-9);
  p.points = {{100, 0}, {100, 1}};
  EXPECT_FALSE(image::validateStretch(p));
}

TEST(IntensityRegion, SigmoidMapInMinusOneToOne) {
  segmentation::IntensityRegionParams p;
  p.lower = 200;
  p.upper = 2000;
  p.smoothness = 10;
  EXPECT_NEAR(segmentation::intensityRegionValue(p, 200), 0, 1e-6);
  EXPECT_NEAR(segmentation::intensityRegionValue(p, 2000), 0, 1e-6);
  EXPECT_NEAR(segmentation::intensityRegionValue(p, 1000), 1, 1e-6);
  EXPECT_NEAR(segmentation::intensityRegionValue(p, -500), -1, 1e-6);
  EXPECT_NEAR(segmentation::intensityRegionValue(p, 3000), -1, 1e-6);
  EXPECT_NEAR(segmentation::intensityRegionValue(p, 210), std::tanh(1.0), 1e-6);
  FloatVolume v = randomVolume({10, 10, 10}, 7, -1024, 3000);
  auto m = segmentation::intensityRegion(v, p);
  ASSERT_TRUE(m);
  for (float x : m->data) {
    EXPECT_GE(x, -1.0f);
    EXPECT_LE(x, 1.0f);
  }
  p.lower = 3000;
  EXPECT_FALSE(segmentation::intensityRegion(v, p));
}

TEST(Crop, KeepsWorldPositionsAndPastesBack) {
  Geometry g;
  g.dims = {10, 8, 6};
  g.spacing = {0.5, 0.5, 2};
  g.origin = {10, 20, 30};
  FloatVolume v = randomVolume(g.dims, 11);
  v.geom = g;
  image::CropParams p;
  p.roi = {2, 1, 3, 5, -1, 4};
  auto box = image::resolveBox(p, g);
  ASSERT_TRUE(box);
  auto c = image::crop(v, *box);
  EXPECT_EQ(c.geom.dims, (Index3{4, 7, 2}));
  EXPECT_NEAR(c.geom.origin[0], 11, 1e-9);
  EXPECT_NEAR(c.geom.origin[2], 36, 1e-9);
  EXPECT_EQ(c.at(0, 0, 0), v.at(2, 1, 3));
  FloatVolume back(g);
  image::paste(back, c, *box);
  EXPECT_EQ(back.at(5, 7, 4), v.at(5, 7, 4));
  p.roi = {0, 0, 0, 10, 7, 5};
  EXPECT_FALSE(image::resolveBox(p, g));
}

TEST(Crop, AWorldBoxIsClippedToTheImage) {
  Geometry g;
  g.dims = {10, 8, 6};
  g.spacing = {0.5, 0.5, 2};
  g.origin = {10, 20, 30};
  image::CropParams p;
  p.roiMm = {11, 20.4, 33, 12, 21, 38};  // voxel centres 2..4, 1..2, 2..4 (z ends at the image's last slice)
  auto box = image::resolveBox(p, g);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->lo, (Index3{2, 1, 2}));
  EXPECT_EQ(box->hi, (Index3{4, 2, 4}));
  p.roiMm = {-1e300, 20, 30, 1e300, 20, 30};  // corners far beyond the image: clipped, never cast
  box = image::resolveBox(p, g);
  ASSERT_TRUE(box);
  EXPECT_EQ(box->lo, (Index3{0, 0, 0}));
  EXPECT_EQ(box->hi, (Index3{9, 0, 0}));
  p.roiMm = {1e300, 20, 30, 2e300, 21, 31};  // nowhere near it
  EXPECT_FALSE(image::resolveBox(p, g));
  p.roiMm = {11, 20, 30};
  EXPECT_FALSE(image::resolveBox(p, g));
}

TEST(Filters, ThreeDFiltersInSlabsGiveTheWholeVolumesValues) {
  // 150 slices along z are filtered slab by slab (a few MB at a time); the same voxels laid along x
  // (20 slices along z) are filtered as one block. The results agree voxel for voxel up to the
  // order of the floating-point sums.
  const FloatVolume alongZ = randomVolume({20, 20, 150}, 7);
  Geometry tg;
  tg.dims = {150, 20, 20};
  FloatVolume alongX(tg);
  for (int64_t k = 0; k < 150; ++k)
    for (int64_t j = 0; j < 20; ++j)
      for (int64_t i = 0; i < 20; ++i) alongX.at(k, j, i) = alongZ.at(i, j, k);
  auto agree = [&](const FloatVolume& z, const FloatVolume& x) {
    float worst = 0;
    for (int64_t k = 0; k < 150; ++k)
      for (int64_t j = 0; j < 20; ++j)
        for (int64_t i = 0; i < 20; ++i) worst = std::max(worst, std::abs(z.at(i, j, k) - x.at(k, j, i)));
    return worst;
  };
  TaskContext ctx;
  image::AnisoParams aniso;
  aniso.plane = image::Plane::Volume3D;
  aniso.step = 0.1;
  aniso.iterations = 12;
  EXPECT_LT(agree(*image::anisotropicDiffusion(alongZ, aniso, ctx), *image::anisotropicDiffusion(alongX, aniso, ctx)), 1e-3);
  image::GaussianParams gauss;
  gauss.plane = image::Plane::Volume3D;
  gauss.size = 7;
  EXPECT_LT(agree(*image::gaussianFilter(alongZ, gauss, ctx), *image::gaussianFilter(alongX, gauss, ctx)), 1e-3);
  image::MedianParams med;
  med.plane = image::Plane::Volume3D;
  med.size = 5;
  EXPECT_EQ(agree(*image::medianFilter(alongZ, med, ctx), *image::medianFilter(alongX, med, ctx)), 0.0f);
  image::WienerParams wiener;  // its noise, the mean local variance of the whole volume, found slab by slab first
  wiener.plane = image::Plane::Volume3D;
  wiener.size = 5;
  EXPECT_LT(agree(*image::wienerFilter(alongZ, wiener, ctx), *image::wienerFilter(alongX, wiener, ctx)), 1e-3);
}

TEST(Filters, TheThreeDWienerFiltersNoisePassStopsWhenCancelled) {
  // The whole volume's noise is found slab by slab before the filter runs: a cancel during it ends
  // the stage there, as during the filter.
  TaskContext* self = nullptr;
  int calls = 0;
  TaskContext ctx([&](double, const std::string& text) {
    ++calls;
    if (text.find("noise") != std::string::npos) self->cancel();
  });
  self = &ctx;
  image::WienerParams wiener;
  wiener.plane = image::Plane::Volume3D;
  auto r = image::wienerFilter(randomVolume({20, 20, 150}, 3), wiener, ctx);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::Cancelled);
  EXPECT_EQ(calls, 1);  // one slab of the noise pass, then nothing more
}

TEST(Filters, EveryFilterTakesATinyVolumeAndNonFiniteValuesWithoutCrashing) {
  // One voxel, one row, a thin slab: the neighbourhoods collapse on the axes of extent 1; and a
  // volume holding NaN and infinities (a corrupt file's values) keeps its size through every stage.
  std::vector<image::FloatVolume> inputs;
  for (const Index3 d : {Index3{1, 1, 1}, Index3{7, 1, 1}, Index3{1, 6, 5}, Index3{9, 8, 3}}) {
    Geometry g;
    g.dims = d;
    image::FloatVolume v(g);
    for (size_t o = 0; o < v.data.size(); ++o) v.data[o] = float((o * 37) % 900);
    inputs.push_back(v);
  }
  inputs.back().data[3] = std::nanf("");
  inputs.back().data[20] = std::numeric_limits<float>::infinity();
  inputs.back().data[40] = -std::numeric_limits<float>::infinity();
  TaskContext ctx;
  for (const auto& kind : pipeline::filterKinds())
    for (const image::Plane plane : {image::Plane::Sagittal, image::Plane::Volume3D})
      for (const auto& in : inputs) {
        pipeline::FilterStage s = kind;
        std::visit([plane](auto& p) { p.plane = plane; }, s);
        if (auto* a = std::get_if<image::AnisoParams>(&s); a && plane == image::Plane::Volume3D) a->step = 1.0 / 7.0;  // stable in 3D
        auto out = pipeline::applyFilter(in, s, ctx);
        ASSERT_TRUE(out) << pipeline::filterId(s) << ": " << out.error().message;
        EXPECT_EQ(out->geom.dims, in.geom.dims) << pipeline::filterId(s);
      }
}
