// Label-map edits (deltas, strokes, draw-over rules), brush footprints, polygon fill and the filter chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "image/SliceWise.h"
#include "pipeline/FilterChain.h"
#include "segmentation/Brush.h"
#include "segmentation/LabelEdit.h"

using namespace osteo;
using segmentation::DrawOver;

namespace {
Geometry grid(int64_t n, Vec3 spacing = {1, 1, 1}) {
  Geometry g;
  g.dims = {n, n, n};
  g.spacing = spacing;
  return g;
}
}  // namespace

TEST(LabelEdit, DeltaRevertsAndReappliesExactly) {
  image::LabelVolume a(grid(20));
  std::mt19937 rng(3);
  for (auto& v : a.data) v = uint8_t(rng() % 3);
  image::LabelVolume b = a;
  for (int i = 100; i < 400; ++i) b.data[size_t(i)] = 5;
  b.data[7000] = 0;
  const auto d = segmentation::LabelDelta::between(a, b);
  EXPECT_EQ(d.voxels(), 300 + (a.data[7000] != 0));
  image::LabelVolume x = b;
  d.revert(x);
  EXPECT_EQ(x.data, a.data);
  d.apply(x);
  EXPECT_EQ(x.data, b.data);
  auto back = segmentation::LabelDelta::fromJson(d.toJson(), a.geom.voxelCount());
  ASSERT_TRUE(back);
  EXPECT_TRUE(*back == d);
  EXPECT_FALSE(segmentation::LabelDelta::fromJson({0, 5, 0, 1, 2, 1, 0, 1}, 100));  // overlapping runs
  EXPECT_FALSE(segmentation::LabelDelta::fromJson({95, 10, 0, 1}, 100));           // past the end
}

TEST(LabelEdit, RelabelMergesOneLabelIntoAnotherAndRevertsExactly) {
  image::LabelVolume a(grid(20));
  std::mt19937 rng(5);
  for (auto& v : a.data) v = uint8_t(rng() % 4);
  const auto d = segmentation::LabelDelta::relabel(a, 2, 3);
  EXPECT_EQ(d.voxels(), std::count(a.data.begin(), a.data.end(), uint8_t(2)));
  EXPECT_TRUE(d == segmentation::LabelDelta::between(a, [&] {
    image::LabelVolume b = a;
    std::replace(b.data.begin(), b.data.end(), uint8_t(2), uint8_t(3));
    return b;
  }()));
  image::LabelVolume x = a;
  d.apply(x);
  EXPECT_EQ(std::count(x.data.begin(), x.data.end(), uint8_t(2)), 0);
  EXPECT_EQ(std::count(x.data.begin(), x.data.end(), uint8_t(3)),
            std::count(a.data.begin(), a.data.end(), uint8_t(2)) + std::count(a.data.begin(), a.data.end(), uint8_t(3)));
  d.revert(x);
  EXPECT_EQ(x.data, a.data);
  EXPECT_TRUE(segmentation::LabelDelta::relabel(a, 2, 2).empty());
  EXPECT_TRUE(segmentation::LabelDelta::relabel(a, 9, 1).empty());  // a label with no voxel
}

TEST(LabelEdit, StrokeFollowsTheDrawOverRule) {
  image::LabelVolume labels(grid(4));
  labels.data = std::vector<uint8_t>(64, 0);
  labels.data[1] = 2;
  labels.data[2] = 3;
  for (DrawOver mode : {DrawOver::All, DrawOver::Unlabeled, DrawOver::OneLabel}) {
    image::LabelVolume l = labels;
    segmentation::LabelStroke s(l, 6, {mode, 3});
    for (int i = 0; i < 4; ++i) s.paint(i);
    s.paint(0);  // painted twice: still one change, old value kept
    const auto d = s.finish();
    const std::vector<uint8_t> first(l.data.begin(), l.data.begin() + 4);
    if (mode == DrawOver::All) EXPECT_EQ(first, (std::vector<uint8_t>{6, 6, 6, 6}));
    if (mode == DrawOver::Unlabeled) EXPECT_EQ(first, (std::vector<uint8_t>{6, 2, 3, 6}));
    if (mode == DrawOver::OneLabel) EXPECT_EQ(first, (std::vector<uint8_t>{0, 2, 6, 0}));
    d.revert(l);
    EXPECT_EQ(l.data, labels.data);
  }
}

