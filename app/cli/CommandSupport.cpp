#include "CommandSupport.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <vector>

#include "base/Guard.h"
#include "base/JsonText.h"
#include "base/Numbers.h"
#include "pipeline/SegmentPipeline.h"
#include "volmesh/Quality.h"

namespace osteo::cli {

namespace fs = std::filesystem;

namespace {

// One row per label, one column per stage that changed the labels: how each step moved each bone.
void printDiceAfterEachStage(const nlohmann::json& report) {
  std::vector<const nlohmann::json*> scored;
  for (const auto& s : report.at("stages"))
    if (s.contains("dice_per_label")) scored.push_back(&s);
  auto width = [](const nlohmann::json* s) { return int(std::max<size_t>(6, s->at("stage").get<std::string>().size())); };
  std::printf("Dice per label after each stage, against the truth:\n%5s  %-16s", "label", "name");
  for (const auto* s : scored) std::printf(" %*s", width(s), s->at("stage").get<std::string>().c_str());
  std::printf("\n");
  for (const auto& l : report.at("dice_per_label")) {
    const std::string key = std::to_string(l.at("label").get<int>());
    std::printf("%5s  %-16s", key.c_str(), l.at("name").get<std::string>().c_str());
    for (const auto* s : scored) {
      const auto& d = s->at("dice_per_label");
      if (d.contains(key))
        std::printf(" %*.3f", width(s), d.at(key).get<double>());
      else
        std::printf(" %*s", width(s), "-");
    }
    std::printf("\n");
  }
}

void printReport(const nlohmann::json& report) {
  std::printf("%-20s %9s %10s  %s\n", "stage", "seconds", "peak MB", "result");
  for (const auto& s : report.at("stages")) {
    const std::string stage = s.at("stage");
    const bool mesh = stage == "surface" || stage == "tetgen" || stage == "export";  // tabulated below
    const std::string result = s.contains("result") && !mesh ? jsonText(s.at("result")) : "";
    std::printf("%-20s %9.2f %10.1f  %s\n", stage.c_str(), s.at("seconds").get<double>(),
                s.at("peak_rss_mb").get<double>(), result.c_str());
    if (stage == "region_competition" && s.contains("result") && s.at("result").contains("bubbles_off_bone"))
      for (const auto& b : s.at("result").at("bubbles_off_bone")) {
        const auto& c = b.at("center");
        std::fprintf(stderr,
                     "osteomesh-cli: warning: bubble %d (label %d) at voxel %lld,%lld,%lld lies on no bone (the bone "
                     "map is at or below 0 throughout it): it shrinks away and grows nothing; move it onto the bone "
                     "or enlarge it\n",
                     b.at("bubble").get<int>(), b.at("label").get<int>(), (long long)c[0].get<int64_t>(),
                     (long long)c[1].get<int64_t>(), (long long)c[2].get<int64_t>());
      }
    if (stage == "region_competition" && s.contains("result") && s.at("result").contains("labels_grown_nothing"))
      for (const auto& l : s.at("result").at("labels_grown_nothing"))
        std::fprintf(stderr,
                     "osteomesh-cli: warning: label %d grew nothing: its contour shrank away (bone thinner than its "
                     "bubbles, or than the curvature weight lets a contour hold); place them where the bone is "
                     "thickest, or lower region_competition.curvature\n",
                     l.get<int>());
  }
  std::printf("total %.2f s, peak memory %.1f MB (%.2f x the grid as int16)", report.at("total_seconds").get<double>(),
              report.at("peak_rss_mb").get<double>(),
              report.at("peak_rss_mb").get<double>() / report.at("scan_int16_mb").get<double>());
  // A run of several bones reports them all: the recipe's active label alone read as if the
  // other bones had been lost.
  const auto perLabel = report.contains("voxels_per_label") ? report.at("voxels_per_label") : nlohmann::json::object();
  if (perLabel.size() > 1) {
    int64_t all = 0;
    for (const auto& [label, voxels] : perLabel.items()) all += voxels.get<int64_t>();
    std::printf(", %lld label voxels in %d labels", (long long)all, int(perLabel.size()));
  } else if (report.contains("label_voxels")) {
    std::printf(", %lld label voxels", (long long)report.at("label_voxels").get<int64_t>());
  }
  std::printf("\n");
  if (report.contains("dice")) std::printf("Dice against the truth: %.4f\n", report.at("dice").get<double>());
  if (report.contains("dice_per_label")) printDiceAfterEachStage(report);
  for (const auto& s : report.at("stages")) {
    const std::string stage = s.at("stage");
    if (stage == "surface") {
      const auto& res = s.at("result");
      const auto bodies = res.contains("bodies") ? res.at("bodies") : nlohmann::json::array({res});
      for (const auto& b : bodies) {
        if (b.contains("label")) std::printf("label %d\n", b.at("label").get<int>());
        std::printf("%-20s %10s %10s %10s %9s\n", "surface stage", "elements", "nodes", "memory MB", "seconds");
        for (const auto& row : b.at("stages"))
          std::printf("%-20s %10lld %10lld %10.3f %9.2f\n", row.at("stage").get<std::string>().c_str(),
                      (long long)row.at("elements").get<int64_t>(), (long long)row.at("nodes").get<int64_t>(),
                      row.at("memory_mb").get<double>(), row.at("seconds").get<double>());
        const double kept = b.at("kept_percent").get<double>();
        const int pieces = b.at("pieces").get<int>();
        std::printf("volume %+.2f %% of the label's voxels (%d piece%s, %.1f %% of the label kept%s); "
                    "95 %% within %.2f voxels of the iso-surface (max %.2f)\n",
                    b.at("volume_error_percent").get<double>(), pieces, pieces == 1 ? "" : "s", kept,
                    kept < 99.95 ? ", fragments left out" : "", b.at("p95_distance_voxels").get<double>(),
                    b.at("max_distance_voxels").get<double>());
        if (kept < 99)
          std::fprintf(stderr, "osteomesh-cli: warning: %s%.1f %% of the label is left out of the mesh (pieces "
                       "smaller than surface.min_piece_mm3)\n",
                       b.contains("label") ? ("label " + std::to_string(b.at("label").get<int>()) + ": ").c_str() : "",
                       100 - kept);
        const auto& t = b.at("topology");
        std::printf("before the iso-surface: %lld voxels bridged (%lld taken off beside other labels), %lld tunnels "
                    "plugged with %lld voxels%s\n",
                    (long long)t.at("bridged_voxels").get<int64_t>(), (long long)t.at("cut_voxels").get<int64_t>(),
                    (long long)t.at("plugged_tunnels").get<int64_t>(), (long long)t.at("plugged_voxels").get<int64_t>(),
                    t.at("widened").get<bool>() ? " (a voxel wider: the first remeshing folded)" : "");
        if (b.at("remesh").at("fell_back").get<bool>())
          std::fprintf(stderr, "osteomesh-cli: warning: %sthe remeshed surface crossed itself, the decimated surface is "
                       "kept (expect poor tetrahedra)\n",
                       b.contains("label") ? ("label " + std::to_string(b.at("label").get<int>()) + ": ").c_str() : "");
      }
    } else if (stage == "tetgen") {
      const auto& q = s.at("result").at("quality");
      std::printf("tetrahedra %lld, nodes %lld, rho min %.3f mean %.3f, min dihedral %.2f deg (%s)\n",
                  (long long)q.at("elements").get<int64_t>(), (long long)q.at("nodes").get<int64_t>(),
                  q.at("min_rho").get<double>(), q.at("mean_rho").get<double>(), q.at("min_dihedral_deg").get<double>(),
                  s.at("result").at("switches").get<std::string>().c_str());
      const auto& r = s.at("result");
      const auto bodies = r.contains("bodies") ? r.at("bodies") : nlohmann::json::array({r});
      std::vector<int64_t> dihedrals[2];  // before and after the sliver removal, over all bodies
      for (const auto& b : bodies)
        if (b.contains("improvement")) {
          const auto& im = b.at("improvement");
          const std::string body = b.contains("label") ? "label " + std::to_string(b.at("label").get<int>()) + ": " : "";
          const auto& after = im.at("after");
          std::printf("%ssliver removal %.2f s: min dihedral %.2f -> %.2f deg, rho min %.3f -> %.3f\n", body.c_str(),
                      im.at("seconds").get<double>(), im.at("before").at("min_dihedral_deg").get<double>(),
                      after.at("min_dihedral_deg").get<double>(), im.at("before").at("min_rho").get<double>(),
                      after.at("min_rho").get<double>());
          // The files are written all the same (the workstation selects the elements to look at),
          // but a deck a solver would choke on must not pass unnoticed in a batch.
          if (const int64_t below = after.at("below_fe_ready").get<int64_t>(); below > 0)
            std::fprintf(stderr,
                         "osteomesh-cli: warning: %snot FE-ready: %lld elements below %g deg dihedral or rho %g (min "
                         "dihedral %.2f deg, rho min %.3f)\n",
                         body.c_str(), (long long)below, volmesh::kFeReadyDihedral, volmesh::kFeReadyRho,
                         after.at("min_dihedral_deg").get<double>(), after.at("min_rho").get<double>());
          for (int k = 0; k < 2; ++k) {
            const auto& counts = im.at(k ? "after" : "before").at("min_dihedral_histogram_0_75_20_bins");
            auto& sum = dihedrals[k];
            sum.resize(counts.size(), 0);
            for (size_t i = 0; i < counts.size(); ++i) sum[i] += counts[i].get<int64_t>();
          }
        }
      for (int k = 0; k < 2 && !dihedrals[0].empty(); ++k) {
        std::printf("elements by min dihedral, 3.75 deg bins from 0, %s:", k ? "after " : "before");
        for (int64_t c : dihedrals[k]) std::printf(" %lld", (long long)c);
        std::printf("\n");
      }
    } else if (stage == "export") {
      for (const auto& f : s.at("result").at("files"))
        std::printf("wrote %s (%lld bytes)\n", f.at("file").get<std::string>().c_str(), (long long)f.at("bytes").get<int64_t>());
    }
  }
}

pipeline::RunOptions runOptions() { return {selfExecutable()}; }

}  // namespace

std::string selfExecutable() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec).string();
}

