#include "pipeline/SegmentPipeline.h"
#include "pipeline/StageMemory.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "base/JsonText.h"
#include "base/Memory.h"
#include "io/LabelMapFile.h"
#include "phantom/LimbPhantom.h"
#include "pipeline/FilterChain.h"
#include "base/ParamsJson.h"
#include "segmentation/LabelCompetition.h"

namespace osteo::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
using image::FloatVolume;
using image::LabelVolume;

double mb(int64_t bytes) { return double(bytes) / (1024.0 * 1024.0); }

template <class T>
int64_t countValue(const image::Volume<T>& v, T value) {
  int64_t n = 0;
  for (const T& x : v.data) n += x == value;
  return n;
}

// Everything the stages work on. The full scan is released once the working image exists.
struct State {
  io::Scan scan;
  Geometry fullGrid;
  image::Box roi;                 // of the working image, in scan voxels
  std::optional<FloatVolume> work;  // filtered intensities on the ROI
  std::optional<FloatVolume> speed; // bone probability map on the ROI
  std::vector<segmentation::Bubble> suggested;  // by suggest_bubbles, for the snake
  std::vector<segmentation::Bubble> seeds;      // the snake's bubbles (scan voxels), for the clean-up
  std::optional<LabelVolume> mask;  // binary result on the ROI (1 = bone)
  // Where the scan is at or above the solidify stage's rim_hu, on the box rimBox of the scan: kept as
  // bits when the scan itself is released for the filtered image.
  std::vector<bool> rimBright;
  image::Box rimBox;
  // The scan on the ROI, kept for the trim_edges stages when the scan itself is released, until the
  // last of them has run.
  std::optional<image::ScanVolume> trimScan;
  int64_t trimsLeft = 0;
  std::optional<LabelVolume> labels;  // on the full grid, for the mesh stages
  segmentation::LabelTable table;
  std::optional<surface::LabelSurfaces> surfaces;  // one body per meshed label
  std::optional<TetResult> tets;
  const Recipe* recipe = nullptr;
  const RunOptions* options = nullptr;

  // The label map the mesh stages work on: the loaded one, or the segmentation's on the full grid.
  Result<LabelVolume*> ensureLabels() {
    if (labels) return &*labels;
    if (!mask) return badInput("the mesh stages need a label map: segment first or start from --labels");
    labels = LabelVolume(fullGrid);
    image::paste(*labels, *mask, roi);
    table = segmentedTable();
    return &*labels;
  }

  // The labels the snake grew: the recipe's own and those its bubbles carry.
  segmentation::LabelTable segmentedTable() const {
    return segmentation::tableFor(segmentation::labelsIn(*mask), recipe->namedLabels());
  }

  FloatVolume& ensureWork() {
    if (!work) {
      keepRimBright();
      trimsLeft = std::count_if(recipe->stages.begin(), recipe->stages.end(), [](const pipeline::Stage& s) {
        return std::holds_alternative<segmentation::EdgeTrimParams>(s);
      });
      if (trimsLeft) trimScan = image::crop(scan.volume, roi);
      FloatVolume w;
      if (roi.lo == Index3{0, 0, 0} && roi.size() == scan.volume.geom.dims) {
        // The whole scan: converted page by page, never resident twice.
        w.geom = scan.volume.geom;
        w.data = convertReleasing<float>(std::move(scan.volume.data), [](int16_t v) { return float(v); });
      } else {
        w = image::cropAs<float>(scan.volume, roi);
      }
      std::vector<int16_t>().swap(scan.volume.data);
      work = std::move(w);
    }
    return *work;
  }
  // The first solidify stage with a rim: its threshold is the one kept.
  const segmentation::SolidifyParams* rimStage() const {
    for (const auto& s : recipe->stages)
      if (const auto* p = std::get_if<segmentation::SolidifyParams>(&s); p && p->rimMm > 0) return p;
    return nullptr;
  }
  void keepRimBright() {
    const auto* solid = rimStage();
    if (!solid) return;
    rimBox = roi;
    const Index3 n = roi.size();
    rimBright.assign(size_t(n[0] * n[1] * n[2]), false);
    size_t o = 0;
    for (int64_t k = roi.lo[2]; k <= roi.hi[2]; ++k)
      for (int64_t j = roi.lo[1]; j <= roi.hi[1]; ++j)
        for (int64_t i = roi.lo[0]; i <= roi.hi[0]; ++i) rimBright[o++] = scan.volume.at(i, j, k) >= solid->rimHu;
  }
  // The rim test of the mask (on the ROI), from the bits kept.
  segmentation::RimTest rimTest() const {
    if (rimBright.empty()) return {};
    return [this](const Index3& at) {
      Index3 s;
      for (int a = 0; a < 3; ++a) {
        s[a] = at[a] + roi.lo[a] - rimBox.lo[a];
        if (s[a] < 0 || s[a] > rimBox.hi[a] - rimBox.lo[a]) return false;
      }
      const Index3 n = rimBox.size();
      return bool(rimBright[size_t(s[0] + n[0] * (s[1] + n[1] * s[2]))]);
    };
  }
};

