// The exported files read by their real readers: CalculiX solves the .inp, gmsh and meshio read the
// .msh, meshio reads the .vtu; plus the mesh command's bad-input cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "CalculixDat.h"
#include "TempDir.h"
#include "export/Provenance.h"
#include "export/SurfaceWriters.h"
#include "io/LabelMapFile.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

using test::cli;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class MeshExport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir;
    ASSERT_EQ(cli("phantom --out " + dir_->path().string()).status, 0);
    // The truth's tibia as the label map to mesh (fast, and its geometry is known).
    auto truth = io::readLabelMap(dir_->file("phantom-truth.nii.gz"));
    ASSERT_TRUE(truth);
    for (auto& v : truth->labels.data) v = v == 6 ? 6 : 0;
    truth->table.labels.resize(1);
    ASSERT_TRUE(io::writeLabelMap(*truth, dir_->file("tibia.nii.gz")));
    auto r = cli("mesh " + dir_->file("tibia.nii.gz") + " --out " + dir_->file("out") +
                 " --tet-size 3 --formats inp,msh,msh22,vtu,stl,stl_ascii,ply,obj --report " + dir_->file("mesh.json"));
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string file(const std::string& n) { return dir_->file(n); }
  static test::TempDir* dir_;
};
test::TempDir* MeshExport::dir_ = nullptr;

}  // namespace

TEST_F(MeshExport, ReportHasStagesValidationAndQuality) {
  std::ifstream in(file("mesh.json"));
  const auto rep = nlohmann::json::parse(in);
  const auto& stages = rep["stages"];
  ASSERT_EQ(stages.size(), 4u);  // read_labels, surface, tetgen, export
  EXPECT_EQ(stages[1]["result"]["stages"].size(), 5u);
  EXPECT_TRUE(stages[1]["result"]["validation"]["after"]["watertight"].get<bool>());
  const auto& q = stages[2]["result"]["quality"];
  EXPECT_GT(q["elements"].get<int64_t>(), 1000);
  EXPECT_GT(q["mean_rho"].get<double>(), 0.5);
  EXPECT_EQ(q["rho_histogram_0_1_20_bins"].size(), 20u);
  for (const auto& s : stages) EXPECT_GT(s["peak_rss_mb"].get<double>(), 0);
}

TEST_F(MeshExport, CalculixSolvesTheDeckWithNonZeroDisplacement) {
  const std::string deck = file("out/tibia.inp");
  const std::string text = slurp(deck);
  EXPECT_NE(text.find("** Written by OsteoMesh"), std::string::npos);
  EXPECT_NE(text.find("** Libraries: ITK"), std::string::npos);
  EXPECT_NE(text.find("** Recipe: {"), std::string::npos);
  EXPECT_NE(text.find("*ELSET, ELSET=TIBIA"), std::string::npos);
  EXPECT_NE(text.find("*SURFACE, NAME=OUTER"), std::string::npos);
  auto r = test::runCommand("cd " + file("out") + " && ccx -i tibia");
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("Job finished"), std::string::npos) << r.out;
  const double u = test::maxDisplacement(file("out/tibia.dat"));
  EXPECT_GT(u, 1e-6);
  EXPECT_LT(u, 10.0);  // 1 kN on a bone-sized cylinder of cortical stiffness: well under a millimetre
}

TEST_F(MeshExport, GmshReadsBothMshVersions) {
  for (const char* f : {"out/tibia.msh", "out/tibia-v22.msh"}) {
    auto r = test::runCommand("gmsh -check " + file(f));
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.out.find("Error"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" elements"), std::string::npos) << r.out;
  }
}

