#include "pipeline/StageMemory.h"

#include <set>
#include <type_traits>

#include "base/Memory.h"

namespace osteo::pipeline {
namespace {

int64_t bytesPerVoxel(const Stage& s) {
  return std::visit(
      [](const auto& p) -> int64_t {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, segmentation::SnakeParams>) {
          // Ours: the probability map as it is turned into 16-bit forces, then those and the labels
          // (each front's band and the owners are blocks where the bones are). ITK's: full volumes
          // per front (measured).
          if (p.solver == segmentation::LevelSetSolver::NarrowBand) return 4;
          std::set<uint8_t> labels;
          for (const auto& b : p.bubbles) labels.insert(b.label);
          for (const auto& b : p.bubblesMm) labels.insert(b.label);
          return 8 + 24 * int64_t(std::max<size_t>(labels.size(), 1));
        } else if constexpr (std::is_same_v<P, image::AnisoParams> || std::is_same_v<P, image::GaussianParams> ||
                             std::is_same_v<P, image::MedianParams> || std::is_same_v<P, image::WienerParams> ||
                             std::is_same_v<P, image::JointGapParams> || std::is_same_v<P, image::CortexReachParams> ||
                             std::is_same_v<P, image::StretchParams> ||
                             std::is_same_v<P, segmentation::IntensityRegionParams>) {
          return 4;  // in place: slice by slice, in 3D slab by slab, or voxel by voxel
        } else if constexpr (std::is_same_v<P, segmentation::ClassifyParams>) {
          return 24;
        } else if constexpr (std::is_same_v<P, segmentation::SolidifyParams>) {
          // Per voxel of the bone's box: the label, the result and a wrap's distances (9 bytes);
          // with the rim, the rim, its bright voxels and a second wrap alongside.
          return p.rimMm > 0 ? 24 : 12;
        } else if constexpr (std::is_same_v<P, segmentation::EdgeTrimParams>) {
          return 6;  // the scan kept for it and its box's darkest and brightest neighbours
        } else if constexpr (std::is_same_v<P, segmentation::SuggestBubblesParams>) {
          // The bright voxels, the solids, a voxel's number and a distance map (10 bytes); with the
          // split, the wrap while it runs and the solid voxels' watershed (about a tenth of the box);
          // the bubbles' pieces, a distance map and their numbers while they are found.
          return (p.neckRatio > 0 ? 16 : 10) + (p.pieceRatio > 0 ? 9 : 0);
        } else if constexpr (std::is_same_v<P, segmentation::HoleFillParams> ||
                             std::is_same_v<P, segmentation::JointSplitParams> ||
                             std::is_same_v<P, segmentation::ComponentsParams>) {
          return 8;
        } else {
          return 0;
        }
      },
      s);
}

}  // namespace

int64_t stageMemoryEstimate(const Stage& s, int64_t voxels) { return bytesPerVoxel(s) * voxels; }

Status checkStageMemory(const Stage& s, int64_t voxels, int64_t available) {
  const int64_t need = stageMemoryEstimate(s, voxels);
  if (available <= 0 || need <= available) return ok();
  return badInput(std::string(stageId(s)) + " needs about " + sizeText(double(need)) + " for its " +
                  std::to_string(voxels) + " voxels and this machine has " + sizeText(double(available)) +
                  " free: crop to a ROI around the bones, or use a machine with more memory");
}

}  // namespace osteo::pipeline