using StageOutcome = Result<nlohmann::json>;

StageOutcome needsMask(const char* id) {
  return badInput(std::string(id) + " needs the snake's result: put it after region_competition");
}

// Voxels per label of a segmentation: {"6": n, ...}.
nlohmann::json voxelsPerLabel(const LabelVolume& m) {
  std::array<int64_t, 256> n{};
  for (uint8_t v : m.data) ++n[v];
  nlohmann::json out = nlohmann::json::object();
  for (int v = 1; v < 256; ++v)
    if (n[size_t(v)]) out[std::to_string(v)] = n[size_t(v)];
  return out;
}

// A probability map's figures: its voxels and those on the bone side.
nlohmann::json probabilityFigures(const FloatVolume& speed) {
  int64_t bone = 0;
  for (float v : speed.data) bone += v > 0;
  return nlohmann::json{{"voxels", speed.geom.voxelCount()}, {"positive_voxels", bone}};
}

// A clean-up stage's figures: what it changed and the bone left, per label.
nlohmann::json cleanupFigures(const char* what, int64_t changed, const LabelVolume& m) {
  return nlohmann::json{{what, changed}, {"voxels_per_label", voxelsPerLabel(m)}};
}

// A snake's world seeds (bubbles_mm) on the scan's grid.
Result<std::vector<segmentation::Bubble>> worldBubbles(const segmentation::SnakeParams& p, const Geometry& grid) {
  std::vector<segmentation::Bubble> out;
  for (const auto& b : p.bubblesMm) {
    for (double v : {b.center[0], b.center[1], b.center[2], b.radiusMm})
      if (!std::isfinite(v)) return badInput("region_competition: bubbles_mm holds a number that is not finite");
    const Vec3 ix = grid.toIndex({b.center[0], b.center[1], b.center[2]});
    segmentation::Bubble bubble{{}, b.radiusMm, b.label};
    for (int a = 0; a < 3; ++a) {
      if (!(std::abs(ix[a]) < 1e9)) return badInput("region_competition: a bubble_mm lies far outside the scan");
      bubble.center[size_t(a)] = std::llround(ix[a]);
    }
    out.push_back(bubble);
  }
  return out;
}

struct Runner {
  State& st;
  TaskContext& ctx;

