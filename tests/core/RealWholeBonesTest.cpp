// Whole bones, several in one run, on real CTs (label realdata): the TotalSegmentator neck-and-shoulder
// scans against their expert whole-bone labels (Dice per bone, every bone printed), and the
// vhf-knee's distal femur, patella, tibia and fibula as separate bones of one run. They skip, saying
// why, only when ../shared/data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "ClicksInParts.h"
#include "RealData.h"
#include "TempDir.h"
#include "base/VecMath.h"
#include "image/DistanceTransform.h"
#include "io/LabelMapFile.h"
#include "pipeline/SegmentPipeline.h"
#include "segmentation/LabelTable.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

using test::kData;
using test::kSeg;

struct BoneFigure {
  std::string name;
  double dice;
  int64_t voxels, reference;
};

// Segments every bone of scan `id` in one run of the neck-shoulder preset, seeded inside each
// reference bone, into dir/bones.nii.gz, and returns each bone's Dice against the reference.
std::map<std::string, BoneFigure> segmentNeck(const std::string& id, const test::TempDir& dir, double* seconds) {
  auto ref = io::readLabelMap(kSeg + "/" + id + "-bones.nii.gz");
  EXPECT_TRUE(ref) << ref.error().message;
  if (!ref) return {};
  auto r = test::runCommand(std::string(OSTEO_CLI) + " segment " + kSeg + "/" + id + "-ct.nii.gz --preset neck-shoulder" +
                            test::bubbleArgs(test::bubblesInParts(ref->labels, 3)) + " --out " + dir.file("bones.nii.gz") + " --report " +
                            dir.file("report.json") + " --truth " + kSeg + "/" + id + "-bones.nii.gz");
  EXPECT_EQ(r.status, 0) << r.err;
  if (r.status != 0) return {};
  EXPECT_NE(r.out.find(" label voxels in "), std::string::npos) << r.out;  // every bone counted, not C2's alone
  const size_t steps = r.out.find("Dice per label after each stage");  // each bone before and after each step
  EXPECT_NE(steps, std::string::npos) << r.out;
  if (steps != std::string::npos) std::printf("%s %s", id.c_str(), r.out.substr(steps, r.out.find("wrote ", steps) - steps).c_str());
  std::ifstream rin(dir.file("report.json"));
  *seconds = nlohmann::json::parse(rin)["total_seconds"].get<double>();
  auto ours = io::readLabelMap(dir.file("bones.nii.gz"));
  EXPECT_TRUE(ours);
  auto overlaps = pipeline::dicePerLabel(ours->labels, ref->labels);
  EXPECT_TRUE(overlaps);
  std::map<std::string, BoneFigure> out;
  for (const auto& o : *overlaps) {
    const std::string name = segmentation::nameOf(o.label, ref->table, {});  // the dataset's names, from its list
    out[name] = {name, o.dice(), o.voxelsA, o.voxelsB};
    std::printf("%s %-16s Dice %.3f  (%lld voxels, reference %lld)\n", id.c_str(), name.c_str(), o.dice(),
                static_cast<long long>(o.voxelsA), static_cast<long long>(o.voxelsB));
  }
  return out;
}

// How whole a bone's top cross-sections are: in each axial slice from `top` down, `slices` of them,
// the label closed by a disc of `radiusMm` with its holes filled is the section, and the figure is the
// labelled fraction of all of them (1 = solid; a plateau whose side the segmentation left open is hollow).
double topSectionsLabelled(const image::LabelVolume& l, uint8_t v, int64_t top, int64_t slices, double radiusMm) {
  const Index3 d = l.geom.dims;
  const Index3 plane{d[0], d[1], 1};
  int64_t labelled = 0, section = 0;
  for (int64_t k = std::max<int64_t>(0, top - slices + 1); k <= top; ++k) {
    std::vector<uint8_t> in(size_t(d[0] * d[1]));
    for (int64_t o = 0; o < d[0] * d[1]; ++o) in[size_t(o)] = l.data[size_t(o + k * d[0] * d[1])] == v;
    std::vector<uint8_t> closed = in;
    image::closeMm(closed, plane, l.geom.spacing, radiusMm);
    std::vector<uint8_t> outside(in.size(), 0);  // reached from the slice's edge around the closed label
    std::vector<int64_t> stack;
    auto reach = [&](int64_t i, int64_t j) {
      const int64_t o = i + d[0] * j;
      if (i < 0 || j < 0 || i >= d[0] || j >= d[1] || outside[size_t(o)] || closed[size_t(o)]) return;
      outside[size_t(o)] = 1;
      stack.push_back(o);
    };
    for (int64_t i = 0; i < d[0]; ++i) reach(i, 0), reach(i, d[1] - 1);
    for (int64_t j = 0; j < d[1]; ++j) reach(0, j), reach(d[0] - 1, j);
    while (!stack.empty()) {
      const int64_t o = stack.back();
      stack.pop_back();
      const int64_t i = o % d[0], j = o / d[0];
      reach(i - 1, j), reach(i + 1, j), reach(i, j - 1), reach(i, j + 1);
    }
    for (size_t o = 0; o < in.size(); ++o) {
      labelled += in[o];
      section += !outside[o];
    }
  }
  return section ? double(labelled) / double(section) : 0;
}

}  // namespace

