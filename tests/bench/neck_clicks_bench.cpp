// How much the Dice per bone depends on where the clicks land: the neck-shoulder preset on both
// TotalSegmentator neck scans, seeded as the realdata test seeds them (a bubble in the middle of each
// of a bone's parts) and then with every click nudged up to 3 mm (three draws), against the
// reference labels. Prints each bone's Dice as clicked in the middle and the least, mean and
// largest over the nudged clicks.
//   neck_clicks_bench [NUDGE_MM] [DRAWS]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "../core/ClicksInParts.h"
#include "../core/TempDir.h"
#include "io/LabelMapFile.h"
#include "pipeline/SegmentPipeline.h"

using namespace osteo;

namespace {

const std::string kSeg = std::string(OSTEO_DATA) + "/totalseg-neck-shoulder";

// Dice per reference label of one segment run with `bubbles`; empty when the run failed.
std::map<int, double> diceOf(const std::string& id, const image::LabelVolume& ref, const std::vector<segmentation::Bubble>& bubbles) {
  test::TempDir dir;
  const auto r = test::cli("segment " + kSeg + "/" + id + "-ct.nii.gz --preset neck-shoulder" + test::bubbleArgs(bubbles) +
                           " --out " + dir.file("bones.nii.gz"));
  if (r.status != 0) {
    std::fprintf(stderr, "neck_clicks_bench: %s: %s", id.c_str(), r.err.c_str());
    return {};
  }
  auto ours = io::readLabelMap(dir.file("bones.nii.gz"));
  if (!ours) return {};
  const auto overlaps = pipeline::dicePerLabel(ours->labels, ref);
  if (!overlaps) return {};
  std::map<int, double> out;
  for (const auto& o : *overlaps)
    if (o.voxelsB) out[o.label] = o.dice();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const double mm = argc > 1 ? std::atof(argv[1]) : 3.0;
  const int draws = argc > 2 ? std::atoi(argv[2]) : 3;
  for (const std::string id : {"s0002", "s0003"}) {
    auto ref = io::readLabelMap(kSeg + "/" + id + "-bones.nii.gz");
    if (!ref) {
      std::fprintf(stderr, "neck_clicks_bench: %s\n", ref.error().message.c_str());
      return 2;
    }
    std::ifstream in(kSeg + "/" + id + "-bones.json");
    std::map<int, std::string> names;
    for (const auto& b : nlohmann::json::parse(in)) names[b["value"].get<int>()] = b["name"];
    const auto middle = test::bubblesInParts(ref->labels, 3);
    const auto base = diceOf(id, ref->labels, middle);
    std::vector<std::map<int, double>> runs;
    for (int d = 1; d <= draws; ++d) runs.push_back(diceOf(id, ref->labels, test::nudged(middle, ref->labels, uint64_t(d), mm)));
    std::printf("%s: Dice per bone, clicks in the parts' middles and nudged up to %.1f mm (%d draws)\n", id.c_str(), mm, draws);
    std::printf("%-18s %8s %8s %8s %8s\n", "bone", "middle", "least", "mean", "largest");
    for (const auto& [label, dice] : base) {
      double least = 1, most = 0, sum = 0;
      int n = 0;
      for (const auto& run : runs)
        if (run.count(label)) {
          const double x = run.at(label);
          least = std::min(least, x), most = std::max(most, x), sum += x, ++n;
        }
      std::printf("%-18s %8.3f %8.3f %8.3f %8.3f\n", names.count(label) ? names[label].c_str() : std::to_string(label).c_str(),
                  dice, n ? least : 0, n ? sum / n : 0, n ? most : 0);
    }
  }
  return 0;
}
