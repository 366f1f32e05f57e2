#pragma once
// Surfaces and tetrahedra are derived from the label map. Once an edit changes a voxel to or from
// one of the labels they were made of, or replaces the label map's grid (a crop), they no longer
// show it: they are kept, still to be looked at, but stale until they are made again.
#include <array>
#include <vector>

#include "segmentation/LabelEdit.h"

namespace osteo::document {

class DerivedMeshes {
 public:
  void madeFrom(const std::vector<uint8_t>& labels);  // fresh meshes of these labels
  void clear();                                       // no meshes at all
  // Each returns true when the call made fresh meshes stale.
  bool labelsEdited(const segmentation::LabelDelta& delta);
  bool gridReplaced();
  bool exist() const { return made_; }
  bool stale() const { return stale_; }

 private:
  std::array<bool, 256> labels_{};
  bool made_ = false, stale_ = false;
  bool markStale();
};

}  // namespace osteo::document