  StageOutcome operator()(const io::ReplaceSlicesParams& p) {
    if (st.labels && !st.mask) return badInput("image stages need a scan, not a label map");
    if (st.work) return badInput("replace_slices must come before the image stages");
    std::vector<int64_t> slices = p.slices;
    if (p.defective)
      for (int64_t k : io::defectiveSlices(st.scan.info)) slices.push_back(k);
    if (auto s = io::replaceSlices(st.scan.volume, slices); !s) return s.error();
    nlohmann::json names = nlohmann::json::array();
    for (int64_t k : slices)
      names.push_back(k < int64_t(st.scan.info.sliceFiles.size()) ? st.scan.info.sliceFiles[k] : std::to_string(k));
    return nlohmann::json{{"replaced", names}};
  }
  StageOutcome operator()(const segmentation::TableRemovalParams& p) {
    if (auto s = validate(p); !s) return s.error();
    const int64_t changed = st.work ? segmentation::removeTable(*st.work, p) : segmentation::removeTable(st.scan.volume, p);
    return nlohmann::json{{"object_voxels_removed", changed}};
  }
  StageOutcome operator()(const image::CropParams& p) {
    if (st.speed) return badInput("crop must come before intensity_region");
    const Geometry current = st.work ? st.work->geom : image::cropGeometry(st.fullGrid, st.roi);
    auto box = image::resolveBox(p, current);
    if (!box) return box.error();
    if (st.work) st.work = image::crop(*st.work, *box);
    for (int a = 0; a < 3; ++a) {
      box->lo[a] += st.roi.lo[a];
      box->hi[a] += st.roi.lo[a];
    }
    st.roi = *box;
    const Index3 n = st.roi.size();
    return nlohmann::json{{"roi_lo", st.roi.lo}, {"roi_hi", st.roi.hi}, {"voxels", n[0] * n[1] * n[2]}};
  }
  template <class P, class F>
  StageOutcome filter(const P& p, F f) {
    if (st.scan.volume.empty() && !st.work) return badInput(std::string(P::kStage) + " needs a scan");
    if (st.speed) return badInput(std::string(P::kStage) + " must come before intensity_region");
    auto out = f(std::move(st.ensureWork()), p);  // in place where the filter can
    if (!out) return out.error();
    st.work = std::move(out).value();
    return nlohmann::json{{"voxels", st.work->geom.voxelCount()}};
  }
  StageOutcome operator()(const image::StretchParams& p) {
    return filter(p, [](FloatVolume v, const image::StretchParams& q) { return image::contrastStretch(std::move(v), q); });
  }
  template <class P>
    requires std::is_constructible_v<FilterStage, P>  // aniso, Gaussian, median, Wiener, joint gaps, cortex reach
  StageOutcome operator()(const P& p) {
    auto run = [&] { return filter(p, [this](FloatVolume v, const P& q) { return applyFilter(std::move(v), FilterStage(q), ctx); }); };
    if constexpr (std::is_same_v<P, image::JointGapParams> || std::is_same_v<P, image::CortexReachParams>) {
      // These set what they find to water: the report says how much (the voxels at 0 HU they add).
      static_assert(image::kJointSpaceHu == 0 && image::kOffCortexHu == 0);
      const int64_t before = st.scan.volume.empty() && !st.work ? 0 : waterVoxels(st.ensureWork());
      auto out = run();
      if (out) (*out)["set_to_water_voxels"] = waterVoxels(*st.work) - before;
      return out;
    }
    return run();
  }
  static int64_t waterVoxels(const FloatVolume& v) { return std::count(v.data.begin(), v.data.end(), 0.0f); }
  StageOutcome operator()(const segmentation::IntensityRegionParams& p) {
    auto out = segmentation::intensityRegion(std::move(st.ensureWork()), p);  // in place
    st.work.reset();  // the snake only needs the probability map
    if (!out) return out.error();
    st.speed = std::move(out).value();
    return probabilityFigures(*st.speed);
  }
  StageOutcome operator()(const segmentation::ClassifyParams& p) {
    if (st.speed) return badInput("classify gives the bone probability map: use it or intensity_region, not both");
    FloatVolume& work = st.ensureWork();
    segmentation::Forest forest = p.model;
    if (!p.strokes.empty()) {  // trained here, on the strokes inside the ROI
      auto strokes = io::readLabelMap(p.strokes);
      if (!strokes) return strokes.error();
      if (!strokes->labels.geom.sameGrid(st.fullGrid)) return badInput("classify: the strokes " + p.strokes + " are not on the scan's grid");
      auto trained = segmentation::trainForest(work, image::crop(strokes->labels, st.roi), p, ctx);
      if (!trained) return trained.error();
      forest = std::move(trained).value();
    }
    auto out = segmentation::classify(work, forest, ctx);
    if (!out) return out.error();
    st.speed = std::move(out).value();
    st.work.reset();
    // The model is recorded, so that the recipe of the report classifies another scan without strokes.
    nlohmann::json figures = probabilityFigures(*st.speed);
    figures["model"] = forest;
    return figures;
  }
  StageOutcome operator()(const segmentation::SuggestBubblesParams& p) {
    if (!st.speed) return badInput("suggest_bubbles needs intensity_region before it");
    // The bubbles the snake will start from: a bone that holds one gets no suggestion, and with a label
    // per bone the suggestions take labels none of them has.
    std::vector<segmentation::Bubble> placed;
    if (const auto* snake = st.recipe->find<segmentation::SnakeParams>()) {
      auto world = worldBubbles(*snake, st.fullGrid);
      if (!world) return world.error();
      placed = snake->bubbles;
      placed.insert(placed.end(), world->begin(), world->end());
    }
    auto found = segmentation::suggestBubbles(*st.speed, st.roi.lo, st.fullGrid.dims, p, placed, ctx);
    if (!found) return found.error();
    st.suggested = std::move(found).value();
    segmentation::labelSuggestions(st.suggested, st.recipe->label.value, placed, st.recipe->namedLabels(), p.eachLabel);
    nlohmann::json bubbles = nlohmann::json::array();
    for (const auto& b : st.suggested) {
      nlohmann::json one = {b.center[0], b.center[1], b.center[2], b.radiusMm};
      if (b.label) one.push_back(b.label);
      bubbles.push_back(one);
    }
    return nlohmann::json{{"bubbles", bubbles}};
  }
  StageOutcome operator()(const segmentation::SnakeParams& given) {
    if (!st.speed) return badInput("region_competition needs intensity_region before it");
    if (auto s = validate(given); !s) return s.error();
    segmentation::SnakeParams p = given;
    auto world = worldBubbles(given, st.fullGrid);
    if (!world) return world.error();
    p.bubbles.insert(p.bubbles.end(), st.suggested.begin(), st.suggested.end());
    p.bubbles.insert(p.bubbles.end(), world->begin(), world->end());
    st.seeds = p.bubbles;
    for (auto& b : st.seeds)
      if (!b.label) b.label = st.recipe->label.value;
    auto rc = segmentation::LabelCompetition::create(std::move(*st.speed), p, st.roi.lo, st.recipe->label.value);
    st.speed.reset();
    if (!rc) return rc.error();
    auto status = (*rc)->run(p.iterations, ctx);
    if (!status) return status.error();
    st.mask = (*rc)->labels();
    // Numbered as the workstation's bubble list numbers them (from 1, the recipe's bubbles first).
    nlohmann::json offBone = nlohmann::json::array();
    for (size_t b : (*rc)->bubblesOffBone())
      offBone.push_back({{"bubble", b + 1}, {"center", p.bubbles[b].center}, {"label", st.seeds[b].label}});
    return nlohmann::json{{"iterations", status->iterations},
                          {"rms_change", status->rmsChange},
                          {"moved_voxels_per_iteration", status->movedVoxels},
                          {"converged", status->converged},
                          {"contested_voxels", (*rc)->contested()},
                          {"bubbles_off_bone", offBone},
                          {"labels_grown_nothing", segmentation::labelsGrownNothing(*st.mask, st.seeds, (*rc)->bubblesOffBone(), 0)},
                          {"voxels_per_label", voxelsPerLabel(*st.mask)}};
  }
  StageOutcome operator()(const segmentation::HoleFillParams& p) {
    if (!st.mask) return needsMask("fill_holes");
    auto filled = segmentation::fillHoles(*st.mask, p);
    if (!filled) return filled.error();
    return cleanupFigures("voxels_filled", *filled, *st.mask);
  }
  StageOutcome operator()(const segmentation::SolidifyParams& p) {
    if (!st.mask) return needsMask("solidify");
    if (p.rimMm > 0 && st.rimStage()->rimHu != p.rimHu)  // the bits kept are of one threshold
      return badInput("solidify: a recipe's solidify stages with a rim share one rim_hu");
    const segmentation::RimTest rim = p.rimMm > 0 ? st.rimTest() : segmentation::RimTest{};
    auto added = segmentation::solidifyLabels(*st.mask, p, ctx, rim);
    if (!added) return added.error();
    nlohmann::json figures = cleanupFigures("voxels_added", *added, *st.mask);
    figures["closing_mm_used"] = segmentation::wrapRadiusMm(p, st.mask->geom.spacing);
    return figures;
  }
  StageOutcome operator()(const segmentation::EdgeTrimParams& p) {
    if (!st.mask) return needsMask("trim_edges");
    if (!st.trimScan) return badInput("trim_edges needs the scan the label map was segmented from");
    auto trimmed = segmentation::trimEdges(*st.mask, *st.trimScan, p, ctx);
    if (!trimmed) return trimmed.error();
    if (--st.trimsLeft == 0) st.trimScan.reset();
    return cleanupFigures("voxels_trimmed", *trimmed, *st.mask);
  }
  StageOutcome operator()(const segmentation::JointSplitParams& p) {
    if (!st.mask) return needsMask("split_joints");
    auto moved = segmentation::splitJoints(*st.mask, p, ctx);
    if (!moved) return moved.error();
    return cleanupFigures("voxels_moved", *moved, *st.mask);
  }
  StageOutcome operator()(const surface::SurfaceParams& p) {
    auto labels = st.ensureLabels();
    if (!labels) return labels.error();
    // The remeshing target is the tet size of a tetgen stage that follows.
    const auto* tp = st.recipe->find<volmesh::TetParams>();
    if (tp) {  // the labels' voxel volume bounds the element count before the surfaces are made
      const auto& g = (*labels)->geom;
      std::array<bool, 256> meshed{};
      for (int l : p.labels.empty() ? std::vector<int>{p.label} : p.labels) meshed[size_t(std::clamp(l, 0, 255))] = true;
      int64_t n = 0;
      for (uint8_t v : (*labels)->data) n += meshed[v];
      if (auto c = volmesh::checkElementCount(*tp, double(n) * g.spacing[0] * g.spacing[1] * g.spacing[2]); !c) return c.error();
    }
    surface::BodiesReport bodies;
    auto r = surface::runSurfaceRecipes(**labels, p, ctx, tp ? tp->sizeMm : 0.0, &bodies);
    if (!r) return r.error();
    st.surfaces = std::move(r).value();
    return surface::toJson(*st.surfaces, bodies);
  }
  StageOutcome operator()(const volmesh::TetParams& p) {
    if (!st.surfaces) return badInput("tetgen needs a surface stage before it");
    nlohmann::json rep;
    auto r = meshBodies(*st.surfaces, p, st.options->tetgenWorker, ctx, rep);
    if (!r) return r.error();
    st.tets = std::move(r).value();
    return rep;
  }
  StageOutcome operator()(const ExportParams& p) {
    if (!st.surfaces) return badInput("export needs a surface stage before it");
    const image::ScanVolume* scan = nullptr;
    if (p.materials.mode == exporter::MaterialMode::Hu) {
      if (st.scan.volume.empty()) {  // released after cropping, or never read: read it (again)
        if (st.recipe->scan.empty()) return badInput("HU-mapped materials need the scan (--scan)");
        auto again = io::readScan(st.recipe->scan, st.recipe->seriesUid, ctx);
        if (!again) return again.error();
        st.scan = std::move(again).value();
      }
      scan = &st.scan.volume;
    }
    exporter::Provenance prov{jsonText(recipeToJson(*st.recipe))};
    FileSet own;
    FileSet& staged = st.options->outputs ? *st.options->outputs : own;
    auto files =
        exportMeshes(surface::mergedSurface(*st.surfaces), st.tets ? &*st.tets : nullptr, st.table, scan, p, prov, staged);
    if (!files) return files.error();
    if (!st.options->outputs)
      if (auto c = own.commit(); !c) return c.error();
    return nlohmann::json{{"files", *files}};
  }
  StageOutcome operator()(const segmentation::ComponentsParams& p) {
    if (!st.mask) return needsMask("components");
    const Geometry& g = st.mask->geom;
    auto removed = segmentation::cleanLabels(*st.mask, p, [&](uint8_t l) {
      std::vector<int64_t> seeds;  // the label's bubbles, on the ROI's grid
      for (const auto& b : st.seeds) {
        const Index3 c{b.center[0] - st.roi.lo[0], b.center[1] - st.roi.lo[1], b.center[2] - st.roi.lo[2]};
        if (b.label == l && g.contains(c)) seeds.push_back(g.offset(c[0], c[1], c[2]));
      }
      return seeds;
    });
    if (!removed) return removed.error();
    return cleanupFigures("voxels_removed", *removed, *st.mask);
  }
};

