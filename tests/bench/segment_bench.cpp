// Times the image half of the pipeline on a real scan (default ../shared/data/vhf-knee) and the ITK
// filters a user would otherwise run, side by side. Prints one line per measurement.
//   segment_bench [SCAN]
#include <itkGradientAnisotropicDiffusionImageFilter.h>
#include <itkImage.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "base/Memory.h"
#include "base/Parallel.h"
#include "image/AnisotropicDiffusion.h"
#include "image/CortexReach.h"
#include "image/Crop.h"
#include "image/JointGaps.h"
#include "io/DicomReader.h"
#include "io/LabelMapFile.h"
#include "io/SliceCheck.h"
#include "segmentation/BubbleSuggestions.h"
#include "segmentation/Classifier.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/RegionCompetition.h"
#include "pipeline/SegmentPipeline.h"

using namespace osteo;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The right tibia of vhf-knee: a 200 x 200 x 350 box and three bubbles over its shaft.
const image::CropParams kRoi{{80, 170, 0, 279, 369, 349}};
const std::vector<segmentation::Bubble> kBubbles{
    {{200, 282, 100}, 12}, {{190, 277, 180}, 12}, {{180, 270, 260}, 12}};

double itkAnisoSeconds(const image::FloatVolume& v, int iterations) {
  using Image = itk::Image<float, 3>;
  auto img = Image::New();
  Image::SizeType size;
  for (int a = 0; a < 3; ++a) size[a] = v.geom.dims[a];
  img->SetRegions(Image::RegionType(size));
  img->Allocate();
  std::memcpy(img->GetBufferPointer(), v.data.data(), v.data.size() * sizeof(float));
  auto f = itk::GradientAnisotropicDiffusionImageFilter<Image, Image>::New();
  f->SetInput(img);
  f->SetNumberOfIterations(iterations);
  f->SetTimeStep(0.0625);  // ITK's 3D stability bound, 1/2^(N+1)
  f->SetConductanceParameter(1.0);
  const auto t0 = Clock::now();
  f->Update();
  return since(t0);
}