int fail(const Error& e) {
  std::fprintf(stderr, "osteomesh-cli: error: %s\n", oneLine(e.message).c_str());
  switch (e.kind) {
    case ErrorKind::BadInput:
    case ErrorKind::Io: return 2;
    case ErrorKind::Cancelled: return 130;
    case ErrorKind::Internal: return 1;
  }
  return 1;
}

Result<Args> parseOr(const Argv& argv, const std::set<std::string>& options, const std::set<std::string>& switches,
                     size_t positional, const char* usage) {
  auto a = Args::parse(argv, options, switches);
  if (!a) return a;
  if (a->positional().size() != positional) return badInput(std::string("usage: osteomesh-cli ") + usage);
  return a;
}

Result<std::vector<int64_t>> wholeNumbers(const std::string& text, size_t count, const std::string& what) {
  auto v = parseNumberList(text, count, what);
  if (!v) return v.error();
  std::vector<int64_t> out;
  for (double x : *v) {
    if (x != std::floor(x) || std::abs(x) > 1e9) return badInput(what + ": " + std::to_string(x) + " is not a voxel index");
    out.push_back(int64_t(x));
  }
  return out;
}

Result<int> labelBits(const Args& a) {
  auto bits = parseInteger(a.get("bits", "8"), "--bits", 8, 16);
  if (!bits) return bits.error();
  if (*bits != 8 && *bits != 16) return badInput("--bits must be 8 or 16");
  return int(*bits);
}