TEST(TotalSegNeck, EveryBoneInOneRunDicePerBone) {
  REQUIRE_DATA(kSeg);
  for (const std::string id : {"s0002", "s0003"}) {
    double seconds = 0;
    test::TempDir dir;
    const auto bones = segmentNeck(id, dir, &seconds);
    std::printf("%s: %zu bones in %.1f s\n", id.c_str(), bones.size(), seconds);
    ASSERT_FALSE(bones.empty());
    // Reached: the clavicles, s0002's left scapula (0.857) and C2-C6 (0.859-0.936; 0.798-0.873 before
    // the vertebrae's second trim, against the tissues), s0003's right scapula (0.859) and its C2-C7
    // (0.868-0.922; 0.917-0.938 before it). Not reached: s0002's C7 (0.833), its right scapula (0.833)
    // and s0003's left (0.845; 0.837 on the scan mirrored left to right, the solver's order of
    // near-ties). With bubbles at the deepest voxels 25 mm apart instead of one in each
    // part, s0002's C2-C7 were 0.635-0.827 and s0003's C7 0.827. These floors keep what is reached.
    // Why the three are not: s0002's scapulae each reach into bone at the scan's bottom edge (above
    // 200 HU, touching no reference bone but that scapula) which the reference leaves unlabelled, 823
    // of the right one's voxels (scored without it, 0.933 and the left 0.938); s0003's left scapula's
    // blade, where the field of view cuts it, is ours column by column where it reads above the
    // preset's 180 HU, and the reference's 1.5 times as wide there; T1 takes s0002's C7's inferior
    // articular processes (198 voxels) where the facet joint shows no valley.
    const std::set<std::string> reached =
        id == "s0002" ? std::set<std::string>{"clavicula_left", "clavicula_right", "scapula_left", "vertebrae_C2",
                                              "vertebrae_C3", "vertebrae_C4", "vertebrae_C5", "vertebrae_C6"}
                      : std::set<std::string>{"clavicula_left", "clavicula_right", "scapula_right", "vertebrae_C2",
                                              "vertebrae_C3", "vertebrae_C4", "vertebrae_C5", "vertebrae_C6", "vertebrae_C7"};
    for (const char* b : {"clavicula_left", "clavicula_right", "scapula_left", "scapula_right", "vertebrae_C2",
                          "vertebrae_C3", "vertebrae_C4", "vertebrae_C5", "vertebrae_C6", "vertebrae_C7"})
      EXPECT_GE(bones.at(b).dice, reached.count(b) ? 0.85 : 0.78) << id << " " << b;
  }
}