// Iterations per second of the region-competition snake with `solver`, in a child process: ITK's
// parallel sparse field has crashed here, and a crash must not end the benchmark.
void snakeRate(const image::FloatVolume& speed, segmentation::LevelSetSolver solver, const char* name, int iterations) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    segmentation::SnakeParams p;
    p.bubbles = kBubbles;
    p.solver = solver;
    auto rc = segmentation::RegionCompetition::create(speed, p, {kRoi.roi[0], kRoi.roi[1], kRoi.roi[2]});
    TaskContext ctx;
    const auto t0 = Clock::now();
    auto st = (*rc)->run(iterations, ctx);
    const double s = since(t0);
    std::printf("snake %-22s %d iterations in %.2f s = %.1f it/s (threads %d), rms %.3f\n", name, st->iterations, s,
                st->iterations / s, workerCount(), st->rmsChange);
    std::fflush(stdout);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) std::printf("snake %-22s crashed with signal %d (%s)\n", name, WTERMSIG(status), strsignal(WTERMSIG(status)));
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scanPath = argc > 1 ? argv[1] : std::string(OSTEO_DATA) + "/vhf-knee";
  if (!std::filesystem::exists(scanPath)) {
    std::fprintf(stderr, "segment_bench: %s not found\n", scanPath.c_str());
    return 2;
  }
  std::printf("scan %s, %d worker threads\n", scanPath.c_str(), workerCount());
  TaskContext ctx;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(scanPath)) files.push_back(e.path().string());
  auto t0 = Clock::now();
  auto scan = io::readDicomFiles(files, "", scanPath, ctx);
  if (!scan) {
    std::fprintf(stderr, "segment_bench: %s\n", scan.error().message.c_str());
    return 2;
  }
  const double load = since(t0);
  t0 = Clock::now();
  io::checkSlices(*scan);
  const double check = since(t0);
  const double volMb = double(scan->volume.bytes()) / 1048576.0;
  std::printf("load   %.2f s (%lld x %lld x %lld int16, %.0f MB)\n", load, (long long)scan->volume.geom.dims[0],
              (long long)scan->volume.geom.dims[1], (long long)scan->volume.geom.dims[2], volMb);
  std::printf("info   %.2f s (load + slice check %.2f s), %zu finding(s)\n", load + check, check, scan->info.issues.size());
  if (auto st = io::replaceSlices(scan->volume, io::defectiveSlices(scan->info)); !st) {
    std::fprintf(stderr, "segment_bench: cannot replace the defective slices: %s\n", st.error().message.c_str());
    return 1;
  }

  {  // the classifier on the whole scan: strokes of cortex and of soft tissue on every 50th slice
    const auto whole = image::convertVolume<float>(scan->volume);
    image::LabelVolume strokes(whole.geom);
    const Index3 d = whole.geom.dims;
    for (int64_t k = 25; k < d[2]; k += 50)
      for (int64_t j = 0; j < d[1]; j += 2)
        for (int64_t i = 0; i < d[0]; i += 2) {
          const float hu = whole.at(i, j, k);
          strokes.at(i, j, k) = hu > 500 ? 1 : (hu > -100 && hu < 150 && j % 10 == 0) ? 2 : 0;
        }
    t0 = Clock::now();
    auto forest = segmentation::trainForest(whole, strokes, {}, ctx);
    const double train = since(t0);
    t0 = Clock::now();
    auto speed = forest ? segmentation::classify(whole, *forest, ctx) : Result<image::FloatVolume>(forest.error());
    const double predict = since(t0);
    double slice[3] = {};  // the first preview, and the next ones (other slices) as the user scrolls
    segmentation::SlicePreview preview;
    for (int n = 0; n < 3 && forest; ++n) {
      t0 = Clock::now();
      preview.classify(whole, *forest, d[2] / 2 + n);
      slice[n] = since(t0);
    }
    if (speed)
      std::printf("classify 512x512x350 (8 trees, depth 8): train %.2f s, predict %.2f s, total %.2f s (goal 15 s); "
                  "slice preview %.0f ms, then %.0f and %.0f ms (goal 200 ms)\n", train, predict, train + predict,
                  slice[0] * 1000, slice[1] * 1000, slice[2] * 1000);
    else
      std::printf("classify failed: %s\n", speed.error().message.c_str());
  }

  {
    // Bubble suggestions on the whole volume (the workstation's Suggest without a ROI): split at the
    // bones' necks, against one per bright component (version 1).
    auto p = segmentation::intensityRegion(image::convertVolume<float>(scan->volume), segmentation::IntensityRegionParams{});
    segmentation::SuggestBubblesParams v1;
    v1.upgradeFrom(1);
    for (const auto& [name, params] : {std::pair{"split at necks", segmentation::SuggestBubblesParams{}}, std::pair{"v1", v1}}) {
      t0 = Clock::now();
      auto found = segmentation::suggestBubbles(*p, {0, 0, 0}, p->geom.dims, params, {}, ctx);
      const double sec = since(t0);
      if (found)
        std::printf("suggest_bubbles 512x512x350, %s: %.1f s, %zu bubbles\n", name, sec, found->size());
      else
        std::printf("suggest_bubbles failed: %s\n", found.error().message.c_str());
    }
  }

  auto box = image::resolveBox(kRoi, scan->volume.geom);
  auto roi = image::convertVolume<float>(image::crop(scan->volume, *box));
  image::AnisoParams aniso;
  aniso.plane = image::Plane::Volume3D;
  aniso.step = 1.0 / 7.0;
  t0 = Clock::now();
  auto filtered = image::anisotropicDiffusion(roi, aniso, ctx);
  const double ours = since(t0);
  const double itk = itkAnisoSeconds(roi, aniso.iterations);
  std::printf("aniso3d 10 it on 200x200x350: osteomesh %.2f s, ITK GradientAnisotropicDiffusion %.2f s (ratio %.1fx)\n",
              ours, itk, itk / ours);
  aniso.plane = image::Plane::Sagittal;
  aniso.step = 0.25;
  t0 = Clock::now();
  auto sagittal = image::anisotropicDiffusion(roi, aniso, ctx);
  std::printf("aniso sagittal 10 it on 200x200x350 (reference chain): %.2f s\n", since(t0));
  // The joint gaps and the cortex reach on the whole scan, in place: each sets what it finds to water.
  static_assert(image::kJointSpaceHu == 0 && image::kOffCortexHu == 0);
  auto toWater = [&](const char* what, auto filter) {
    auto whole = image::convertVolume<float>(scan->volume);
    const int64_t before = std::count(whole.data.begin(), whole.data.end(), 0.0f);
    t0 = Clock::now();
    auto out = filter(std::move(whole));
    const double s = since(t0);
    const int64_t after = out ? std::count(out->data.begin(), out->data.end(), 0.0f) : before;
    std::printf("%s on 512x512x350: %.2f s, %lld voxels set to water\n", what, s, static_cast<long long>(after - before));
  };
  toWater("joint gaps (3D, sigma 1 mm)", [&](image::FloatVolume v) { return image::openJointGaps(std::move(v), {}, ctx); });
  toWater("cortex reach (3D, 12 mm)", [&](image::FloatVolume v) { return image::dropFarFromCortex(std::move(v), {}, ctx); });

  segmentation::IntensityRegionParams ir;  // tibia, Table 9.6
  auto speed = segmentation::intensityRegion(*sagittal, ir);
  snakeRate(*speed, segmentation::LevelSetSolver::SparseField, "sparse_field", 50);
  // Ours with one thread and with every core: its scaling.
  setenv("OSTEO_THREADS", "1", 1);
  snakeRate(*speed, segmentation::LevelSetSolver::NarrowBand, "narrow_band 1 thread", 50);
  unsetenv("OSTEO_THREADS");
  snakeRate(*speed, segmentation::LevelSetSolver::NarrowBand, "narrow_band", 50);

  // Peak memory of a whole `segment` run, as a user runs it.
  const std::string out = std::filesystem::temp_directory_path() / "segment_bench_labels.nii.gz";
  const std::string report = std::filesystem::temp_directory_path() / "segment_bench_report.json";
  const std::string cmd = std::string(OSTEO_CLI) + " segment " + scanPath + " --out " + out +
                          " --preset tibia --replace-defective --roi 80,170,0,279,369,349"
                          " --bubble 200,282,100,12 --bubble 190,277,180,12 --bubble 180,270,260,12"
                          " --iterations 200 --solidify --trim-edges --report " + report + " >/dev/null";
  t0 = Clock::now();
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "segment_bench: segment failed\n");
    return 1;
  }
  const double wall = since(t0);
  std::ifstream in(report);
  const auto r = nlohmann::json::parse(in);
  std::printf("segment (tibia preset, 200 iterations, solidified, edges trimmed): %.1f s, peak %.0f MB = %.2f x the int16 volume, %lld voxels\n", wall,
              r["peak_rss_mb"].get<double>(), r["peak_rss_mb"].get<double>() / r["scan_int16_mb"].get<double>(),
              (long long)r["label_voxels"].get<int64_t>());
  for (const auto& s : r["stages"])
    std::printf("  %-20s %7.2f s  peak %6.0f MB\n", s["stage"].get<std::string>().c_str(), s["seconds"].get<double>(),
                s["peak_rss_mb"].get<double>());
  std::filesystem::remove(out);
  std::filesystem::remove(report);

  // The whole volume without a ROI, both legs: bubbles in both tibiae (6, 16) and fibulae (7, 17), our
  // narrow band against ITK's sparse field, 200 iterations each.
  const std::string bubbles =
      " --bubble 200,282,100,12,6 --bubble 190,277,180,12,6 --bubble 180,270,260,12,6"
      " --bubble 300,270,60,12,16 --bubble 315,265,150,12,16 --bubble 326,256,250,12,16"
      " --bubble 189,311,105,4,7 --bubble 177,313,195,4,7 --bubble 167,311,255,4,7"
      " --bubble 325,294,105,4,17 --bubble 338,295,195,4,17 --bubble 347,293,255,4,17";
  std::map<std::string, image::LabelVolume> maps;
  for (const char* solver : {"narrow_band", "sparse_field"}) {
    const std::string o = std::filesystem::temp_directory_path() / (std::string("segment_bench_") + solver + ".nii.gz");
    const std::string rep = std::filesystem::temp_directory_path() / (std::string("segment_bench_") + solver + ".json");
    const std::string whole = std::string(OSTEO_CLI) + " segment " + scanPath + " --out " + o + " --preset tibia --replace-defective" +
                              bubbles + " --iterations 200 --set region_competition.solver=" + solver + " --report " + rep +
                              " >/dev/null";
    if (std::system(whole.c_str()) != 0) {
      std::printf("whole volume, %s: segment failed\n", solver);
      continue;
    }
    std::ifstream wr(rep);
    const auto j = nlohmann::json::parse(wr);
    double rc = 0;
    for (const auto& st : j["stages"])
      if (st["stage"] == "region_competition") rc = st["seconds"].get<double>();
    std::printf("whole volume 512x512x350, 4 bones, %-12s region competition %.1f s = %.0f ms/iteration; segment peak %.0f MB = "
                "%.2f x the int16 volume\n",
                solver, rc, rc / 200 * 1000, j["peak_rss_mb"].get<double>(),
                j["peak_rss_mb"].get<double>() / j["scan_int16_mb"].get<double>());
    if (auto m = io::readLabelMap(o)) maps[solver] = std::move(m->labels);
    std::filesystem::remove(o);
    std::filesystem::remove(rep);
  }
  if (maps.size() == 2)
    for (uint8_t l : {6, 16, 7, 17})
      if (auto d = pipeline::dice(maps["narrow_band"], l, maps["sparse_field"], l))
        std::printf("  label %d: Dice(narrow_band, sparse_field) %.3f\n", int(l), *d);
  return 0;
}