// The recipe's scan: a file or DICOM folder, or "phantom", the built-in phantom a workstation
// session on it records (its recipe then replays on the very same voxels).
Result<io::Scan> readRecipeScan(const Recipe& recipe, TaskContext& ctx) {
  if (recipe.scan == "phantom") return phantom::phantomScan();
  return io::readScan(recipe.scan, recipe.seriesUid, ctx);
}

// The stages after which the labels may differ: each is scored against a truth.
bool changesLabels(const Stage& s) { return std::holds_alternative<segmentation::SnakeParams>(s) || isCleanup(s); }

nlohmann::json diceByLabel(const std::vector<LabelOverlap>& overlaps) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& o : overlaps) j[std::to_string(o.label)] = o.dice();
  return j;
}

}  // namespace

Result<nlohmann::json> cleanUpLabels(image::LabelVolume& labels, const image::ScanVolume& scan, const std::vector<Stage>& stages,
                                     const std::vector<segmentation::Bubble>& seeds, TaskContext& ctx) {
  if (!labels.geom.sameGrid(scan.geom)) return badInput("the clean-up needs the label map on the scan's grid");
  Recipe recipe;
  for (const Stage& s : stages) {
    if (!isCleanup(s)) return badInput(std::string(stageId(s)) + " is not a clean-up stage");
    recipe.stages.push_back(s);
  }
  const RunOptions options;
  State st;
  st.recipe = &recipe;
  st.options = &options;
  st.fullGrid = scan.geom;
  st.roi = {{0, 0, 0}, {scan.geom.dims[0] - 1, scan.geom.dims[1] - 1, scan.geom.dims[2] - 1}};
  st.seeds = seeds;
  // The scan is read only for a rim's bright voxels and by the trims: copied only for them.
  st.trimsLeft = std::count_if(stages.begin(), stages.end(), [](const Stage& s) { return std::holds_alternative<segmentation::EdgeTrimParams>(s); });
  if (st.rimStage() || st.trimsLeft) st.scan.volume = scan;
  st.keepRimBright();
  if (st.trimsLeft) st.trimScan = std::move(st.scan.volume);
  st.mask = labels;
  Runner run{st, ctx};
  nlohmann::json figures = nlohmann::json::array();
  for (const Stage& s : stages) {
    if (ctx.cancelled()) return cancelledError();
    auto outcome = std::visit(run, s);
    if (!outcome) return outcome.error();
    (*outcome)["stage"] = stageId(s);
    figures.push_back(std::move(outcome).value());
  }
  labels = std::move(*st.mask);
  return figures;
}