TEST(LabelEdit, BrushFootprints) {
  const Geometry g = grid(40);
  using segmentation::brushVoxels;
  EXPECT_EQ(brushVoxels(g, {20, 20, 20}, 2, {1, false, true, false}).size(), 1u);
  EXPECT_EQ(brushVoxels(g, {20, 20, 20}, 2, {3, false, false, false}).size(), 9u);
  EXPECT_EQ(brushVoxels(g, {20, 20, 20}, 2, {4, false, false, false}).size(), 16u);
  EXPECT_EQ(brushVoxels(g, {20, 20, 20}, 2, {3, false, false, true}).size(), 27u);
  const auto disc = brushVoxels(g, {20, 20, 20}, 0, {11, false, true, false});
  EXPECT_NEAR(double(disc.size()), 3.14159 * 5.5 * 5.5, 12);  // a disc of diameter 11 voxels
  for (const auto& v : disc) EXPECT_EQ(v[0], 20);               // in the sagittal plane
  const auto sphere = brushVoxels(g, {20, 20, 20}, 2, {9, false, true, true});
  EXPECT_NEAR(double(sphere.size()), 4.18879 * 4.5 * 4.5 * 4.5, 30);
  // mm on anisotropic voxels: 6 mm across is 6 voxels in x and 3 in y
  const auto mm = brushVoxels(grid(40, {1, 2, 1}), {20, 20, 20}, 2, {6, true, false, false});
  EXPECT_EQ(mm.size(), 18u);
  EXPECT_EQ(brushVoxels(g, {0, 0, 0}, 2, {3, false, false, false}).size(), 4u);  // clipped at the corner
}

TEST(LabelEdit, PolygonPixelsCountsTheInterior) {
  // A 10 x 6 rectangle through voxel centres 2..12 x 3..9 holds 11 x 7 centres (edges included once).
  const auto rect = segmentation::polygonPixels({{1.5, 2.5}, {12.5, 2.5}, {12.5, 9.5}, {1.5, 9.5}}, 100, 100);
  EXPECT_EQ(rect.size(), 77u);
  const auto tri = segmentation::polygonPixels({{0, 0}, {40, 0}, {0, 40}}, 100, 100);
  EXPECT_NEAR(double(tri.size()), 861, 2);  // Pick: area 800 + boundary 120 / 2 + 1, edges included
  EXPECT_TRUE(segmentation::polygonPixels({{0, 0}, {5, 5}}, 100, 100).empty());
  EXPECT_EQ(segmentation::polygonPixels({{-10, -10}, {200, -10}, {200, 200}, {-10, 200}}, 8, 8).size(), 64u);
}

TEST(FilterChain, InPlanePreviewEqualsTheFilteredVolumesSlice) {
  image::ScanVolume scan(grid(24));
  std::mt19937 rng(5);
  for (auto& v : scan.data) v = int16_t(rng() % 800);
  pipeline::FilterChain chain{image::AnisoParams{}, image::GaussianParams{}};
  TaskContext ctx;
  auto full = pipeline::applyChain(image::convertVolume<float>(scan), chain, ctx);
  ASSERT_TRUE(full);
  auto slice = pipeline::previewSlice(scan, chain, 0, 11, ctx);  // sagittal stages, sagittal slice
  ASSERT_TRUE(slice);
  EXPECT_EQ(slice->data, image::extractSlice(*full, 0, 11).data);
  auto json = pipeline::chainFromJson(pipeline::chainToJson(chain));
  ASSERT_TRUE(json);
  EXPECT_EQ(json->size(), 2u);
  EXPECT_FALSE(pipeline::chainFromJson(nlohmann::json::array({{{"stage", "fill_holes"}, {"params", nlohmann::json::object()}}})));
}

TEST(FilterChain, AppliesInsideTheBoxOnly) {
  image::ScanVolume scan(grid(16));
  std::mt19937 rng(9);
  for (auto& v : scan.data) v = int16_t(rng() % 1000);
  TaskContext ctx;
  const image::Box box{{4, 4, 4}, {11, 11, 11}};
  auto out = pipeline::filterScan(scan, {image::MedianParams{3, image::Plane::Volume3D}}, box, ctx);
  ASSERT_TRUE(out);
  int64_t changedOutside = 0, changedInside = 0;
  for (int64_t k = 0; k < 16; ++k)
    for (int64_t j = 0; j < 16; ++j)
      for (int64_t i = 0; i < 16; ++i) {
        const bool in = i >= 4 && i <= 11 && j >= 4 && j <= 11 && k >= 4 && k <= 11;
        const bool changed = out->at(i, j, k) != scan.at(i, j, k);
        (in ? changedInside : changedOutside) += changed;
      }
  EXPECT_EQ(changedOutside, 0);
  EXPECT_GT(changedInside, 400);
}
