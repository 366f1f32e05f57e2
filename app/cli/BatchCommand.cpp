// osteomesh-cli batch: one recipe over a cohort of scans (pipeline::Manifest), each row in a child
// process of its own (a scan that crashes or exhausts memory fails its row, not the batch) writing
// into OUT/<id>/; rows whose report is there are done and skipped, so a batch resumes where it was
// stopped. OUT/summary.csv lists every row's status and figures. --emit slurm writes a SLURM array
// script whose task N runs row N (--row N).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "CommandSupport.h"
#include "base/JsonText.h"
#include "pipeline/Manifest.h"
#include "pipeline/MeshStages.h"
#include "pipeline/Recipe.h"

extern char** environ;

namespace osteo::cli {

namespace fs = std::filesystem;

namespace {

struct Batch {
  fs::path manifest, recipe, out;
  std::vector<pipeline::ManifestRow> rows;
  bool exports = false;  // the recipe writes meshes: into each row's folder
};

fs::path rowFolder(const Batch& b, const pipeline::ManifestRow& r) { return b.out / r.id; }
fs::path reportOf(const Batch& b, const pipeline::ManifestRow& r) { return rowFolder(b, r) / "report.json"; }

std::string lastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// The row run as `osteomesh-cli run`, its output and errors into OUT/<id>/log.txt; the exit status.
Result<int> runRow(const Batch& b, const pipeline::ManifestRow& r) {
  const fs::path dir = rowFolder(b, r);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return ioError("cannot make " + dir.string() + ": " + ec.message());
  const std::string self = selfExecutable();
  if (self.empty()) return Error{ErrorKind::Internal, "cannot find the osteomesh-cli executable"};
  std::vector<std::string> args{self, "run", b.recipe.string(), "--scan", r.scan, "--out", (dir / "labels.nii.gz").string(),
                                "--report", (dir / "report.json").string()};
  if (!r.series.empty()) args.insert(args.end(), {"--series", r.series});
  if (!r.truth.empty()) {
    args.insert(args.end(), {"--truth", r.truth});
    if (r.truthLabel) args.insert(args.end(), {"--truth-label", std::to_string(r.truthLabel)});
  }
  if (b.exports) args.insert(args.end(), {"--set", "export.directory=" + nlohmann::json(dir.string()).dump()});
  for (const std::string& s : r.sets) args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "log.txt").string();
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, self.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return Error{ErrorKind::Internal, "cannot start " + self};
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return Error{ErrorKind::Internal, "lost the row's process"};
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// What a row's folder holds: its status, why it failed, and its report (when done).
struct RowOutcome {
  std::string status = "pending", message;
  nlohmann::json report;
};

RowOutcome rowOutcome(const Batch& b, const pipeline::ManifestRow& r) {
  RowOutcome o;
  if (fs::exists(reportOf(b, r))) {
    std::ifstream in(reportOf(b, r));
    o.report = nlohmann::json::parse(in, nullptr, false);
    o.status = o.report.is_discarded() ? "failed" : "done";
    if (o.report.is_discarded()) o.message = "the report does not read";
  } else if (const fs::path failed = rowFolder(b, r) / "failed.txt"; fs::exists(failed)) {
    o.status = "failed";
    std::ifstream in(failed);
    std::getline(in, o.message);
  }
  return o;
}

std::string numberText(const nlohmann::json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) return "";
  std::ostringstream s;
  s << j.at(key).get<double>();
  return s.str();
}

// One summary line per row.
std::string summaryLine(const pipeline::ManifestRow& r, const RowOutcome& o) {
  const nlohmann::json& report = o.report;
  // least: the smallest share of its label a body's mesh holds (a piece of a bone left out).
  nlohmann::json quality, least = nlohmann::json::object();
  if (report.is_object() && report.contains("stages"))
    for (const auto& s : report["stages"]) {
      if (s.value("stage", "") == "tetgen" && s.contains("result")) quality = s["result"].value("quality", nlohmann::json());
      if (s.value("stage", "") == "surface" && s.contains("result")) {
        const auto& res = s["result"];
        for (const auto& b : res.contains("bodies") ? res["bodies"] : nlohmann::json::array({res}))
          if (b.contains("kept_percent") &&
              (!least.contains("kept_percent") || b["kept_percent"].get<double>() < least["kept_percent"].get<double>()))
            least["kept_percent"] = b["kept_percent"];
      }
    }
  std::string line = pipeline::csvField(r.id) + "," + pipeline::csvField(r.scan) + "," + o.status;
  for (const std::string& v : {numberText(report, "total_seconds"), numberText(report, "peak_rss_mb"),
                               numberText(report, "label_voxels"), numberText(report, "dice"), numberText(quality, "elements"),
                               numberText(quality, "min_rho"), numberText(quality, "min_dihedral_deg"),
                               numberText(quality, "below_fe_ready"), numberText(least, "kept_percent")})
    line += "," + v;
  return line + "," + pipeline::csvField(o.message) + "\n";
}

// A row's Dice per label against its truth, one line per label (a cohort's statistics read it long).
std::string diceLines(const pipeline::ManifestRow& r, const RowOutcome& o) {
  std::string lines;
  if (o.report.is_object() && o.report.contains("dice_per_label"))
    for (const auto& l : o.report["dice_per_label"])
      lines += pipeline::csvField(r.id) + "," + numberText(l, "label") + "," + pipeline::csvField(l.value("name", "")) + "," +
               numberText(l, "dice") + "," + numberText(l, "voxels") + "," + numberText(l, "truth_voxels") + "\n";
  return lines;
}

// summary.csv, and with a truth column dice_per_label.csv: whole or not at all (tasks of an array
// rewrite them as they end).
Status writeSummary(const Batch& b) {
  std::string text =
      "id,scan,status,seconds,peak_rss_mb,label_voxels,dice,elements,min_rho,min_dihedral_deg,below_fe_ready,"
      "kept_percent,message\n";
  std::string dice;
  for (const auto& r : b.rows) {
    const RowOutcome o = rowOutcome(b, r);
    text += summaryLine(r, o);
    dice += diceLines(r, o);
  }
  FileSet out;
  if (auto s = out.stageText((b.out / "summary.csv").string(), text); !s) return s;
  if (!dice.empty())
    if (auto s = out.stageText((b.out / "dice_per_label.csv").string(), "id,label,name,dice,voxels,truth_voxels\n" + dice); !s)
      return s;
  return out.commit();
}

// The row once: skipped when done, else run; a failure leaves failed.txt with its reason.
bool doRow(const Batch& b, const pipeline::ManifestRow& r, size_t n) {
  if (fs::exists(reportOf(b, r))) {
    std::printf("row %zu %s: done before, skipped\n", n, r.id.c_str());
    return true;
  }
  std::error_code ec;
  fs::remove(rowFolder(b, r) / "failed.txt", ec);
  const auto t0 = std::chrono::steady_clock::now();
  auto status = runRow(b, r);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool ok = status && *status == 0 && fs::exists(reportOf(b, r));
  if (!ok) {
    const std::string why = !status ? status.error().message
                                    : "exit " + std::to_string(*status) + ": " + lastLine(rowFolder(b, r) / "log.txt");
    std::ofstream(rowFolder(b, r) / "failed.txt") << why << "\n";
  }
  std::printf("row %zu %s: %s in %.1f s\n", n, r.id.c_str(), ok ? "done" : "FAILED", seconds);
  std::fflush(stdout);
  return ok;
}

Status emitSlurm(const Batch& b, const std::string& cpus, const std::string& memory) {
  const std::string self = selfExecutable();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# One OsteoMesh batch row per array task: sbatch " << (b.out / "batch.sbatch").string() << "\n"
    << "#SBATCH --job-name=osteomesh\n"
    << "#SBATCH --array=1-" << b.rows.size() << "\n"
    << "#SBATCH --cpus-per-task=" << cpus << "\n"
    << "#SBATCH --mem=" << memory << "\n"
    << "#SBATCH --output=" << (b.out / "logs" / "row-%a.log").string() << "\n"
    << "export OSTEO_THREADS=\"${SLURM_CPUS_PER_TASK:-" << cpus << "}\"\n"
    << "exec '" << self << "' batch '" << b.manifest.string() << "' --recipe '" << b.recipe.string() << "' --out '"
    << b.out.string() << "' --row \"$SLURM_ARRAY_TASK_ID\"\n";
  std::error_code ec;
  fs::create_directories(b.out / "logs", ec);
  if (ec) return ioError("cannot make " + (b.out / "logs").string() + ": " + ec.message());
  FileSet out;
  if (auto st = out.stageText((b.out / "batch.sbatch").string(), s.str()); !st) return st;
  if (auto st = out.commit(); !st) return st;
  fs::permissions(b.out / "batch.sbatch", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
  return ok();
}

}  // namespace

int batchCommand(const Argv& argv) {
  auto a = parseOr(argv, {"recipe", "out", "row", "emit", "cpus", "mem"}, {}, 1,
                   "batch MANIFEST.csv --recipe RECIPE.json --out DIR [--row N] [--emit slurm [--cpus N] [--mem SIZE]]");
  if (!a) return fail(a.error());
  if (!a->has("recipe") || !a->has("out")) return fail(badInput("batch needs --recipe RECIPE.json and --out DIR"));
  Batch b;
  b.manifest = fs::absolute(a->positional()[0]);
  b.recipe = fs::absolute(a->get("recipe"));
  b.out = fs::absolute(a->get("out"));
  auto rows = pipeline::readManifest(b.manifest.string());
  if (!rows) return fail(rows.error());
  b.rows = std::move(rows).value();
  auto recipe = pipeline::loadRecipe(b.recipe.string());  // checked once, not once per row
  if (!recipe) return fail(recipe.error());
  b.exports = recipe->find<pipeline::ExportParams>() != nullptr;
  for (const auto& r : b.rows) {  // every override checked before any row runs
    pipeline::Recipe check = *recipe;
    for (const std::string& s : r.sets)
      if (auto st = pipeline::setParameter(check, s); !st)
        return fail(badInput("manifest line " + std::to_string(r.line) + ": " + st.error().message));
  }
  // Every option checked before the folder is made: a typo leaves nothing behind.
  if (a->has("emit") && a->get("emit") != "slurm") return fail(badInput("--emit takes slurm"));
  auto cpus = wholeNumbers(a->get("cpus", "2"), 1, "--cpus");
  if (!cpus || (*cpus)[0] < 1) return fail(badInput("--cpus must be a whole number of at least 1"));
  size_t only = 0;  // 1-based; 0: every row
  if (a->has("row")) {
    auto n = wholeNumbers(a->get("row"), 1, "--row");
    if (!n || (*n)[0] < 1 || size_t((*n)[0]) > b.rows.size())
      return fail(badInput("--row must be 1.." + std::to_string(b.rows.size()) + " (the manifest's rows)"));
    only = size_t((*n)[0]);
  }
  std::error_code ec;
  fs::create_directories(b.out, ec);
  if (ec) return fail(ioError("cannot make " + b.out.string() + ": " + ec.message()));
  if (a->has("emit")) {
    if (auto st = emitSlurm(b, std::to_string((*cpus)[0]), a->get("mem", "8G")); !st) return fail(st.error());
    std::printf("wrote %s (%zu array tasks)\n", (b.out / "batch.sbatch").string().c_str(), b.rows.size());
    return 0;
  }
  bool allOk = true;
  for (size_t i = 0; i < b.rows.size(); ++i)
    if (only == 0 || only == i + 1) allOk = doRow(b, b.rows[i], i + 1) && allOk;
  if (auto st = writeSummary(b); !st) return fail(st.error());
  std::printf("wrote %s\n", (b.out / "summary.csv").string().c_str());
  if (!allOk) return fail(badInput("some rows failed: see summary.csv and each row's log.txt"));
  return 0;
}

}  // namespace osteo::cli
