// osteomesh-cli: the headless OsteoMesh pipeline.
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "Commands.h"
#include "base/Guard.h"
#include "export/Formats.h"
#include "io/QuietLibraries.h"

namespace {

const char* kUsage = R"(usage: osteomesh-cli COMMAND [ARGS]

  info SCAN [--series UID] [--json]
      Scan metadata (reference Tables 9.1, 9.2) and the slice check (gaps, spacing, defective slices).
  series FOLDER
      The DICOM series in a folder, by SeriesInstanceUID.
  convert SCAN --out FILE [--series UID] [--replace-defective]
      Write the scan as NIfTI (.nii, .nii.gz), NRRD (.nrrd) or MetaImage (.mha), in HU.
  phantom --out DIR [--seed N] [--size NX,NY,NZ] [--vessel-hu HU]
      The procedural lower-leg phantom: DIR/phantom.nii.gz, its truth DIR/phantom-truth.nii.gz and a
      runnable tibia recipe DIR/phantom-recipe.json; --vessel-hu adds a contrast-filled artery that
      bright beside the tibia.
  segment SCAN --out LABELS.nii.gz [--preset NAME] [--recipe FILE] [--roi i0,j0,k0,i1,j1,k1]
          [--bubble i,j,k,r_mm[,label]]... [--iterations N] [--lower HU --upper HU --smoothness S] [--label N]
          [--report REPORT.json] [--series UID] [--replace-defective] [--truth LABELS --truth-label N]
          [--save-recipe FILE] [--bits 8|16] [--auto-bubbles] [--solidify] [--trim-edges]
          [--split-joints] [--strokes STROKES.nii.gz] [--set STAGE.FIELD=VALUE]...
      Scan -> filters -> intensity region -> region competition -> hole filling -> largest component.
      --auto-bubbles: a bubble in each bone of the bone probability map not seeded yet, each its own label
      (its bright voxels split where bones meet at a narrow neck: suggest_bubbles).
      --solidify: the whole bone (marrow and cancellous cavities filled in 3D inside a wrap of the
      cortex; --set solidify.closing_mm=R sets the wrap's radius; the scan's thin cortex the snake
      left out, at the intensity region's lower threshold, closes the shell within rim_mm, 10 mm).
      Bubbles with a label grow that bone; bones of different labels compete (several in one run).
      --trim-edges: the partial-volume halo off the bones' surfaces (voxels facing the background
      below 0.15 of the way from the darkest to the brightest voxel within 3 mm, up to 3 mm deep).
      --split-joints: where labels touch, the boundary moves to the bone's narrowest neck between them.
      --strokes: a random forest trained on painted strokes (1 = bone, 2 = not bone) gives the bone
      probability map instead of the thresholds (classify).
      --truth: the Dice of --truth-label (default the recipe's label), and of every label after each
      stage that changes the labels (a table, and dice_per_label in the report).
  mesh LABELS --out DIR [--label N[,M...] | --all-labels] [--surface smooth|sds|sqcs] [--preset BONE] [--tet-size MM]
          [--quality Q] [--formats {formats}] [--materials homogeneous|hu
          --scan SCAN] [--name NAME] [--quadratic] [--no-tets] [--report REPORT.json]
          [--set STAGE.FIELD=VALUE]...
      Label map -> surface (SMOOTH/SDS/SQCS, remeshed, validated and repaired) -> TetGen -> sliver
      removal -> exported files. Several labels: one body (ELSET, material) each, kept apart where they touch.
  run RECIPE.json [--scan SCAN [--series UID]] [--out LABELS] [--report REPORT.json]
          [--truth LABELS --truth-label N] [--set STAGE.FIELD=VALUE]...
      Replay a recipe (as saved by segment --save-recipe or written by phantom, or the provenance
      of a file OsteoMesh exported: run tibia.inp); a recipe may run from the scan to the deck. --set (segment, mesh, run) sets any parameter of the recipe's first
      stage of that id, e.g. --set aniso.iterations=10 --set tetgen.size_mm=3 --set 'export.formats=["inp","vtu"]'.
  replay PROJECT.osteo --out DIR [--scan OTHER [--series UID] [--truth LABELS --truth-label N]]
          [--mesh [--formats {formats}]]
          [--report REPORT.json] [--bits 8|16] [--set STAGE.FIELD=VALUE]...
      Rebuild a workstation project headless: its scan read, every crop, filter and label edit
      applied in order; writes DIR/labels.nii.gz, the label map the session left, voxel for voxel.
      --mesh: its surfaces, tetrahedra and exports with the project's own settings, into DIR.
      --scan OTHER: the session's recipe (filters, the snake as it ran, clean-up; ROI and bubbles in
      world mm) run on another scan of the same patient position; hand edits do not transfer.
  batch MANIFEST.csv --recipe RECIPE.json --out DIR [--row N] [--emit slurm [--cpus N] [--mem SIZE]]
      One recipe over a cohort: MANIFEST.csv has a header naming id and scan (and optionally series,
      truth, truth_label, and STAGE.FIELD columns that set a parameter for their row, e.g.
      region_competition.bubbles_mm); each row runs in its own process into DIR/ID/ (labels,
      report, meshes, log.txt). Rows already done are skipped (rerun to resume); DIR/summary.csv
      lists each row's status, time, memory, voxels, Dice and mesh quality (with a truth column,
      DIR/dice_per_label.csv each row's Dice per label, one line each). --row N runs row N only;
      --emit slurm writes DIR/batch.sbatch, a SLURM job array whose task N runs row N.
  dice A B [--label N] [--label-b M]
      Dice overlap of label N in A and label M (default N) in B; without --label, of every label
      either map holds (one line each, with its name and voxel counts, and their mean).
  presets
      The per-bone presets and their parameters' sources.
  stages
      Every recipe stage and its parameters (STAGE.FIELD = default  [range]  help), as recipes,
      --set and the workstation's panels read them.
)";

}  // namespace

int main(int argc, char** argv) {
  using namespace osteo::cli;
  const std::map<std::string, std::function<int(const Argv&)>> commands{
      {"info", infoCommand},       {"series", seriesCommand}, {"convert", convertCommand}, {"phantom", phantomCommand},
      {"segment", segmentCommand}, {"run", runCommand},       {"mesh", meshCommand},       {"dice", diceCommand},
      {"presets", presetsCommand}, {"replay", replayCommand}, {"stages", stagesCommand},   {"batch", batchCommand}};
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::string usage = kUsage;
    for (size_t at; (at = usage.find("{formats}")) != std::string::npos;)
      usage.replace(at, 9, osteo::exporter::exportFormatIds());
    std::fputs(usage.c_str(), argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  osteo::io::quietLibraries();
  auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::fprintf(stderr, "osteomesh-cli: unknown command '%s' (try --help)\n", argv[1]);
    return 2;
  }
  try {
    return it->second(Argv(argv + 2, argv + argc));
  } catch (...) {  // the promise holds for what a library throws too: one line, exit 2
    std::fprintf(stderr, "osteomesh-cli: error: %s\n", osteo::currentExceptionMessage().c_str());
    return 2;
  }
}
