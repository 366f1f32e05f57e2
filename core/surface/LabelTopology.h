#pragma once
// A label's voxels made fit for marching cubes before the iso-surface. Two voxels that touch only
// along an edge or at a corner are joined or apart depending on how marching cubes reads that cube,
// and it makes a pinch or a handle smaller than a voxel of each; a tunnel a voxel wide through a
// plate (partial volume, a hole the snake left) becomes a handle as well. Smoothing and decimation
// keep the handles, and the remeshing, whose finest edge is a voxel, folds the surface over itself
// there (the skull of a neck scan carried 27 of them) and has to fall back to the irregular
// decimated surface, which TetGen turns into needles. So, in a box around the label:
//  - bridging: wherever two of its voxels touch only diagonally, a background voxel beside both
//    joins the label (the set becomes "well-composed": 6- and 26-connectivity agree, and marching
//    cubes reproduces its topology); where no voxel may join (against another label), one of the
//    two leaves it instead;
//  - plugging: the voxels a closing by a ball of plug_tunnels voxels would add join the label only
//    where they plug a tunnel (they raise the Euler characteristic), never where they merely fill a
//    dent, so the shape is kept.
// Only background voxels join, never one within keepAway voxels of another label (where several
// bodies are meshed, the gap their contact left stays), and the label map itself is not touched:
// this is the mask the surface is made of.
#include <cstdint>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"

namespace osteo::surface {

struct TopologyParams {
  static constexpr const char* kStage = "topology";
  static constexpr int kVersion = 1;
  static constexpr int kWidestPlug = 3;  // voxels
  bool bridge = true;
  int plugVoxels = 1;  // a ball of radius 1: tunnels one voxel wide
  template <class V>
  void visit(V& v) {
    v("bridge_diagonals", bridge, kAny,
      "Join voxels that touch only along an edge or at a corner before the iso-surface (each would "
      "be a pinch or a handle smaller than a voxel, which the remeshing folds)");
    v("plug_tunnels", plugVoxels, Range{0, kWidestPlug},
      "Plug tunnels through the bone up to this many voxels wide before the iso-surface (0 = none)");
  }
};

struct TopologyReport {
  int64_t bridgedVoxels = 0;  // voxels added where the label touched itself only diagonally
  int64_t cutVoxels = 0;      // voxels taken off there, where none could be added
  int64_t pluggedVoxels = 0;  // voxels added to plug tunnels
  int64_t pluggedTunnels = 0; // how much the plugs raised the Euler characteristic
  bool widened = false;       // the surface recipe's retry: plugged a voxel wider, as the remeshing folded
};

// The label as a label map of that label alone, cropped to its box (and the few voxels around it
// that may join it), with the changes above.
Result<image::LabelVolume> labelForSurface(const image::LabelVolume& labels, int label, int keepAway,
                                           const TopologyParams& p, const TaskContext& ctx,
                                           TopologyReport* report = nullptr);

}  // namespace osteo::surface
