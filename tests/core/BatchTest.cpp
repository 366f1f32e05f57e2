// A cohort as a user runs one: a manifest of scans, one recipe from the scan to the deck, `batch`
// running every row into its own folder, resuming where it stopped, the summary, a SLURM array
// script; and the manifest's parser on what spreadsheets write and on what they should not.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "TempDir.h"
#include "pipeline/Manifest.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Three phantoms (seeds 1-3: the same anatomy, other noise) and the first one's recipe taken on to
// a deck: surface, TetGen at 3 mm, a CalculiX .inp. Made once for the tests of this file; each test
// writes its own manifest and output folder.
struct Cohort {
  test::TempDir dir;
  std::string recipe;
  Cohort() {
    for (int s = 1; s <= 3; ++s)
      EXPECT_EQ(test::cli("phantom --seed " + std::to_string(s) + " --out " + dir.file("p" + std::to_string(s))).status, 0);
    nlohmann::json r = nlohmann::json::parse(slurp(dir.file("p1/phantom-recipe.json")));
    r["stages"].push_back({{"stage", "surface"}, {"version", 1}, {"params", nlohmann::json::object()}});
    r["stages"].push_back({{"stage", "tetgen"}, {"version", 1}, {"params", {{"size_mm", 3.0}}}});
    r["stages"].push_back({{"stage", "export"}, {"version", 1}, {"params", {{"formats", {"inp"}}}}});
    recipe = dir.file("deck-recipe.json");
    std::ofstream(recipe) << r.dump(2);
  }
  // Writes the manifest `name`.csv; its batch runs into `name`-out.
  std::string manifest(const std::string& name, const std::string& text) const {
    std::ofstream(dir.file(name + ".csv")) << text;
    return dir.file(name + ".csv");
  }
  std::string out(const std::string& name, const std::string& file = "") const { return dir.file(name + "-out/" + file); }
  std::string batch(const std::string& name, const std::string& more = "") const {
    return "batch " + dir.file(name + ".csv") + " --recipe " + recipe + " --out " + out(name) + more;
  }
};

const Cohort& cohort() {
  static const Cohort c;
  return c;
}

const char* kThreeLegs =
    "id,scan,truth,tetgen.size_mm\n"
    "leg-1,p1/phantom.nii.gz,p1/phantom-truth.nii.gz,\n"
    "leg-2,p2/phantom.nii.gz,p2/phantom-truth.nii.gz,\n"
    "leg-3,p3/phantom.nii.gz,p3/phantom-truth.nii.gz,4\n";

}  // namespace