// Our own label maps are harder to mesh than the references: they carry tunnels a voxel or two wide
// and voxels touching only diagonally (s0002's skull 27 handles, s0003's C1 24), each a handle that
// smoothing pinches below the remeshing's finest edge; the remeshed surface folded there, the
// irregular decimated surface went to TetGen, and 3 of the 40 bodies ended below the FE-ready bounds
// (s0003's C1 at rho 0.054, its C4 at 6.71 degrees, s0002's skull at 9.81). Every bone of both
// scans, meshed as the bodies of one deck: no remeshing falls back, every body FE-ready.
TEST(TotalSegNeck, OurOwnSegmentationsMeshFeReadyBodyByBody) {
  REQUIRE_DATA(kSeg);
  for (const std::string id : {"s0002", "s0003"}) {
    SCOPED_TRACE(id);
    test::TempDir dir;
    double seconds = 0;
    ASSERT_FALSE(segmentNeck(id, dir, &seconds).empty());
    auto r = test::cli("mesh " + dir.file("bones.nii.gz") + " --out " + dir.file("mesh") +
                       " --all-labels --surface sds --formats vtu --report " + dir.file("mesh.json"));
    ASSERT_EQ(r.status, 0) << r.err;
    std::printf("%s", r.err.c_str());
    EXPECT_EQ(r.err.find("warning"), std::string::npos);
    std::ifstream in(dir.file("mesh.json"));
    const auto report = nlohmann::json::parse(in);
    int bodies = 0, surfaces = 0;
    for (const auto& s : report["stages"]) {
      if (s["stage"] == "surface")
        for (const auto& body : s["result"]["bodies"]) {
          ++surfaces;
          EXPECT_FALSE(body["remesh"]["fell_back"].get<bool>()) << body["label"];
        }
      if (s["stage"] == "tetgen")
        for (const auto& body : s["result"]["bodies"]) {
          ++bodies;
          const auto& q = body["quality"];
          std::printf("%s label %d: min dihedral %.2f deg, rho min %.3f, %lld elements below the FE-ready bounds\n",
                      id.c_str(), body["label"].get<int>(), q["min_dihedral_deg"].get<double>(),
                      q["min_rho"].get<double>(), (long long)q["below_fe_ready"].get<int64_t>());
          EXPECT_EQ(q["below_fe_ready"].get<int64_t>(), 0) << body["label"];
        }
    }
    EXPECT_EQ(bodies, id == "s0002" ? 18 : 22);
    EXPECT_EQ(surfaces, bodies);
  }
}

