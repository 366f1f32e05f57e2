#include "document/DerivedMeshes.h"

namespace osteo::document {

void DerivedMeshes::madeFrom(const std::vector<uint8_t>& labels) {
  labels_.fill(false);
  for (uint8_t l : labels) labels_[l] = true;
  made_ = true;
  stale_ = false;
}

void DerivedMeshes::clear() { *this = DerivedMeshes{}; }

bool DerivedMeshes::markStale() {
  const bool changed = made_ && !stale_;
  stale_ = made_;
  return changed;
}

bool DerivedMeshes::labelsEdited(const segmentation::LabelDelta& delta) {
  for (const auto& r : delta.runs())
    if (labels_[r.before] || labels_[r.after]) return markStale();
  return false;
}

bool DerivedMeshes::gridReplaced() { return markStale(); }

}  // namespace osteo::document