TEST(Batch, RunsEveryRowToADeckResumesAndSummarises) {
  const Cohort& c = cohort();
  c.manifest("all", kThreeLegs);
  auto r = test::cli(c.batch("all"));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  const std::string summary = slurp(c.out("all", "summary.csv"));
  std::printf("%s", summary.c_str());
  for (const std::string id : {"leg-1", "leg-2", "leg-3"}) {
    EXPECT_TRUE(fs::exists(c.out("all", id + "/bone.inp"))) << id;
    EXPECT_TRUE(fs::exists(c.out("all", id + "/labels.nii.gz"))) << id;
    EXPECT_NE(summary.find(std::string(id) + ","), std::string::npos) << id;
  }
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 4);
  EXPECT_EQ(summary.find("failed"), std::string::npos);
  // Every deck FE-ready (the column of elements below the bounds reads 0 on each row) and whole (the
  // least share of its label a body's mesh holds reads 100).
  EXPECT_NE(summary.find(",min_dihedral_deg,below_fe_ready,kept_percent,message\n"), std::string::npos) << summary;
  for (const char* id : {"leg-1", "leg-2", "leg-3"}) {
    const size_t row = summary.find(std::string("\n") + id + ",");
    ASSERT_NE(row, std::string::npos) << id;
    const std::string line = summary.substr(row + 1, summary.find('\n', row + 1) - row - 1);
    EXPECT_TRUE(line.ends_with(",0,100,")) << line;  // no message on a row done
  }
  // With a truth column, every row's Dice per label, one line each: the tibia the recipe grows, and
  // the fibula its truth holds (which the recipe does not grow: 0).
  const std::string dice = slurp(c.out("all", "dice_per_label.csv"));
  std::printf("%s", dice.c_str());
  EXPECT_TRUE(dice.starts_with("id,label,name,dice,voxels,truth_voxels\n")) << dice;
  EXPECT_EQ(std::count(dice.begin(), dice.end(), '\n'), 7) << dice;
  for (const char* id : {"leg-1", "leg-2", "leg-3"}) {
    const size_t tibia = dice.find(std::string("\n") + id + ",6,tibia,");
    ASSERT_NE(tibia, std::string::npos) << id;
    EXPECT_GE(std::stod(dice.substr(tibia + std::strlen(id) + 10)), 0.95) << id;
    EXPECT_NE(dice.find(std::string("\n") + id + ",7,fibula,0,0,"), std::string::npos) << id;
  }
  // The per-row override: leg-3 meshed at 4 mm, fewer elements than leg-2 at 3 mm.
  auto elements = [&](const std::string& id) {
    const auto report = nlohmann::json::parse(slurp(c.out("all", id + "/report.json")));
    for (const auto& s : report["stages"])
      if (s["stage"] == "tetgen") return s["result"]["quality"]["elements"].get<int64_t>();
    return int64_t(0);
  };
  EXPECT_LT(elements("leg-3"), elements("leg-2"));
  if (test::runCommand("command -v ccx").status == 0) {  // the deck is a runnable static analysis
    auto solved = test::runCommand("cd " + c.out("all", "leg-2") + " && ccx -i bone");
    EXPECT_EQ(solved.status, 0) << solved.out;
  }
  // Again: every row is done, nothing runs. A row whose report is gone runs again, alone.
  r = test::cli(c.batch("all"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("row 3 leg-3: done before, skipped"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("done in"), std::string::npos) << r.out;
  fs::remove(c.out("all", "leg-2/report.json"));
  r = test::cli(c.batch("all"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("row 2 leg-2: done in"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("row 1 leg-1: done before, skipped"), std::string::npos) << r.out;
}

TEST(Batch, OneRowAsAnArrayTaskAndTheSlurmScript) {
  const Cohort& c = cohort();
  c.manifest("task", kThreeLegs);
  auto r = test::cli(c.batch("task", " --row 2"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(c.out("task", "leg-2/bone.inp")));
  EXPECT_FALSE(fs::exists(c.out("task", "leg-1")));
  const std::string summary = slurp(c.out("task", "summary.csv"));
  EXPECT_NE(summary.find("leg-1,"), std::string::npos);
  EXPECT_NE(summary.find(",pending,"), std::string::npos);
  EXPECT_EQ(test::cli(c.batch("task", " --row 4")).status, 2);
  r = test::cli(c.batch("task", " --emit slurm --cpus 2 --mem 4G"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string script = slurp(c.out("task", "batch.sbatch"));
  EXPECT_NE(script.find("#SBATCH --array=1-3"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --mem=4G"), std::string::npos);
  EXPECT_NE(script.find("--row \"$SLURM_ARRAY_TASK_ID\""), std::string::npos);
  EXPECT_TRUE((fs::status(c.out("task", "batch.sbatch")).permissions() & fs::perms::owner_exec) != fs::perms::none);
}

TEST(Batch, AFailingRowFailsAloneAndABadManifestRunsNothing) {
  const Cohort& c = cohort();
  c.manifest("fail", "id,scan\nleg-1,p1/phantom.nii.gz\nmissing,nothere.nii.gz\n");
  auto r = test::cli(c.batch("fail"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(fs::exists(c.out("fail", "leg-1/bone.inp")));
  const std::string summary = slurp(c.out("fail", "summary.csv"));
  EXPECT_NE(summary.find("missing,"), std::string::npos);
  EXPECT_NE(summary.find("failed"), std::string::npos);
  EXPECT_NE(summary.find("nothere.nii.gz"), std::string::npos) << summary;  // the reason, from the row's log
  // An override the recipe cannot take is refused before any row runs.
  c.manifest("typo", "id,scan,tetgen.size_mmm\nnew,p1/phantom.nii.gz,3\n");
  r = test::cli(c.batch("typo"));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("manifest line 2"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(c.out("typo", "new")));
}

TEST(Manifest, ReadsQuotesBomCrlfAndBlankLines) {
  auto rows = pipeline::parseManifest(
      "\xEF\xBB\xBFid,scan,series,region_competition.bubbles_mm\r\n"
      "a,scans/a.nii.gz,,\"[[1, 2, 3, 4]]\"\r\n"
      "\r\n"
      "b,/abs/b,1.2.3,\n",
      "/data");
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].scan, "/data/scans/a.nii.gz");
  ASSERT_EQ((*rows)[0].sets.size(), 1u);
  EXPECT_EQ((*rows)[0].sets[0], "region_competition.bubbles_mm=[[1, 2, 3, 4]]");
  EXPECT_EQ((*rows)[1].scan, "/abs/b");
  EXPECT_EQ((*rows)[1].series, "1.2.3");
  EXPECT_TRUE((*rows)[1].sets.empty());
  EXPECT_EQ((*rows)[1].line, 4);
  EXPECT_EQ(pipeline::csvField("a, \"b\""), "\"a, \"\"b\"\"\"");
}

TEST(Manifest, NamesTheLineOfEveryProblem) {
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {"scan\nx.nii\n", "line 1"},                          // no id column
           {"id,scan,colour\na,x\n", "unknown column"},           // a column that is neither
           {"id,scan\na,x\na,y\n", "line 3"},                     // the same id twice
           {"id,scan\n../up,x\n", "line 2"},                      // an id that leaves the folder
           {"id,scan\na,x,extra\n", "line 2"},                    // too many fields
           {"id,scan\na,\"x\n", "not closed"},                    // an open quote
           {"id,scan,truth_label\na,x,300\n", "truth_label"},     // not a label value
           {"id,scan\n", "no scan"},                              // nothing to run
           {"id,scan\na,\n", "no scan"}}) {
    auto r = pipeline::parseManifest(text, "");
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(want), std::string::npos) << text << " -> " << r.error().message;
  }
}