TEST(VhfKneeWholeBones, FemurPatellaTibiaAndFibulaAsSeparateBonesInOneRun) {
  const std::string knee = kData + "/vhf-knee";
  REQUIRE_DATA(knee);
  // Each leg in a run of its own, run until the fronts stand (1,000 iterations: at 500 the tibia's
  // front has not yet reached the top of its plateau). Bubbles read off the slices: the femoral
  // condyles (4) and the patella (5) in the top slices, the tibia (6) along its shaft and in its
  // plateau, the fibula (7) along its shaft.
  struct Leg {
    const char* name;
    const char* roi;
    const char* bubbles;
    int64_t patellaAtLeast;  // the scan cuts the patellae a few slices down, the left one nearer its tip
    int64_t tibiaTopBelow;   // the left tibia's intercondylar eminence rises to the scan's top slice
  };
  for (const Leg& leg :
       {Leg{"right", "80,170,0,279,369,349",
            " --bubble 200,282,100,12,6 --bubble 190,277,180,12,6 --bubble 180,270,260,12,6"
            " --bubble 182,272,320,6,6 --bubble 178,313,150,3,7 --bubble 163,309,250,3,7"
            " --bubble 180,261,346,3,4 --bubble 162,220,346,2,5",
            500, 347},
        Leg{"left", "230,150,0,429,369,349",
            " --bubble 309,270,100,12,6 --bubble 319,263,180,12,6 --bubble 328,256,260,12,6"
            " --bubble 320,262,320,6,6 --bubble 326,294,150,3,7 --bubble 345,294,250,3,7"
            " --bubble 307,251,346,3,4 --bubble 345,253,346,3,4 --bubble 338,210,346,2,5",
            300, 350}}) {
    SCOPED_TRACE(leg.name);
    test::TempDir dir;
    auto r = test::runCommand(std::string(OSTEO_CLI) + " segment " + knee + " --preset tibia --replace-defective --roi " +
                              leg.roi + " --iterations 1000" + leg.bubbles + " --out " + dir.file("bones.nii.gz"));
    ASSERT_EQ(r.status, 0) << r.err;
    auto map = io::readLabelMap(dir.file("bones.nii.gz"));
    ASSERT_TRUE(map);
    const auto& l = map->labels;
    const Index3 d = l.geom.dims;
    std::array<int64_t, 256> n{};
    std::array<int64_t, 256> top{}, bottom{};
    bottom.fill(d[2]);
    int64_t femurTibiaFaces = 0;
    for (int64_t k = 0; k < d[2]; ++k)
      for (int64_t j = 0; j < d[1]; ++j)
        for (int64_t i = 0; i < d[0]; ++i) {
          const uint8_t v = l.at(i, j, k);
          ++n[v];
          top[v] = std::max(top[v], k);
          bottom[v] = std::min(bottom[v], k);
          if (k + 1 < d[2] && ((v == 4 && l.at(i, j, k + 1) == 6) || (v == 6 && l.at(i, j, k + 1) == 4))) ++femurTibiaFaces;
        }
    std::printf("%s leg: femur %lld voxels (slices %lld-%lld), patella %lld, tibia %lld (slices %lld-%lld), fibula %lld; "
                "femur-tibia faces %lld\n",
                leg.name, (long long)n[4], (long long)bottom[4], (long long)top[4], (long long)n[5], (long long)n[6],
                (long long)bottom[6], (long long)top[6], (long long)n[7], (long long)femurTibiaFaces);
    // 1 mm voxels: the scan cuts the femur and patella a few slices above the joint.
    EXPECT_GT(n[4], 5000);
    EXPECT_LT(n[4], 60000);
    EXPECT_GT(n[5], leg.patellaAtLeast);
    EXPECT_LT(n[5], 10000);
    EXPECT_GT(n[6], 100000);
    EXPECT_LT(n[6], 400000);
    EXPECT_GT(n[7], 8000);
    EXPECT_LT(n[7], 80000);
    EXPECT_GE(bottom[4], 330);  // the femur stays above the joint line (about slice 338)...
    EXPECT_GE(top[6], 330);     // ...the tibia reaches its plateau and does not climb into the femur
    EXPECT_LT(top[6], leg.tibiaTopBelow);
    EXPECT_EQ(femurTibiaFaces, 0);  // separate bodies: no face shared across the joint
    // The whole proximal tibia: its plateau's side, one or two voxels of cortex by the fibula's head,
    // which the snake leaves out, closed by solidify's rim (without it 0.807 right, 0.912 left).
    const double whole = topSectionsLabelled(l, 6, top[6], 37, 10.0);
    std::printf("%s tibia: %.3f of its top 37 cross-sections labelled\n", leg.name, whole);
    EXPECT_GE(whole, 0.95);

    // Suggested bubbles, no click: one bone each (the bright voxels split where they narrow), each
    // its own label. The bones named by the run above.
    auto s = test::runCommand(std::string(OSTEO_CLI) + " segment " + knee + " --preset tibia --replace-defective --roi " + leg.roi +
                              " --set 'region_competition.bubbles=[]' --auto-bubbles --iterations 1 --out " +
                              dir.file("suggested.nii.gz") + " --report " + dir.file("suggested.json"));
    ASSERT_EQ(s.status, 0) << s.err;
    std::ifstream in(dir.file("suggested.json"));
    const auto report = nlohmann::json::parse(in);
    std::map<int, std::set<int>> bonesOf, labelsIn;  // a label's bones, a bone's labels
    size_t suggested = 0;
    for (const auto& stage : report["stages"])
      if (stage["stage"] == "suggest_bubbles")
        for (const auto& b : stage["result"]["bubbles"]) {
          const int bone = l.at(b[0].get<int64_t>(), b[1].get<int64_t>(), b[2].get<int64_t>());
          if (bone) bonesOf[b[4].get<int>()].insert(bone);
          labelsIn[bone].insert(b[4].get<int>());
          ++suggested;
        }
    std::array<size_t, 256> inBone{};
    for (const auto& [bone, labels] : labelsIn) inBone[size_t(bone)] = labels.size();
    std::printf("%s leg: %zu bubbles suggested, labels in the femur %zu, patella %zu, tibia %zu, fibula %zu, elsewhere %zu\n",
                leg.name, suggested, inBone[4], inBone[5], inBone[6], inBone[7], inBone[0]);
    for (const auto& [label, bones] : bonesOf) EXPECT_EQ(bones.size(), 1u) << "label " << label << " in two bones";
    for (int bone : {4, 6, 7}) {
      EXPECT_GE(inBone[size_t(bone)], 1u) << bone;
      EXPECT_LE(inBone[size_t(bone)], 2u) << bone;
    }
    if (n[5] > 1000) EXPECT_EQ(inBone[5], 1u);  // a patella of 1,000 mm^3 (the left one: the scan keeps its tip)
  }
}