TEST_F(MeshExport, MeshioReadsMshVtuInpAndSurfaces) {
  const std::string script =
      "import meshio,sys\n"
      "for f in sys.argv[1:]:\n"
      "    m = meshio.read(f)\n"
      "    n = sum(len(c.data) for c in m.cells)\n"
      "    print(f.split('/')[-1], len(m.points), n, ' '.join(sorted(m.cell_data)))\n";
  std::ofstream(file("read.py")) << script;
  auto r = test::runCommand("/usr/bin/python3 " + file("read.py") + " " + file("out/tibia.msh") + " " +
                            file("out/tibia-v22.msh") + " " + file("out/tibia.vtu") + " " + file("out/tibia.inp") + " " +
                            file("out/tibia.stl") + " " + file("out/tibia-ascii.stl") + " " + file("out/tibia.ply") + " " +
                            file("out/tibia.obj"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::string name, rest;
  int64_t points, cells;
  std::map<std::string, int64_t> counts;
  while (lines >> name >> points >> cells) {
    std::getline(lines, rest);
    counts[name] = cells;
    if (name == "tibia.vtu") {
      EXPECT_NE(rest.find("rho"), std::string::npos);
      EXPECT_NE(rest.find("material"), std::string::npos);
    }
  }
  ASSERT_EQ(counts.size(), 8u) << r.out;
  EXPECT_EQ(counts["tibia.msh"], counts["tibia.vtu"]);
  EXPECT_EQ(counts["tibia.inp"], counts["tibia.vtu"]);
  EXPECT_EQ(counts["tibia.msh"], counts["tibia-v22.msh"]);
  EXPECT_EQ(counts["tibia.stl"], counts["tibia.ply"]);
  EXPECT_EQ(counts["tibia.stl"], counts["tibia-ascii.stl"]);
}

TEST_F(MeshExport, HuMappedMaterialsBinTheScan) {
  auto r = cli("mesh " + file("tibia.nii.gz") + " --out " + file("hu") + " --formats inp --materials hu --scan " +
               file("phantom.nii.gz") + " --report " + file("hu.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(file("hu.json"));
  const auto rep = nlohmann::json::parse(in);
  EXPECT_GT(rep["stages"][3]["result"]["files"][0]["materials"].get<int64_t>(), 3);
  auto solved = test::runCommand("cd " + file("hu") + " && ccx -i tibia");
  EXPECT_EQ(solved.status, 0) << solved.out;
}

TEST_F(MeshExport, AbsentLabelIsExitStatus2WithNoFile) {
  auto r = cli("mesh " + file("tibia.nii.gz") + " --out " + file("none") + " --label 7");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("label 7"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(file("none")) || fs::is_empty(file("none")));
  auto bad = cli("mesh " + file("tibia.nii.gz") + " --out " + file("none") + " --surface cubes");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("cubes"), std::string::npos);
}

TEST_F(MeshExport, QuadraticC3D10DeckSolves) {
  auto r = cli("mesh " + file("tibia.nii.gz") + " --out " + file("quad") + " --tet-size 5 --formats inp --quadratic");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(slurp(file("quad/tibia.inp")).find("TYPE=C3D10"), std::string::npos);
  auto solved = test::runCommand("cd " + file("quad") + " && ccx -i tibia");
  ASSERT_EQ(solved.status, 0) << solved.out;
  EXPECT_GT(test::maxDisplacement(file("quad/tibia.dat")), 1e-6);
}

// A bone the scan's edge cut in two is two pieces in the label map: both are meshed (a speck is left
// out), each piece of the deck is held and loaded at its own ends so that none floats free, and
// CalculiX solves it. With the pieces' minimum above the smaller piece, the command line says how
// much of the label the mesh leaves out.
TEST_F(MeshExport, ABoneCutInTwoIsMeshedWholeAndEachPieceIsHeldAndLoaded) {
  auto map = io::readLabelMap(file("tibia.nii.gz"));
  ASSERT_TRUE(map);
  auto& l = map->labels;
  const Index3 n = l.geom.dims;
  int64_t lo = n[2], hi = -1;
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t o = 0; o < n[0] * n[1]; ++o)
      if (l.data[size_t(o + k * n[0] * n[1])]) lo = std::min(lo, k), hi = std::max(hi, k);
  const int64_t cut = lo + (hi - lo) / 3;
  for (int64_t k = cut - 1; k <= cut + 1; ++k)
    std::fill_n(l.data.begin() + k * n[0] * n[1], n[0] * n[1], uint8_t(0));
  for (int64_t k = 1; k <= 2; ++k)  // a speck of two by two by two voxels in a corner
    for (int64_t j = 1; j <= 2; ++j)
      for (int64_t i = 1; i <= 2; ++i) l.at(i, j, k) = 6;
  ASSERT_TRUE(io::writeLabelMap(*map, file("cut.nii.gz")));
  auto r = cli("mesh " + file("cut.nii.gz") + " --out " + file("cut") + " --tet-size 4 --formats inp --report " +
               file("cut.json"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("(2 pieces, "), std::string::npos) << r.out;
  std::ifstream in(file("cut.json"));
  const auto surface = nlohmann::json::parse(in)["stages"][1]["result"];
  EXPECT_EQ(surface["pieces"], 2);
  EXPECT_GT(surface["kept_percent"].get<double>(), 99.0);
  EXPECT_LT(surface["kept_percent"].get<double>(), 100.0);  // the speck
  EXPECT_TRUE(surface["validation"]["after"]["watertight"].get<bool>());
  // Each piece has fixed nodes: the deck's fixed set reaches both sides of the cut.
  const std::string deck = slurp(file("cut/tibia.inp"));
  std::map<int64_t, double> z;
  {
    std::istringstream nodes(deck.substr(deck.find("*NODE")));
    std::string line;
    std::getline(nodes, line);
    while (std::getline(nodes, line) && line[0] != '*') {
      int64_t id;
      double x, y, zz;
      char c;
      std::istringstream(line) >> id >> c >> x >> c >> y >> c >> zz;
      z[id] = zz;
    }
  }
  const double cutZ = l.geom.origin[2] + double(cut) * l.geom.spacing[2];  // axis-aligned phantom
  bool below = false, above = false;
  std::istringstream fixed(deck.substr(deck.find("*NSET, NSET=NFIXED")));
  std::string line;
  std::getline(fixed, line);
  while (std::getline(fixed, line) && line[0] != '*') {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ids(line);
    for (int64_t id; ids >> id;) (z.at(id) < cutZ ? below : above) = true;
  }
  EXPECT_TRUE(below);
  EXPECT_TRUE(above);
  auto solved = test::runCommand("cd " + file("cut") + " && ccx -i tibia");
  ASSERT_EQ(solved.status, 0) << solved.out;
  const double u = test::maxDisplacement(file("cut/tibia.dat"));
  EXPECT_GT(u, 1e-6);
  EXPECT_LT(u, 10.0);
  // The smaller piece below the minimum: left out, and said.
  auto one = cli("mesh " + file("cut.nii.gz") + " --out " + file("cut1") + " --no-tets --formats stl --set " +
                 "surface.min_piece_mm3=1e9");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("(1 piece, "), std::string::npos) << one.out;
  EXPECT_NE(one.err.find("warning: "), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("of the label is left out of the mesh"), std::string::npos) << one.err;
}

// Provenance comments never hold a word a loose header parser looks for: TetGen's PLY reader finds
// "element", "vertex", "face" and "end_header" anywhere in a header line, comments included, and took a
// recipe's "max_elements" beside "face" for a face count (it then threw). The lines still give the
// recipe back when concatenated.
TEST(Provenance, CommentLinesCutEveryHeaderKeywordAndGiveTheRecipeBack) {
  exporter::Provenance p;
  p.recipeJson = R"({"max_elements":20000000,"surface":"face","Vertex":1,"format":"End_Header","element vertex 9":"$EndComments"})";
  for (int i = 0; i < 6; ++i) p.recipeJson += p.recipeJson.substr(0, 37);  // keywords at every offset of a line
  const std::string text = exporter::provenanceComment(p, "comment ");
  std::istringstream lines(text);
  std::string line, recipe;
  while (std::getline(lines, line)) {
    std::string lower = line;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    for (const char* k : {"element", "vertex", "face", "format", "end_header", "$end"})
      EXPECT_EQ(lower.find(k), std::string::npos) << k << " in: " << line;
    EXPECT_LE(line.size(), 120u);
    if (line.rfind("comment Recipe: ", 0) == 0) recipe += line.substr(16);
  }
  EXPECT_EQ(recipe, p.recipeJson);
  // And recipeFromProvenance (`run DECK.inp`) reads it back whatever the format's prefix; a file
  // without one has none.
  for (const char* prefix : {"comment ", "** ", "# ", "", "  "}) {
    std::istringstream file("*HEADING\n" + exporter::provenanceComment(p, prefix) + "*NODE\n1, 0, 0, 0\n");
    const auto back = exporter::recipeFromProvenance(file);
    ASSERT_TRUE(back) << "prefix '" << prefix << "'";
    EXPECT_EQ(*back, p.recipeJson);
  }
  std::istringstream none("*HEADING\n** no recipe here\n*NODE\n");
  EXPECT_FALSE(exporter::recipeFromProvenance(none));
  // TetGen reads the PLY written with it.
  test::TempDir d;
  surface::Surface tet{{{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  ASSERT_TRUE(exporter::writePly(tet, d.file("tet.ply"), p));
  if (test::runCommand("command -v tetgen").status != 0) GTEST_SKIP() << "tetgen is not installed";
  auto r = test::runCommand("cd " + d.path().string() + " && tetgen -d tet.ply");
  EXPECT_NE(r.out.find("No faces are intersecting"), std::string::npos) << r.out << r.err;
}
