// Tests on the Visible Human Female knee CT in ../shared/data/vhf-knee (label realdata). They skip,
// saying why, only when that folder is absent (a fresh clone without the shared data).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "TempDir.h"
#include "io/DicomReader.h"
#include "io/Scan.h"
#include "io/SliceCheck.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

const std::string kKnee = std::string(OSTEO_DATA) + "/vhf-knee";

#define REQUIRE_KNEE()                                                                                   \
  if (!fs::is_directory(kKnee)) GTEST_SKIP() << kKnee << " is absent: realdata tests need ../shared/data"

// Segments the right tibia shaft with three bubbles over its cross-section (centres read off axial
// slices); `extra` adds options.
test::CommandResult segmentRightTibia(const test::TempDir& dir, const std::string& extra) {
  return test::runCommand(std::string(OSTEO_CLI) + " segment " + kKnee + " --out " + dir.file("tibia.nii.gz") +
                          " --preset tibia --replace-defective --roi 80,170,0,279,369,349"
                          " --bubble 200,282,100,12 --bubble 190,277,180,12 --bubble 180,270,260,12"
                          " --iterations 200 " + extra);
}

std::vector<std::string> kneeFiles() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kKnee)) files.push_back(e.path().string());
  return files;
}

}  // namespace

TEST(VhfKnee, LoadsSortedByPositionInHu) {
  REQUIRE_KNEE();
  TaskContext ctx;
  auto scan = io::readScan(kKnee, "", ctx);
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(scan->volume.geom.dims, (Index3{512, 512, 350}));
  EXPECT_NEAR(scan->volume.geom.spacing[2], 1.0, 1e-6);
  EXPECT_EQ(scan->info.sliceFiles.front(), "vhf.151.dcm");
  EXPECT_EQ(scan->info.sliceFiles.back(), "vhf.500.dcm");
  for (size_t k = 1; k < scan->info.slicePositionsMm.size(); ++k)
    ASSERT_GT(scan->info.slicePositionsMm[k], scan->info.slicePositionsMm[k - 1]);
  EXPECT_NEAR(scan->volume.geom.origin[2], 150, 1e-6);
  const auto [lo, hi] = std::minmax_element(scan->volume.data.begin(), scan->volume.data.end());
  EXPECT_EQ(*lo, -1024);  // RescaleIntercept -1024 applied
  EXPECT_GT(*hi, 1500);
  EXPECT_EQ(scan->info.modality, "CT");
}

TEST(VhfKnee, ReportsExactlyTheDefectiveSlice316AndNoGap) {
  REQUIRE_KNEE();
  TaskContext ctx;
  auto scan = io::readScan(kKnee, "", ctx);
  ASSERT_TRUE(scan);
  ASSERT_EQ(scan->info.issues.size(), 1u);
  EXPECT_EQ(scan->info.issues[0].kind, io::SliceIssueKind::Defective);
  EXPECT_EQ(scan->info.issues[0].file, "vhf.316.dcm");
  // Replacing it by interpolation leaves a consistent volume.
  ASSERT_TRUE(io::replaceSlices(scan->volume, io::defectiveSlices(scan->info)));
  scan->info.issues.clear();
  io::checkSlices(*scan);
  EXPECT_TRUE(scan->info.issues.empty());
}

TEST(VhfKnee, ReportsAGapWhenFilesAreMissing) {
  REQUIRE_KNEE();
  auto files = kneeFiles();
  std::erase_if(files, [](const std::string& f) {
    const std::string n = fs::path(f).filename().string();
    return n == "vhf.200.dcm" || n == "vhf.201.dcm" || n == "vhf.202.dcm";
  });
  TaskContext ctx;
  auto scan = io::readDicomFiles(files, "", kKnee, ctx);
  ASSERT_TRUE(scan) << scan.error().message;
  io::checkSlices(*scan);
  bool gap = false;
  for (const auto& i : scan->info.issues)
    if (i.kind == io::SliceIssueKind::Gap) {
      gap = true;
      EXPECT_EQ(i.file, "vhf.203.dcm");
      EXPECT_NE(i.detail.find("3 slice(s) missing"), std::string::npos) << i.detail;
      EXPECT_NE(i.detail.find("vhf.199.dcm"), std::string::npos) << i.detail;
    }
  EXPECT_TRUE(gap);
}

TEST(VhfKnee, CliInfoNamesTheDefectiveFile) {
  REQUIRE_KNEE();
  auto r = test::runCommand(std::string(OSTEO_CLI) + " info " + kKnee);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("vhf.316.dcm"), std::string::npos);
  EXPECT_NE(r.out.find("defective"), std::string::npos);
  EXPECT_NE(r.out.find("512"), std::string::npos);
}