std::vector<std::string> formatList(const std::string& text) {
  std::vector<std::string> formats;
  std::stringstream in(text);
  for (std::string f; std::getline(in, f, ',');) formats.push_back(f);
  return formats;
}

Result<uint8_t> labelValue(const Args& a, const std::string& name, const std::string& fallback) {
  auto v = parseInteger(a.get(name, fallback), "--" + name, 1, 255);
  if (!v) return v.error();
  return uint8_t(*v);
}

int execute(pipeline::Recipe recipe, const Args& a, io::LabelMap* labels, FileSet* staged) {
  for (const std::string& assignment : a.all("set"))
    if (auto s = pipeline::setParameter(recipe, assignment); !s) return fail(s.error());
  const bool segments = recipe.find<segmentation::SnakeParams>() != nullptr;
  if (segments && recipe.output.empty()) return fail(badInput("no output label map given (--out)"));
  auto bits = labelBits(a);
  if (!bits) return fail(bits.error());
  for (const std::string& out : {recipe.output, a.get("report"), a.get("save-recipe")}) {
    const fs::path folder = fs::path(out).parent_path();
    if (!out.empty() && !folder.empty() && !fs::is_directory(folder))
      return fail(badInput("cannot write " + out + ": folder " + folder.string() + " does not exist"));
  }
  std::optional<io::LabelMap> truth;
  uint8_t truthLabel = 0;
  if (a.has("truth")) {
    auto tl = labelValue(a, "truth-label", std::to_string(recipe.label.value));
    if (!tl) return fail(tl.error());
    truthLabel = *tl;
    auto t = io::readLabelMap(a.get("truth"));
    if (!t) return fail(t.error());
    truth = std::move(t).value();
  }
  FileSet own;  // exports, the label map, its report and its recipe appear together or not at all
  FileSet& outputs = staged ? *staged : own;
  auto options = runOptions();
  options.outputs = &outputs;
  if (truth) options.truth = &*truth;
  TaskContext ctx;
  auto result = pipeline::runRecipe(recipe, options, ctx, nullptr, labels);
  if (!result) return fail(result.error());
  if (truth && !result->labels.empty()) {
    auto d = pipeline::dice(result->labels, recipe.label.value, truth->labels, truthLabel);
    if (!d) return fail(d.error());
    result->report["dice"] = *d;
  }
  if (!result->labels.empty() && !recipe.output.empty())
    if (auto s = io::stageLabelMap(outputs, {result->labels, result->table}, recipe.output, *bits); !s)
      return fail(s.error());
  if (a.has("report"))
    if (auto s = outputs.stageText(a.get("report"), jsonText(result->report, 2) + "\n"); !s) return fail(s.error());
  if (a.has("save-recipe"))
    if (auto s = outputs.stageText(a.get("save-recipe"), pipeline::recipeText(recipe)); !s) return fail(s.error());
  if (auto s = outputs.commit(); !s) return fail(s.error());
  printReport(result->report);
  if (!result->labels.empty()) std::printf("wrote %s\n", recipe.output.c_str());
  return 0;
}

}  // namespace osteo::cli