nlohmann::json scanInfoToJson(const io::ScanInfo& i) {
  nlohmann::json issues = nlohmann::json::array();
  for (const auto& s : i.issues)
    issues.push_back({{"kind", io::toString(s.kind)}, {"slice", s.slice}, {"file", s.file}, {"detail", s.detail}});
  return {{"source", i.source},
          {"format", i.format},
          {"series_uid", i.seriesUid},
          {"series_description", i.seriesDescription},
          {"modality", i.modality},
          {"manufacturer", i.manufacturer},
          {"model", i.model},
          {"kvp", i.kvp},
          {"tube_current_ma", i.tubeCurrentMa},
          {"exposure_mas", i.exposureMas},
          {"scan_options", i.scanOptions},
          {"slice_spacing_mm", i.sliceSpacingMm},
          {"slice_thickness_mm", i.sliceThicknessMm},
          {"pixel_spacing_mm", {i.pixelSpacingMm[0], i.pixelSpacingMm[1]}},
          {"rows", i.rows},
          {"columns", i.columns},
          {"slices", i.slices},
          {"bits_stored", i.bitsStored},
          {"bits_allocated", i.bitsAllocated},
          {"rescale_slope", i.rescaleSlope},
          {"rescale_intercept", i.rescaleIntercept},
          {"memory_bytes", i.memoryBytes},
          {"issues", issues}};
}