TEST(VhfKnee, SegmentsTheRightTibiaPlausibly) {
  REQUIRE_KNEE();
  test::TempDir dir;
  auto r = segmentRightTibia(dir, "--report " + dir.file("report.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir.file("report.json"));
  const auto report = nlohmann::json::parse(in);
  const int64_t voxels = report["label_voxels"];
  // A tibia shaft of 26 cm has a volume of the order of 100 cm^3 (1 mm voxels).
  EXPECT_GT(voxels, 40000);
  EXPECT_LT(voxels, 300000);
  EXPECT_LT(report["peak_rss_mb"].get<double>(), 3 * report["scan_int16_mb"].get<double>());
  EXPECT_EQ(report["stages"][1]["stage"], "replace_slices");
  EXPECT_EQ(report["stages"][1]["result"]["replaced"][0], "vhf.316.dcm");
}

TEST(VhfKnee, BothLegsWithoutAnRoiPeakBelowThreeTimesTheGrid) {
  REQUIRE_KNEE();
  test::TempDir dir;
  // Issue 15: the whole 512 x 512 x 350 scan, no ROI, both tibiae and fibulae competing (three
  // bubbles each), 200 iterations. Each front's level set lives in blocks around its band and the
  // fronts share one 16-bit speed: 390 MB measured (it was 5,236 MB with float volumes per front).
  auto r = test::runCommand(std::string(OSTEO_CLI) + " segment " + kKnee + " --out " + dir.file("legs.nii.gz") +
                            " --preset tibia --replace-defective --iterations 200 --report " + dir.file("report.json") +
                            " --bubble 200,282,100,12,6 --bubble 190,277,180,12,6 --bubble 180,270,260,12,6"
                            " --bubble 300,270,60,12,16 --bubble 315,265,150,12,16 --bubble 326,256,250,12,16"
                            " --bubble 189,311,105,4,7 --bubble 177,313,195,4,7 --bubble 167,311,255,4,7"
                            " --bubble 325,294,105,4,17 --bubble 338,295,195,4,17 --bubble 347,293,255,4,17");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir.file("report.json"));
  const auto report = nlohmann::json::parse(in);
  const double peak = report["peak_rss_mb"].get<double>(), grid = report["scan_int16_mb"].get<double>();
  std::printf("whole vhf-knee, four bones: peak %.0f MB = %.2f x the int16 grid (%.0f MB)\n", peak, peak / grid, grid);
  EXPECT_LT(peak, 3 * grid);
  // Each bone plausible: tibiae of the order of 100 cm^3 in the scan, fibulae a sixth of that.
  const auto& perLabel = report["voxels_per_label"];
  for (const char* tibia : {"6", "16"}) {
    EXPECT_GT(perLabel[tibia].get<int64_t>(), 60000) << tibia;
    EXPECT_LT(perLabel[tibia].get<int64_t>(), 300000) << tibia;
  }
  for (const char* fibula : {"7", "17"}) {
    EXPECT_GT(perLabel[fibula].get<int64_t>(), 8000) << fibula;
    EXPECT_LT(perLabel[fibula].get<int64_t>(), 60000) << fibula;
  }
}

TEST(VhfKnee, RightTibiaFromScanToASolvedDeckInOneRecipe) {
  REQUIRE_KNEE();
  test::TempDir dir;
  // The segmentation part of the recipe, as `segment` writes it; then the mesh stages appended.
  auto seg = segmentRightTibia(dir, "--save-recipe " + dir.file("seg.json"));
  ASSERT_EQ(seg.status, 0) << seg.err;
  std::ifstream in(dir.file("seg.json"));
  auto recipe = nlohmann::json::parse(in);
  recipe["stages"].push_back({{"stage", "surface"}, {"params", {{"label", 6}, {"recipe", "sds"}}}});
  recipe["stages"].push_back({{"stage", "tetgen"}, {"params", {{"size_mm", 4.0}}}});
  recipe["stages"].push_back(
      {{"stage", "export"}, {"params", {{"directory", dir.file("deck")}, {"name", "tibia"}, {"formats", {"inp", "vtu"}}}}});
  std::ofstream(dir.file("full.json")) << recipe.dump(2);
  auto run = test::runCommand(std::string(OSTEO_CLI) + " run " + dir.file("full.json") + " --report " + dir.file("report.json"));
  ASSERT_EQ(run.status, 0) << run.err;
  std::ifstream rin(dir.file("report.json"));
  const auto report = nlohmann::json::parse(rin);
  const auto& stages = report["stages"];
  const auto& surface = stages[stages.size() - 3];
  ASSERT_EQ(surface["stage"], "surface");
  EXPECT_TRUE(surface["result"]["validation"]["after"]["watertight"].get<bool>());
  const auto& tet = stages[stages.size() - 2];
  EXPECT_GT(tet["result"]["quality"]["elements"].get<int64_t>(), 10000);
  EXPECT_GT(tet["result"]["quality"]["mean_rho"].get<double>(), 0.5);
  EXPECT_LT(report["total_seconds"].get<double>(), 60.0);
  auto ccx = test::runCommand("cd " + dir.file("deck") + " && ccx -i tibia");
  ASSERT_EQ(ccx.status, 0) << ccx.out;
  EXPECT_NE(ccx.out.find("Job finished"), std::string::npos);
}
