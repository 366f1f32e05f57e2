#pragma once
// Classification presegmentation (ITK-SNAP's classification mode): the user paints a few strokes of
// "bone" and "not bone"; a random forest on intensity and neighbourhood features learns them and
// gives every voxel a bone probability p, and the speed image 2p - 1 in [-1, 1] that the snake
// runs on, in place of the intensity region's. For scans where the threshold cannot tell bone from
// something as bright (contrast-filled vessels, enamel, metal), the texture around a voxel can.
// Features per voxel: the intensity; the mean and standard deviation of the 3x3x3, 7x7x7 and
// 15x15x7 neighbourhoods (on the training scan's voxels; as many millimetres on another scan's);
// the gradient magnitude of the 3x3x3 mean. The widest scale is what tells
// the middle of a bone's wall from the middle of a vessel as bright and as thick: around the wall
// lies more bone. Trees: extremely randomised (a random
// feature subset and random thresholds per split), seeded, so training is fast and deterministic.
// Features are made in slabs of slices, so memory stays a few slabs whatever the scan's size.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Params.h"
#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Crop.h"
#include "image/Volume.h"
#include "segmentation/Forest.h"

namespace osteo::segmentation {

struct ClassifyParams {
  static constexpr const char* kStage = "classify";
  static constexpr int kVersion = 1;
  std::string strokes;  // label map on the scan's grid: 1 = bone, 2 = not bone (trained on at the stage)
  int trees = 8;
  int depth = 8;
  Forest model;  // a trained forest (recorded by the stage; used as is when no strokes are given)
  template <class V>
  void visit(V& v) {
    v("strokes", strokes, kAny, "Label map of training strokes: 1 = bone, 2 = not bone (empty: use the model)");
    v("trees", trees, Range{1, 200}, "Trees in the forest");
    v("depth", depth, Range{1, 20}, "Largest depth of a tree");
    v("model", model, kAny, "A trained forest and the voxel size it learned on, as the stage's report records it");
  }
};

// Trains on the stroke voxels of `strokes` (same grid as `image`; value 1 = bone, 2 = not bone).
Result<Forest> trainForest(const image::FloatVolume& image, const image::LabelVolume& strokes, const ClassifyParams& p,
                           const TaskContext& ctx);

// The strokes a user painted into a label map, inside `box`, as trainForest takes them (on the box's
// grid): voxels of label `bone` become 1, of label `notBone` 2, every other voxel 0.
image::LabelVolume strokesFrom(const image::LabelVolume& labels, const image::Box& box, uint8_t bone, uint8_t notBone);

// The speed image 2p - 1 of the whole volume, slab by slab in parallel.
Result<image::FloatVolume> classify(const image::FloatVolume& image, const Forest& forest, const TaskContext& ctx);

// The same of the scan's voxels inside `box` (the workstation's ROI), as intensityRegionIn.
Result<image::FloatVolume> classifyIn(const image::ScanVolume& scan, const image::Box& box, const Forest& forest,
                                      const TaskContext& ctx);

// The same for axial slice k only (the live preview), as dims[0] x dims[1] values.
std::vector<float> classifySlice(const image::FloatVolume& image, const Forest& forest, int64_t k);

// The same, keeping the slab's buffers from one slice to the next (for a preview that follows the
// user's scrolling): a slab's features take tens of megabytes, whose fresh pages cost more than
// the filters that fill them.
struct SlabFeatures;
class SlicePreview {
 public:
  SlicePreview();
  ~SlicePreview();
  std::vector<float> classify(const image::FloatVolume& image, const Forest& forest, int64_t k);

 private:
  std::unique_ptr<SlabFeatures> features_;
};

}  // namespace osteo::segmentation