Result<SegmentResult> runRecipe(const Recipe& recipe, const RunOptions& options, TaskContext& ctx, io::Scan* preloaded,
                                io::LabelMap* preloadedLabels) {
  const auto t0 = Clock::now();
  nlohmann::json stages = nlohmann::json::array();
  State st;
  st.recipe = &recipe;
  st.options = &options;
  if (recipe.label.value == 0) return badInput("the output label must be 1..255");
  const auto* ep = recipe.find<ExportParams>();
  if (ep)  // before any work: a bad format must not cost a run
    if (auto f = checkExportFormats(ep->formats, recipe.find<volmesh::TetParams>() != nullptr); !f) return f.error();
  if (!recipe.labels.empty()) {
    auto map = preloadedLabels ? Result<io::LabelMap>(std::move(*preloadedLabels)) : io::readLabelMap(recipe.labels);
    if (!map) return map.error();
    st.labels = std::move(map->labels);
    st.table = std::move(map->table);
    st.fullGrid = st.labels->geom;
    stages.push_back({{"stage", "read_labels"},
                      {"seconds", std::chrono::duration<double>(Clock::now() - t0).count()},
                      {"peak_rss_mb", mb(peakResidentBytes())},
                      {"voxels", st.fullGrid.voxelCount()}});
    if (ep && ep->materials.mode == exporter::MaterialMode::Hu && !recipe.scan.empty()) {
      // Read now, not at export: a scan the bones do not lie in must not cost a mesh run.
      auto scan = readRecipeScan(recipe, ctx);
      if (!scan) return scan.error();
      st.scan = std::move(scan).value();
      if (auto c = exporter::checkScanCovers(st.scan.volume, *st.labels); !c) return c.error();
    }
  } else if (preloaded) {
    st.scan = std::move(*preloaded);
  } else {
    if (recipe.scan.empty()) return badInput("the recipe names neither a scan nor a label map");
    auto scan = readRecipeScan(recipe, ctx);
    if (!scan) return scan.error();
    st.scan = std::move(scan).value();
  }
  if (recipe.labels.empty()) {
    stages.push_back({{"stage", "read"},
                      {"seconds", std::chrono::duration<double>(Clock::now() - t0).count()},
                      {"peak_rss_mb", mb(peakResidentBytes())},
                      {"voxels", st.scan.volume.geom.voxelCount()}});
    if (auto gaps = io::refuseGaps(st.scan.info); !gaps) return gaps.error();
    st.fullGrid = st.scan.volume.geom;
  }
  if (options.truth && !options.truth->labels.geom.sameGrid(st.fullGrid)) {
    auto size = [](const Index3& d) { return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]); };
    return badInput("the truth label map (" + size(options.truth->labels.geom.dims) + " voxels) is not on the scan's grid (" +
                    size(st.fullGrid.dims) + "; spacing, origin and axes must match too)");
  }
  const nlohmann::json scanJson = scanInfoToJson(st.scan.info);
  st.roi = {{0, 0, 0}, {st.fullGrid.dims[0] - 1, st.fullGrid.dims[1] - 1, st.fullGrid.dims[2] - 1}};

  Runner run{st, ctx};
  std::vector<LabelOverlap> scored;  // against the truth, after the last stage that changed the labels
  for (const Stage& stage : recipe.stages) {
    if (ctx.cancelled()) return cancelledError();
    const auto s0 = Clock::now();
    const Index3 box = st.roi.size();
    const int64_t voxels = box[0] * box[1] * box[2];
    if (auto m = checkStageMemory(stage, voxels, availableBytes()); !m) return m.error();
    auto outcome = std::visit(run, stage);
    if (!outcome) return outcome.error();
    nlohmann::json rec = stageToJson(stage);
    if (const int64_t estimate = stageMemoryEstimate(stage, voxels)) rec["memory_estimate_mb"] = mb(estimate);
    rec["seconds"] = std::chrono::duration<double>(Clock::now() - s0).count();
    rec["peak_rss_mb"] = mb(peakResidentBytes());
    rec["result"] = std::move(outcome).value();
    if (options.truth && st.mask && changesLabels(stage)) {
      scored = dicePerLabelAt(*st.mask, st.roi.lo, options.truth->labels);
      rec["dice_per_label"] = diceByLabel(scored);
    }
    stages.push_back(std::move(rec));
  }
  if (!st.mask && !st.surfaces)
    return badInput("the recipe has neither a region_competition nor a surface stage: it produces nothing");
  SegmentResult out;
  if (st.mask) {
    auto labels = st.ensureLabels();
    if (!labels) return labels.error();
    out.labels = std::move(**labels);
  }
  out.report = {{"recipe", recipeToJson(recipe)},
                {"scan", scanJson},
                {"stages", stages},
                {"label", recipe.label},
                {"total_seconds", std::chrono::duration<double>(Clock::now() - t0).count()},
                {"peak_rss_mb", mb(peakResidentBytes())},
                {"scan_int16_mb", mb(st.fullGrid.voxelCount() * 2)},
                {"osteomesh_version", OSTEO_VERSION}};
  if (!out.labels.empty()) {
    out.report["label_voxels"] = countValue<uint8_t>(out.labels, recipe.label.value);
    out.report["voxels_per_label"] = voxelsPerLabel(out.labels);
    out.table = st.table;
    if (options.truth) {  // the labels as the last label stage left them, scored there
      // Named as the recipe names them, also those the run grew none of (a truth bone left unseeded).
      const segmentation::LabelTable recipeNames = recipe.namedLabels();
      nlohmann::json named = nlohmann::json::array();
      for (const auto& o : scored)
        named.push_back({{"label", o.label},
                         {"name", segmentation::nameOf(o.label, recipeNames, options.truth->table)},
                         {"dice", o.dice()},
                         {"voxels", o.voxelsA},
                         {"truth_voxels", o.voxelsB}});
      out.report["dice_per_label"] = std::move(named);
    }
  }
  return out;
}

