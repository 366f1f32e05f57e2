// FE-ready meshes of real bones (label realdata): every bone of the two TotalSegmentator scans from
// their reference labels (thin, irregular and touching: clavicles, scapulae, skull, vertebrae, ribs)
// and every bone of both legs of vhf-knee (femur condyles, patellae, tibiae, fibulae), segmented here
// with the presets, through SMOOTH, SDS and SQCS, TetGen and the sliver removal.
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
#include "RealData.h"
#include "TempDir.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

using test::kData;
using test::kSeg;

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

// The bones of both legs of vhf-knee, segmented with their presets (voxel indices; the scan's last
// slice, 349, is at the knee). The ROIs stop short of the joints where the bones are not yet kept
// apart (issue 14): the fibulae between the tibiofibular joints, the femurs' condyles above the
// tibial plateau (the scan ends 12 slices above it). The femur preset's Gaussian (sigma 2 mm) and
// median (7) blur the cartilage between femur and tibia until the contour crosses the joint, so the
// femurs are segmented without those two filters.
struct KneeBone {
  const char* name;
  const char* preset;
  const char* roi;
  std::vector<const char*> bubbles;
  int iterations;
  bool unblurred;
};

const std::vector<KneeBone> kKneeBones = {
    {"right_tibia", "tibia", "80,170,0,279,369,349", {"200,282,100,12", "190,277,180,12", "180,270,260,12"}, 200, false},
    {"left_tibia", "tibia", "250,220,0,370,320,349", {"300,270,60,12", "315,265,150,12", "326,256,250,12"}, 200, false},
    {"right_fibula", "fibula", "140,285,40,220,335,295",
     {"193,309,45,4", "192,310,75,4", "189,311,105,4", "186,312,135,4", "182,313,165,4", "177,313,195,4", "172,312,225,4",
      "167,311,255,4", "161,309,285,4"}, 300, false},
    {"left_fibula", "fibula", "295,270,40,375,320,295",
     {"318,292,45,4", "321,293,75,4", "325,294,105,4", "329,295,135,4", "333,295,165,4", "338,295,195,4", "342,294,225,4",
      "347,293,255,4", "351,292,285,4"}, 300, false},
    {"right_femur", "femur", "130,215,334,240,310,349", {"183,264,345,4", "200,262,345,4"}, 200, true},
    {"left_femur", "femur", "270,215,334,380,310,349", {"305,250,347,4", "347,253,347,4"}, 200, true},
    {"right_patella", "patella", "140,200,330,190,240,349", {"163,222,345,3"}, 300, false},
    {"left_patella", "patella", "320,195,330,360,230,349", {"338,210,347,2"}, 300, false},
};

void PrintTo(const KneeBone& b, std::ostream* os) { *os << b.name; }

class VhfKneeBone : public testing::TestWithParam<KneeBone> {};

TEST_P(VhfKneeBone, ThroughTheThreeRecipesToSolvedDecks) {
  const std::string knee = kData + "/vhf-knee";
  REQUIRE_DATA(knee);
  const KneeBone& bone = GetParam();
  test::TempDir dir;
  std::ifstream presetFile(std::string(OSTEO_PRESETS) + "/" + bone.preset + ".json");
  auto recipe = nlohmann::json::parse(presetFile);
  if (bone.unblurred) {
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& s : recipe.at("stages"))
      if (s.at("stage") != "gaussian" && s.at("stage") != "median") kept.push_back(s);
    recipe["stages"] = kept;
  }
  std::ofstream(dir.file("recipe.json")) << recipe.dump(1);
  const int label = recipe.at("label").at("value");
  std::string args = "segment " + knee + " --out " + dir.file("labels.nii.gz") + " --recipe " + dir.file("recipe.json") +
                     " --replace-defective --roi " + bone.roi + " --iterations " + std::to_string(bone.iterations);
  for (const char* b : bone.bubbles) args += std::string(" --bubble ") + b;
  auto seg = test::cli(args);
  ASSERT_EQ(seg.status, 0) << seg.err;
  for (const std::string surface : {"smooth", "sds", "sqcs"}) {
    const std::string out = dir.file(surface);
    auto r = test::cli("mesh " + dir.file("labels.nii.gz") + " --out " + out + " --label " + std::to_string(label) +
                       " --surface " + surface + " --tet-size 2 --formats inp --name bone --report " + dir.file(surface + ".json"));
    ASSERT_EQ(r.status, 0) << surface << ": " << r.err;
    checkBodies(std::string("vhf-knee ") + bone.name, surface, readJson(dir.file(surface + ".json")));
    auto ccx = test::runCommand("cd " + out + " && ccx -i bone");
    ASSERT_EQ(ccx.status, 0) << ccx.out;
    EXPECT_GT(test::maxDisplacement(out + "/bone.dat"), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(RealMesh, VhfKneeBone, testing::ValuesIn(kKneeBones),
                         [](const testing::TestParamInfo<KneeBone>& info) { return std::string(info.param.name); });
