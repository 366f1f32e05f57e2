#include "Commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "CommandSupport.h"
#include "base/AtomicFile.h"
#include "base/Guard.h"
#include "base/JsonInteger.h"
#include "base/JsonText.h"
#include "base/Memory.h"
#include "base/Numbers.h"
#include "io/ImageFile.h"
#include "io/LabelMapFile.h"
#include "io/Scan.h"
#include "io/SliceCheck.h"
#include "phantom/LimbPhantom.h"
#include "base/ParamsJson.h"
#include "pipeline/StageCatalogue.h"
#include "pipeline/Presets.h"
#include "pipeline/SegmentPipeline.h"

namespace osteo::cli {
namespace {

namespace fs = std::filesystem;

std::string orUnrecorded(const std::string& s) { return s.empty() ? "(not recorded)" : s; }
std::string orUnrecorded(double v, const char* unit) {
  if (v == 0) return "(not recorded)";
  char b[64];
  std::snprintf(b, sizeof b, "%g%s", v, unit);
  return b;
}

void printInfo(const io::ScanInfo& i) {
  auto row = [](const char* k, const std::string& v) { std::printf("  %-22s %s\n", k, v.c_str()); };
  char b[128];
  std::printf("Scan %s (%s)\n", i.source.c_str(), i.format.c_str());
  if (!i.seriesUid.empty()) std::printf("  %-22s %s\n", "SeriesInstanceUID", i.seriesUid.c_str());
  std::printf("ACQUISITION PARAMETERS\n");
  row("Modality", orUnrecorded(i.modality));
  row("Manufacturer", orUnrecorded(i.manufacturer));
  row("ManufacturerModelName", orUnrecorded(i.model));
  row("KVP", orUnrecorded(i.kvp, " kV"));
  row("XRayTubeCurrent", orUnrecorded(i.tubeCurrentMa, " mA"));
  row("Exposure", orUnrecorded(i.exposureMas, " mAs"));
  row("ScanOptions", orUnrecorded(i.scanOptions));
  std::snprintf(b, sizeof b, "%.4g mm (median of slice positions)", i.sliceSpacingMm);
  row("SpacingBetweenSlices", b);
  row("SliceThickness", orUnrecorded(i.sliceThicknessMm, " mm"));
  std::snprintf(b, sizeof b, "%.6g x %.6g mm", i.pixelSpacingMm[0], i.pixelSpacingMm[1]);
  row("PixelSpacing (x, y)", b);
  std::printf("3D IMAGE PARAMETERS\n");
  row("Rows", std::to_string(i.rows));
  row("Columns", std::to_string(i.columns));
  row("NumberOfSlices", std::to_string(i.slices));
  row("BitDepth", i.bitsStored ? std::to_string(i.bitsStored) + " stored / " + std::to_string(i.bitsAllocated) + " allocated"
                               : "(not recorded)");
  if (i.rescaleSlope != 1 || i.rescaleIntercept != 0) {
    std::snprintf(b, sizeof b, "HU = %g * stored + %g", i.rescaleSlope, i.rescaleIntercept);
    row("Rescale", b);
  }
  std::snprintf(b, sizeof b, "%.1f MB (int16 HU)", double(i.memoryBytes) / (1024.0 * 1024.0));
  row("VolumeMemoryUsage", b);
  std::printf("SLICE CHECK\n");
  if (i.issues.empty()) std::printf("  no gaps, uniform spacing, no defective slices\n");
  for (const auto& s : i.issues)
    std::printf("  %-14s slice %lld: %s: %s\n", s.file.empty() ? "-" : s.file.c_str(), (long long)s.slice,
                io::toString(s.kind), s.detail.c_str());
  if (!io::defectiveSlices(i).empty())
    std::printf("  -> replace defective slices by interpolation: convert/segment --replace-defective\n");
}

Result<io::Scan> loadScan(const std::string& path, const std::string& series, bool replaceDefective) {
  TaskContext ctx;
  auto scan = io::readScan(path, series, ctx);
  if (!scan) return scan;
  if (replaceDefective)
    if (auto s = io::replaceSlices(scan->volume, io::defectiveSlices(scan->info)); !s) return s.error();
  return scan;
}

Status applyOverrides(pipeline::Recipe& r, const Args& a) {
  using namespace segmentation;
  if (a.has("roi")) {
    auto v = wholeNumbers(a.get("roi"), 6, "--roi");
    if (!v) return v.error();
    image::CropParams c;
    for (int i = 0; i < 6; ++i) c.roi[i] = (*v)[i];
    if (auto* existing = r.find<image::CropParams>()) {
      *existing = c;
    } else {
      // After the stages that work on the whole scan, before the first filter.
      auto it = r.stages.begin();
      while (it != r.stages.end() &&
             (std::holds_alternative<io::ReplaceSlicesParams>(*it) || std::holds_alternative<TableRemovalParams>(*it)))
        ++it;
      r.stages.insert(it, c);
    }
  }
  if (a.has("replace-defective") && !r.find<io::ReplaceSlicesParams>()) r.stages.insert(r.stages.begin(), io::ReplaceSlicesParams{});
  if (a.has("auto-bubbles") && !r.find<SuggestBubblesParams>()) {
    auto it = std::find_if(r.stages.begin(), r.stages.end(),
                           [](const pipeline::Stage& s) { return std::holds_alternative<SnakeParams>(s); });
    if (it == r.stages.end()) return badInput("--auto-bubbles needs a recipe with a region_competition stage");
    r.stages.insert(it, SuggestBubblesParams{});
  }
  if (a.has("solidify") && !r.find<SolidifyParams>()) {
    // Right after the snake and its hole filling, before the clean-up keeps the largest piece.
    auto it = std::find_if(r.stages.begin(), r.stages.end(), [](const pipeline::Stage& s) {
      return std::holds_alternative<SnakeParams>(s) || std::holds_alternative<HoleFillParams>(s);
    });
    if (it == r.stages.end()) return badInput("--solidify needs a recipe with a region_competition stage");
    while (it != r.stages.end() && (std::holds_alternative<SnakeParams>(*it) || std::holds_alternative<HoleFillParams>(*it))) ++it;
    SolidifyParams solid;
    if (const auto* ir = r.find<IntensityRegionParams>()) solid.rimHu = ir->lower;  // the rim: as bright as the bone threshold
    r.stages.insert(it, solid);
  }
  if (a.has("strokes")) {
    // The classifier, trained on the strokes, gives the probability map in place of the thresholds.
    ClassifyParams c;
    c.strokes = a.get("strokes");
    auto it = std::find_if(r.stages.begin(), r.stages.end(), [](const pipeline::Stage& s) {
      return std::holds_alternative<IntensityRegionParams>(s) || std::holds_alternative<ClassifyParams>(s);
    });
    if (it != r.stages.end()) *it = c;
    else {
      it = std::find_if(r.stages.begin(), r.stages.end(), [](const pipeline::Stage& s) { return std::holds_alternative<SnakeParams>(s); });
      if (it == r.stages.end()) return badInput("--strokes needs a recipe with a region_competition stage");
      r.stages.insert(it, c);
    }
  }
  // Before the clean-up: the labels' pieces are final only once their edges are trimmed and their
  // joints split.
  auto beforeCleanup = [&r](pipeline::Stage stage, const char* flag) -> Status {
    auto it = std::find_if(r.stages.begin(), r.stages.end(),
                           [](const pipeline::Stage& s) { return std::holds_alternative<ComponentsParams>(s); });
    if (it == r.stages.end() && !r.find<SnakeParams>())
      return badInput(std::string("--") + flag + " needs a recipe with a region_competition stage");
    r.stages.insert(it, std::move(stage));
    return ok();
  };
  if (a.has("trim-edges") && !r.find<EdgeTrimParams>())
    if (auto s = beforeCleanup(EdgeTrimParams{}, "trim-edges"); !s) return s;
  if (a.has("split-joints") && !r.find<JointSplitParams>())
    if (auto s = beforeCleanup(JointSplitParams{}, "split-joints"); !s) return s;
  auto* snake = r.find<SnakeParams>();
  if (a.has("bubble") || a.has("iterations")) {
    if (!snake) return badInput("the recipe has no region_competition stage for --bubble/--iterations");
    if (a.has("bubble")) snake->bubbles.clear();
    for (const auto& b : a.all("bubble")) {  // i,j,k,r_mm[,label]
      std::vector<std::string> parts;
      for (size_t from = 0;;) {
        const size_t comma = b.find(',', from);
        parts.push_back(b.substr(from, comma == std::string::npos ? std::string::npos : comma - from));
        if (comma == std::string::npos) break;
        from = comma + 1;
      }
      if (parts.size() != 4 && parts.size() != 5)
        return badInput("--bubble takes i,j,k,radius_mm or i,j,k,radius_mm,label, not '" + b + "'");
      auto ijk = wholeNumbers(parts[0] + "," + parts[1] + "," + parts[2], 3, "--bubble i,j,k");
      if (!ijk) return ijk.error();
      auto radius = parseNumber(parts[3], "--bubble radius (mm)", 1e-3, 1e4);
      if (!radius) return radius.error();
      auto label = parts.size() == 5 ? parseInteger(parts[4], "--bubble label", 1, 255) : Result<int64_t>(0);
      if (!label) return label.error();
      snake->bubbles.push_back({{(*ijk)[0], (*ijk)[1], (*ijk)[2]}, *radius, uint8_t(*label)});
    }
    if (a.has("iterations")) {
      auto v = parseInteger(a.get("iterations"), "--iterations", 0, 100000000);
      if (!v) return v.error();
      snake->iterations = int(*v);
    }
  }
  if (a.has("lower") || a.has("upper") || a.has("smoothness")) {
    auto* ir = r.find<IntensityRegionParams>();
    if (!ir) return badInput("the recipe has no intensity_region stage for --lower/--upper/--smoothness");
    const double lower = ir->lower;
    for (auto [flag, field] : {std::pair{"lower", &ir->lower}, {"upper", &ir->upper}, {"smoothness", &ir->smoothness}})
      if (a.has(flag)) {
        auto v = parseNumber(a.get(flag), std::string("--") + flag);
        if (!v) return v.error();
        *field = *v;
      }
    for (auto& s : r.stages)  // a rim at the bone threshold follows it
      if (auto* solid = std::get_if<SolidifyParams>(&s); solid && solid->rimHu == lower) solid->rimHu = ir->lower;
  }
  if (a.has("label")) {
    auto n = labelValue(a, "label", "");
    if (!n) return n.error();
    r.label = LabelTable::bones().find(*n).value_or(Label{*n, "label " + std::to_string(int(*n))});
  }
  return ok();
}

}  // namespace

int infoCommand(const Argv& argv) {
  auto a = parseOr(argv, {"series"}, {"json"}, 1, "info SCAN [--series UID] [--json]");
  if (!a) return fail(a.error());
  auto scan = loadScan(a->positional()[0], a->get("series"), false);
  if (!scan) return fail(scan.error());
  if (a->has("json"))
    std::cout << jsonText(pipeline::scanInfoToJson(scan->info), 2) << "\n";
  else
    printInfo(scan->info);
  return 0;
}

int seriesCommand(const Argv& argv) {
  auto a = parseOr(argv, {}, {}, 1, "series FOLDER");
  if (!a) return fail(a.error());
  auto list = io::listDicomSeries(a->positional()[0]);
  if (!list) return fail(list.error());
  if (list->empty()) return fail(badInput("no DICOM series in " + a->positional()[0]));
  for (const auto& s : *list)
    std::printf("%s  %s  %lld files  %s\n", s.uid.c_str(), s.modality.c_str(), (long long)s.files, s.description.c_str());
  return 0;
}

int convertCommand(const Argv& argv) {
  auto a = parseOr(argv, {"out", "series"}, {"replace-defective"}, 1,
                   "convert SCAN --out FILE [--series UID] [--replace-defective]");
  if (!a) return fail(a.error());
  if (!a->has("out")) return fail(badInput("convert needs --out FILE"));
  auto scan = loadScan(a->positional()[0], a->get("series"), a->has("replace-defective"));
  if (!scan) return fail(scan.error());
  if (auto gaps = io::refuseGaps(scan->info); !gaps) return fail(gaps.error());
  if (auto s = io::writeImage(scan->volume, a->get("out")); !s) return fail(s.error());
  std::printf("wrote %s\n", a->get("out").c_str());
  return 0;
}

int phantomCommand(const Argv& argv) {
  auto a = parseOr(argv, {"out", "seed", "size", "vessel-hu"}, {}, 0, "phantom --out DIR [--seed N] [--size NX,NY,NZ] [--vessel-hu HU]");
  if (!a) return fail(a.error());
  if (!a->has("out")) return fail(badInput("phantom needs --out DIR"));
  phantom::LimbPhantomParams p;
  if (a->has("seed")) {
    auto seed = parseInteger(a->get("seed"), "--seed", 0, std::numeric_limits<int64_t>::max());
    if (!seed) return fail(seed.error());
    p.seed = uint64_t(*seed);
  }
  if (a->has("size")) {
    auto v = wholeNumbers(a->get("size"), 3, "--size");
    if (!v) return fail(v.error());
    p.nx = (*v)[0];
    p.ny = (*v)[1];
    p.nz = (*v)[2];
  }
  if (a->has("vessel-hu")) {
    auto hu = parseNumber(a->get("vessel-hu"), "--vessel-hu", 0, 3071);
    if (!hu) return fail(hu.error());
    p.vesselHu = *hu;
  }
  if (auto s = osteo::validate(p); !s) return fail(s.error());
  const fs::path dir = fs::absolute(a->get("out"));
  FileSet outputs;  // the folder, the scan, its truth and its recipe appear together or not at all
  if (auto s = outputs.makeFolder(dir.string()); !s) return fail(s.error());
  const auto ph = phantom::makeLimbPhantom(p);
  const auto bones = segmentation::LabelTable::bones();
  const std::string scanPath = (dir / "phantom.nii.gz").string(), truthPath = (dir / "phantom-truth.nii.gz").string();
  auto scanTmp = outputs.stage(scanPath);
  if (!scanTmp) return fail(scanTmp.error());
  if (auto s = io::writeImage(ph.scan, *scanTmp); !s) return fail(s.error());
  if (auto s = io::stageLabelMap(outputs, {ph.truth, {{*bones.find(phantom::kTibiaLabel), *bones.find(phantom::kFibulaLabel)}}},
                                 truthPath);
      !s)
    return fail(s.error());
  auto recipe = pipeline::loadPreset("tibia");
  if (!recipe) return fail(recipe.error());
  recipe->scan = scanPath;
  recipe->output = (dir / "phantom-labels.nii.gz").string();
  recipe->stages.insert(recipe->stages.begin(), segmentation::TableRemovalParams{});
  recipe->find<segmentation::SnakeParams>()->bubbles = ph.tibiaBubbles;
  // The phantom's edges are blurred between muscle (50 HU) and cortex (1300 HU); a lower threshold
  // at their midpoint puts the contour where the truth has its boundary (the preset's 170 HU sits
  // about one voxel outside it).
  recipe->find<segmentation::IntensityRegionParams>()->lower = 650;
  recipe->find<segmentation::SolidifyParams>()->rimHu = 650;  // solidify's rim at the same bone threshold
  const std::string recipePath = (dir / "phantom-recipe.json").string();
  if (auto s = outputs.stageText(recipePath, pipeline::recipeText(*recipe)); !s) return fail(s.error());
  if (auto s = outputs.commit(); !s) return fail(s.error());
  std::printf("wrote %s\nwrote %s (tibia = %d, fibula = %d)\nwrote %s\n", scanPath.c_str(), truthPath.c_str(),
              phantom::kTibiaLabel, phantom::kFibulaLabel, recipePath.c_str());
  return 0;
}

int segmentCommand(const Argv& argv) {
  auto a = parseOr(argv,
                   {"out", "preset", "recipe", "roi", "bubble", "iterations", "lower", "upper", "smoothness", "label",
                    "report", "series", "truth", "truth-label", "save-recipe", "bits", "set", "strokes"},
                   {"replace-defective", "solidify", "auto-bubbles", "trim-edges", "split-joints"}, 1, "segment SCAN --out LABELS [options] (see --help)");
  if (!a) return fail(a.error());
  if (a->has("preset") && a->has("recipe")) return fail(badInput("give --preset or --recipe, not both"));
  auto recipe = a->has("recipe") ? pipeline::loadRecipe(a->get("recipe")) : pipeline::loadPreset(a->get("preset", "tibia"));
  if (!recipe) return fail(recipe.error());
  recipe->scan = a->positional()[0];
  recipe->seriesUid = a->get("series", recipe->seriesUid);
  recipe->output = a->get("out");
  if (auto s = applyOverrides(*recipe, *a); !s) return fail(s.error());
  return execute(*recipe, *a);
}

int meshCommand(const Argv& argv) {
  auto a = parseOr(argv,
                   {"out", "label", "surface", "tet-size", "quality", "formats", "materials", "scan", "report", "preset",
                    "name", "set"},
                   {"no-tets", "quadratic", "all-labels"}, 1, "mesh LABELS --out DIR [options] (see --help)");
  if (!a) return fail(a.error());
  if (!a->has("out")) return fail(badInput("mesh needs --out DIR"));
  pipeline::Recipe r;
  r.labels = a->positional()[0];
  r.scan = a->get("scan");
  auto map = io::readLabelMap(r.labels);
  if (!map) return fail(map.error());
  surface::SurfaceParams sp;
  if (a->has("label") && a->has("all-labels")) return fail(badInput("give --label or --all-labels, not both"));
  if (a->has("all-labels")) {
    std::array<bool, 256> present{};
    for (uint8_t v : map->labels.data) present[v] = true;
    for (int v = 1; v < 256; ++v)
      if (present[size_t(v)]) sp.labels.push_back(v);
    if (sp.labels.empty()) return fail(badInput("the label map " + r.labels + " holds no labelled voxel"));
  } else if (a->has("label")) {
    std::stringstream in(a->get("label"));
    for (std::string item; std::getline(in, item, ',');) {
      auto v = parseInteger(item, "--label (a label value, or N,M,...)", 1, 255);
      if (!v) return fail(v.error());
      sp.labels.push_back(int(*v));
    }
  } else if (map->table.labels.size() == 1) {
    sp.labels = {map->table.labels[0].value};
  } else {
    std::string known;
    for (const auto& l : map->table.labels) known += " " + std::to_string(l.value) + " (" + l.name + ")";
    return fail(badInput("the label map holds several labels; choose with --label N[,M...] or --all-labels:" + known));
  }
  sp.label = sp.labels.front();
  if (sp.labels.size() == 1) sp.labels.clear();
  if (auto l = map->table.find(uint8_t(sp.label))) r.label = *l;
  if (a->has("surface")) {
    try {
      sp.recipe = nlohmann::json(a->get("surface")).get<surface::SurfaceRecipeKind>();
    } catch (const std::exception& e) {
      return fail(badInput(std::string("--surface: ") + e.what()));
    }
  }
  if (a->has("preset")) {  // the bone's surface tables (reference Tables 9.6, 9.7)
    auto preset = pipeline::loadPresetFile(a->get("preset"));
    if (!preset) return fail(preset.error());
    sp = preset->surfaceFor(sp);
  }
  r.stages.push_back(sp);
  if (!a->has("no-tets")) {
    volmesh::TetParams tp;
    for (auto [flag, field] : {std::pair{"tet-size", &tp.sizeMm}, {"quality", &tp.radiusEdge}})
      if (a->has(flag)) {
        auto v = parseNumber(a->get(flag), std::string("--") + flag);
        if (!v) return fail(v.error());
        *field = *v;
      }
    r.stages.push_back(tp);
  }
  pipeline::ExportParams ep;
  ep.directory = a->get("out");
  ep.name = a->get("name", !sp.labels.empty() ? "bones" : r.label.name.empty() ? "bone" : r.label.name);
  if (a->has("no-tets")) ep.formats = {"stl"};
  if (a->has("formats")) ep.formats = formatList(a->get("formats"));
  ep.load.quadratic = a->has("quadratic");
  if (a->has("materials")) {
    try {
      ep.materials.mode = nlohmann::json(a->get("materials")).get<exporter::MaterialMode>();
    } catch (const std::exception& e) {
      return fail(badInput(std::string("--materials: ") + e.what()));
    }
  }
  r.stages.push_back(ep);
  for (const auto& st : r.stages)
    if (auto s = std::visit([](const auto& p) { return osteo::validate(p); }, st); !s) return fail(s.error());
  return execute(r, *a, &*map);
}

int runCommand(const Argv& argv) {
  auto a = parseOr(argv, {"report", "truth", "truth-label", "set", "scan", "series", "out"}, {}, 1,
                   "run RECIPE.json [--scan SCAN [--series UID]] [--out LABELS] [--report REPORT.json]");
  if (!a) return fail(a.error());
  auto recipe = pipeline::loadRecipe(a->positional()[0]);
  if (!recipe) return fail(recipe.error());
  if (a->has("scan")) {  // the recipe on another scan (its positions in world mm transfer)
    recipe->scan = a->get("scan");
    recipe->seriesUid = a->get("series");
    recipe->labels.clear();
  }
  if (a->has("out")) recipe->output = a->get("out");
  if (recipe->scan.empty() && recipe->labels.empty()) return fail(badInput("the recipe names neither a scan nor a label map"));
  return execute(*recipe, *a);
}

namespace {

// Without --label: every label of either map, one line each (the names are A's, else B's, else the
// bones'), and their mean.
int dicePerLabelCommand(const io::LabelMap& x, const io::LabelMap& y) {
  auto all = pipeline::dicePerLabel(x.labels, y.labels);
  if (!all) return fail(all.error());
  std::printf("%5s  %-16s %8s %12s %12s\n", "label", "name", "dice", "voxels A", "voxels B");
  double sum = 0;
  for (const auto& o : *all) {
    const std::string name = segmentation::nameOf(o.label, x.table, y.table);
    std::printf("%5d  %-16s %8.4f %12lld %12lld\n", o.label, name.c_str(), o.dice(), (long long)o.voxelsA, (long long)o.voxelsB);
    sum += o.dice();
  }
  std::printf("mean Dice of %zu labels: %.4f\n", all->size(), sum / double(all->size()));
  return 0;
}

}  // namespace

int diceCommand(const Argv& argv) {
  auto a = parseOr(argv, {"label", "label-b"}, {}, 2, "dice A B [--label N] [--label-b M]");
  if (!a) return fail(a.error());
  if (!a->has("label") && !a->has("label-b")) {
    auto x = io::readLabelMap(a->positional()[0]);
    if (!x) return fail(x.error());
    auto y = io::readLabelMap(a->positional()[1]);
    if (!y) return fail(y.error());
    return dicePerLabelCommand(*x, *y);
  }
  auto la = labelValue(*a, "label", "1");
  if (!la) return fail(la.error());
  auto lb = labelValue(*a, "label-b", a->get("label", "1"));
  if (!lb) return fail(lb.error());
  auto x = io::readLabelMap(a->positional()[0]);
  if (!x) return fail(x.error());
  auto y = io::readLabelMap(a->positional()[1]);
  if (!y) return fail(y.error());
  auto d = pipeline::dice(x->labels, *la, y->labels, *lb);
  if (!d) return fail(d.error());
  std::printf("%.6f\n", *d);
  return 0;
}

int presetsCommand(const Argv& argv) {
  auto a = parseOr(argv, {}, {}, 0, "presets");
  if (!a) return fail(a.error());
  std::printf("presets in %s\n", pipeline::presetDirectory().c_str());
  for (const auto& name : pipeline::presetNames()) {
    auto p = pipeline::loadPresetFile(name);
    if (!p) return fail(p.error());
    std::printf("  %-8s %s\n", name.c_str(), p->description.c_str());
  }
  return 0;
}

int stagesCommand(const Argv& argv) {
  auto a = parseOr(argv, {}, {}, 0, "stages");
  if (!a) return fail(a.error());
  std::fputs(pipeline::catalogueText().c_str(), stdout);
  return 0;
}

}  // namespace osteo::cli