Result<double> dice(const image::LabelVolume& x, uint8_t a, const image::LabelVolume& y, uint8_t b) {
  if (!x.geom.sameGrid(y.geom)) return badInput("dice: the label maps are on different grids");
  int64_t na = 0, nb = 0, both = 0;
  for (size_t i = 0; i < x.data.size(); ++i) {
    const bool pa = x.data[i] == a, pb = y.data[i] == b;
    na += pa;
    nb += pb;
    both += pa && pb;
  }
  if (na + nb == 0) return badInput("dice: both labels are empty");
  return 2.0 * double(both) / double(na + nb);
}

Result<std::vector<LabelOverlap>> dicePerLabel(const image::LabelVolume& x, const image::LabelVolume& y) {
  if (!x.geom.sameGrid(y.geom)) return badInput("dice: the label maps are on different grids");
  auto out = dicePerLabelAt(x, {0, 0, 0}, y);
  if (out.empty()) return badInput("dice: neither label map holds a label");
  return out;
}

std::vector<LabelOverlap> dicePerLabelAt(const image::LabelVolume& x, const Index3& at, const image::LabelVolume& y) {
  std::array<int64_t, 256> inA{}, inB{}, both{};
  for (uint8_t v : y.data) ++inB[v];
  const Index3 d = x.geom.dims;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j) {
      const uint8_t* a = x.data.data() + d[0] * (j + d[1] * k);
      const uint8_t* b = y.data.data() + y.geom.offset(at[0], at[1] + j, at[2] + k);
      for (int64_t i = 0; i < d[0]; ++i) {
        ++inA[a[i]];
        if (a[i] == b[i]) ++both[a[i]];
      }
    }
  std::vector<LabelOverlap> out;
  for (int v = 1; v < 256; ++v)
    if (inA[size_t(v)] || inB[size_t(v)]) out.push_back({uint8_t(v), inA[size_t(v)], inB[size_t(v)], both[size_t(v)]});
  return out;
}

}  // namespace osteo::pipeline
