// FE-ready meshes of real bones (label realdata): every bone of the two TotalSegmentator scans from
// their reference labels (thin, irregular and touching: clavicles, scapulae, skull, vertebrae, ribs)
// and the vhf-knee right tibia, through SMOOTH, SDS and SQCS, TetGen and the sliver removal.
// Asserted per bone: watertight surfaces the referee (tetgen -d) agrees do not intersect, bodies
// that do not overlap, the volume within 1 % of the label's voxels and 95 % of the surface within a
// voxel of the iso-surface (SMOOTH, SDS), minimum dihedral >= 10 deg and rho >= 0.15; decks that
// CalculiX solves. They skip, saying why, only when ../shared/data is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "CalculixDat.h"
#include "TempDir.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

const std::string kData = OSTEO_DATA;
const std::string kSeg = kData + "/totalseg-neck-shoulder";

#define REQUIRE_DATA(folder) \
  if (!fs::is_directory(folder)) GTEST_SKIP() << folder << " is absent: realdata tests need ../shared/data"

struct Body {
  int label = 0;
  nlohmann::json surface, tets;
};

std::vector<Body> bodiesOf(const nlohmann::json& report) {
  nlohmann::json surface, tets;
  for (const auto& s : report.at("stages")) {
    if (s.at("stage") == "surface") surface = s.at("result");
    if (s.at("stage") == "tetgen") tets = s.at("result");
  }
  std::vector<Body> out;
  if (!surface.contains("bodies")) return {{0, surface, tets}};
  for (size_t i = 0; i < surface.at("bodies").size(); ++i)
    out.push_back({surface["bodies"][i].at("label").get<int>(), surface["bodies"][i], tets.at("bodies")[i]});
  return out;
}

void checkBodies(const std::string& scan, const std::string& recipe, const nlohmann::json& report) {
  for (const auto& b : bodiesOf(report)) {
    SCOPED_TRACE(scan + " label " + std::to_string(b.label) + " " + recipe);
    const auto& s = b.surface;
    EXPECT_TRUE(s.at("validation").at("after").at("watertight").get<bool>());
    EXPECT_EQ(s.at("validation").at("after").at("self_intersections").get<int64_t>(), 0);
    if (recipe != "sqcs") {
      EXPECT_LE(std::abs(s.at("volume_error_percent").get<double>()), 1.0);
      EXPECT_LE(s.at("p95_distance_voxels").get<double>(), 1.0);
    }
    const auto& im = b.tets.at("improvement");
    const double dih = im.at("after").at("min_dihedral_deg"), rho = im.at("after").at("min_rho");
    std::printf("%s label %2d %-6s volume %+6.2f %% (kept %5.1f %%) p95 %.2f voxels  tets %7lld  dihedral %5.2f -> %5.2f  rho "
                "%.3f -> %.3f  (%.2f s)\n",
                scan.c_str(), b.label, recipe.c_str(), s.at("volume_error_percent").get<double>(),
                s.at("kept_percent").get<double>(), s.at("p95_distance_voxels").get<double>(),
                (long long)im.at("after").at("elements").get<int64_t>(), im.at("before").at("min_dihedral_deg").get<double>(),
                dih, im.at("before").at("min_rho").get<double>(), rho, im.at("seconds").get<double>());
    EXPECT_GE(dih, 10.0);
    EXPECT_GE(rho, 0.15);
  }
}

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(RealMesh, EveryTotalSegmentatorBoneThroughTheThreeRecipes) {
  REQUIRE_DATA(kSeg);
  for (const std::string scan : {"s0002", "s0003"})
    for (const std::string recipe : {"smooth", "sds", "sqcs"}) {
      test::TempDir dir;
      auto r = test::cli("mesh " + kSeg + "/" + scan + "-bones.nii.gz --out " + dir.file("out") + " --all-labels --surface " + recipe +
                         " --tet-size 2 --formats ply --report " + dir.file("report.json"));
      ASSERT_EQ(r.status, 0) << scan << " " << recipe << ": " << r.err;
      const auto report = readJson(dir.file("report.json"));
      checkBodies(scan, recipe, report);
      // The referee on all the bodies together: no surface crosses itself or another.
      auto referee = test::runCommand("cd " + dir.file("out") + " && tetgen -d bones.ply");
      EXPECT_NE(referee.out.find("No faces are intersecting"), std::string::npos) << scan << " " << recipe;
    }
}

TEST(RealMesh, TouchingBonesMakeOneDeckCalculixSolves) {
  REQUIRE_DATA(kSeg);
  test::TempDir dir;
  // Both clavicles and scapulae (they touch at the acromioclavicular joints) and C1-C3 (stacked).
  auto r = test::cli("mesh " + kSeg + "/s0003-bones.nii.gz --out " + dir.file("deck") +
                     " --label 1,2,3,4,8,9,10 --surface sds --tet-size 3 --formats inp,stl --report " + dir.file("report.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = readJson(dir.file("report.json"));
  const auto bodies = bodiesOf(report);
  ASSERT_EQ(bodies.size(), 7u);
  for (const auto& s : report.at("stages"))
    if (s.at("stage") == "surface") EXPECT_EQ(s.at("result").at("crossings_between_bodies").get<int64_t>(), 0);
  std::ifstream deck(dir.file("deck/bones.inp"));
  std::string text((std::istreambuf_iterator<char>(deck)), {});
  auto count = [&](const std::string& what) {
    int n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("*MATERIAL"), 7);            // one per bone
  EXPECT_EQ(count("*NSET, NSET=N") - 2, 7);   // a node set per bone, beside NFIXED and NLOAD
  auto ccx = test::runCommand("cd " + dir.file("deck") + " && ccx -i bones");
  ASSERT_EQ(ccx.status, 0) << ccx.out;
  EXPECT_NE(ccx.out.find("Job finished"), std::string::npos);
  EXPECT_GT(test::maxDisplacement(dir.file("deck/bones.dat")), 0.0);
}

TEST(RealMesh, VhfKneeRightTibiaThroughTheThreeRecipesToSolvedDecks) {
  const std::string knee = kData + "/vhf-knee";
  REQUIRE_DATA(knee);
  test::TempDir dir;
  auto seg = test::cli("segment " + knee + " --out " + dir.file("tibia.nii.gz") +
                       " --preset tibia --replace-defective --roi 80,170,0,279,369,349"
                       " --bubble 200,282,100,12 --bubble 190,277,180,12 --bubble 180,270,260,12 --iterations 200");
  ASSERT_EQ(seg.status, 0) << seg.err;
  for (const std::string recipe : {"smooth", "sds", "sqcs"}) {
    const std::string out = dir.file(recipe);
    auto r = test::cli("mesh " + dir.file("tibia.nii.gz") + " --out " + out + " --label 6 --surface " + recipe +
                       " --tet-size 2 --formats inp --report " + dir.file(recipe + ".json"));
    ASSERT_EQ(r.status, 0) << recipe << ": " << r.err;
    checkBodies("vhf-knee", recipe, readJson(dir.file(recipe + ".json")));
    auto ccx = test::runCommand("cd " + out + " && ccx -i tibia");
    ASSERT_EQ(ccx.status, 0) << ccx.out;
    EXPECT_GT(test::maxDisplacement(out + "/tibia.dat"), 0.0);
  }
}
