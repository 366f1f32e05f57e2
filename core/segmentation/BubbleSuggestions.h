#pragma once
// Bubble suggestions: one seed per bone. The bone probability map's bright voxels (P > 0, 6-connected)
// are wrapped into solids (a closing, and the pockets it leaves filled if no deeper than marrow), and
// each solid is split
// where it narrows: a watershed on the depth (the distance to the solid's outside) whose basins stay
// apart where the neck between them is thinner than neck_ratio of the shallower one's deepest voxel
// (femur and tibia joined across the joint, vertebrae at their facets), while a bump of a bone's own
// surface, whose neck is nearly as deep as its top, joins its bone. A bone of at least a volume of
// bright voxels gets a seed at its deepest bright voxel (farthest from where P <= 0) that lies on a
// piece of bright bone, not on a speck of the marrow, with that depth as radius (capped), largest
// bones first; a bone that already holds a bubble gets none. The user keeps or deletes them; recipes
// add them before the snake. A long bone still needs more along its length, or a neighbour seeded
// nearer its end takes it: the split's basins follow depth, not joints, and may hold part of a
// neighbour (a fibula's end against its tibia), so only their deepest voxels are used.
#include <cstdint>
#include <optional>
#include <vector>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "segmentation/Bubble.h"
#include "segmentation/LabelTable.h"

namespace osteo::segmentation {

struct SuggestBubblesParams {
  static constexpr const char* kStage = "suggest_bubbles";
  static constexpr int kVersion = 3;
  double minVolumeMm3 = 1000;  // smaller bright bones (vessels, calcifications, noise) get none
  double maxRadiusMm = 5;
  int maxBubbles = 20;
  double neckRatio = 0.35;  // 0: one bubble per bright component
  double wrapMm = 1.5;      // the solids' closing radius
  double cavityMm = 15;    // pockets up to this deep (from their middle to the bone) are filled
  bool eachLabel = true;   // each bone a label of its own
  double pieceRatio = 0.5;  // a bubble's piece of bright bone: at least this fraction of min_volume_mm3
  template <class V>
  void visit(V& v) {
    v("min_volume_mm3", minVolumeMm3, Range{0, 1e9}, "Smallest bright bone that gets a bubble, mm^3");
    v("max_radius_mm", maxRadiusMm, Range{0.1, 100}, "Largest bubble radius, mm");
    v("max_bubbles", maxBubbles, Range{1, 1000}, "At most this many bubbles, largest bones first (255 at most)");
    v("neck_ratio", neckRatio, Range{0, 1},
      "Bones joined by a neck thinner than this fraction of the shallower one's depth get a bubble each (0 = one per "
      "bright component)");
    v("wrap_mm", wrapMm, Range{0, 50}, "Radius of the closing that wraps the bright voxels into solids before the split, mm");
    v("cavity_mm", cavityMm, Range{0, 1000},
      "Pockets the bright voxels enclose up to this deep (marrow) are filled before the split, mm; deeper ones (a skull's "
      "or a thorax's inside) are not");
    v("each_label", eachLabel, kAny, "Each suggested bone a label of its own (else all the recipe's or active label)");
    v("piece_ratio", pieceRatio, Range{0, 1},
      "A bubble lies on a piece of the bright voxels (opened by a voxel) of at least this fraction of min_volume_mm3, not "
      "on a speck in the marrow (0 = any bright voxel)");
  }
  // Version 1 gave one bubble per bright component, all of one label, version 2 a bubble on any
  // bright voxel: their recipes replay as they ran.
  void upgradeFrom(int version) {
    if (version < 2) {
      neckRatio = 0;
      eachLabel = false;
    }
    if (version < 3) pieceRatio = 0;
  }
};

// `probability`: the intensity region's map in [-1, 1]; `shift`: the index of its first voxel in a scan
// of `scanDims` voxels (an ROI's corner), so the bubbles are in the scan's voxel indices, as `seeded`
// (the bubbles placed already) is. The bubbles' labels number them (1 = the largest bone's, or the
// bone `focus` lies in, a scan voxel: the workstation's crosshair, so that the bone the user looks at
// takes the active label): labelSuggestions gives them their labels.
Result<std::vector<Bubble>> suggestBubbles(const image::FloatVolume& probability, const Index3& shift,
                                           const Index3& scanDims, const SuggestBubblesParams& p,
                                           const std::vector<Bubble>& seeded, const TaskContext& ctx,
                                           const std::optional<Index3>& focus = std::nullopt);

// The suggestions' labels. With eachLabel, a label per bone (bubbles of one number share it):
// `preferred` (the recipe's or active label) for the first if no bubble of `placed` holds it yet (one
// without a label grows `preferred`), then the values above every one placed, named (in `table`) or
// preferred; a bone left without a value (all 255 taken) loses its bubbles. Else every bubble gets
// `preferred`.
void labelSuggestions(std::vector<Bubble>& suggested, uint8_t preferred, const std::vector<Bubble>& placed,
                      const LabelTable& table, bool eachLabel);

}  // namespace osteo::segmentation
