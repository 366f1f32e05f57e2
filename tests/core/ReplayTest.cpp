// A workstation project rebuilt headless (core's replayProject and `osteomesh-cli replay`): crops,
// filter chains and label edits applied in order give the label map the session left, voxel for
// voxel; an edit that does not fit its volume stops the replay and names the edit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "TempDir.h"
#include "base/ParamsJson.h"
#include "document/Replay.h"
#include "image/Crop.h"
#include "image/GaussianFilter.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/FilterChain.h"
#include "segmentation/LabelEdit.h"
#include "surface/SurfaceRecipe.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

const image::Box kCrop{{20, 15, 10}, {100, 95, 80}};

// A block of label 6 inside the tibia's bounding box of the cropped grid, as a brush stroke journals it.
segmentation::LabelDelta stroke(const Geometry& g) {
  std::vector<segmentation::LabelDelta::Change> changes;
  for (int64_t k = 20; k < 50; ++k)
    for (int64_t j = 20; j < 40; ++j)
      for (int64_t i = 25; i < 45; ++i) changes.push_back({g.offset(i, j, k), 0, 6});
  return segmentation::LabelDelta::fromChanges(std::move(changes));
}

document::ProjectState session() {
  document::ProjectState p;
  p.scan = "phantom";
  Geometry cropped = phantom::phantomScan().volume.geom;
  cropped.dims = {81, 81, 71};
  pipeline::FilterChain chain{image::GaussianParams{}};
  p.edits = {document::cropRecord(kCrop),
             {{"op", "filter"}, {"chain", pipeline::chainToJson(chain)}, {"box", nullptr}},
             {{"op", "label"}, {"what", "brush"}, {"runs", stroke(cropped).toJson()}}};
  surface::SurfaceParams sp;
  sp.recipe = surface::SurfaceRecipeKind::Smooth;
  sp.smoothIterations = 20;
  p.settings["surface"] = osteo::paramsToJson(sp);
  return p;
}

}  // namespace

TEST(Replay, ProjectGivesTheSessionsScanAndLabelMap) {
  TaskContext ctx;
  auto r = document::replayProject(session(), ctx);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->edits, 3);
  // The same edits done by hand.
  auto scan = image::crop(phantom::phantomScan().volume, kCrop);
  auto filtered = pipeline::filterScan(scan, {image::GaussianParams{}}, std::nullopt, ctx);
  ASSERT_TRUE(filtered);
  EXPECT_EQ(r->scan.volume.geom.dims, (Index3{81, 81, 71}));
  EXPECT_EQ(r->scan.volume.data, filtered->data);
  image::LabelVolume labels;
  labels.geom = scan.geom;
  labels.data.assign(size_t(labels.geom.voxelCount()), 0);
  stroke(labels.geom).apply(labels);
  EXPECT_EQ(r->labels.data, labels.data);
  ASSERT_TRUE(r->table.find(6));
  EXPECT_EQ(r->table.find(6)->name, "tibia");
}

TEST(Replay, AnEditThatDoesNotFitStopsTheReplayAndNamesIt) {
  TaskContext ctx;
  auto p = session();
  p.edits.insert(p.edits.begin() + 1, document::cropRecord({{0, 0, 0}, {90, 90, 90}}));  // beyond the cropped grid
  auto r = document::replayProject(p, ctx);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("edit 2 (crop)"), std::string::npos) << r.error().message;
  p = session();
  p.edits.push_back({{"op", "label"}, {"runs", {81 * 81 * 71 - 2, 5, 0, 6}}});  // runs past the last voxel
  r = document::replayProject(p, ctx);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("edit 4 (label)"), std::string::npos) << r.error().message;
}

TEST(Replay, CommandLineWritesTheLabelMapAndMeshesWithTheProjectsSettings) {
  test::TempDir d;
  const std::string project = d.file("leg.osteo");
  ASSERT_TRUE(document::saveProject(session(), project));
  TaskContext ctx;
  auto expected = document::replayProject(session(), ctx);
  ASSERT_TRUE(expected);
  auto r = test::cli("replay " + project + " --out " + d.file("out"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto labels = io::readLabelMap(d.file("out/labels.nii.gz"));
  ASSERT_TRUE(labels);
  EXPECT_EQ(labels->labels.data, expected->labels.data);
  EXPECT_EQ(labels->labels.geom.dims, expected->labels.geom.dims);
  r = test::cli("replay " + project + " --out " + d.file("mesh") + " --mesh --formats stl --report " + d.file("r.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(d.file("mesh/labels.nii.gz")));
  EXPECT_TRUE(fs::exists(d.file("mesh/bone.stl")));
  std::ifstream report(d.file("r.json"));
  EXPECT_EQ(nlohmann::json::parse(report)["recipe"]["stages"][0]["params"]["recipe"], "smooth");  // the project's, not SDS
  // A failing mesh leaves nothing, not even the label map.
  r = test::cli("replay " + project + " --out " + d.file("bad") + " --mesh --formats stl,bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(fs::exists(d.file("bad")));
}
