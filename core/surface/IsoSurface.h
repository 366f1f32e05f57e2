#pragma once
// Label map -> closed triangle surface of one label, in world millimetres (discrete flying edges,
// the reference's marching cubes of ch. 7). The label is padded with background so the surface
// closes where it touches the image border; triangles face outwards.
#include <cstdint>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "base/Params.h"
#include "surface/Surface.h"

namespace osteo::surface {

struct IsoSurfaceParams {
  static constexpr const char* kStage = "isosurface";
  static constexpr int kVersion = 1;
  int label = 6;  // label value to extract
  template <class V>
  void visit(V& v) {
    v("label", label, Range{1, 255}, "Label value whose boundary becomes the surface");
  }
};

Result<Surface> isoSurface(const image::LabelVolume& labels, const IsoSurfaceParams& p, const TaskContext& ctx);
// The same around every labelled voxel, whatever its label (a preview of all bones as one surface).
Result<Surface> boneSurface(const image::LabelVolume& labels, const TaskContext& ctx);

}  // namespace osteo::surface
