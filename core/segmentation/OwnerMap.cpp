#include "segmentation/OwnerMap.h"

namespace osteo::segmentation {

OwnerMap::OwnerMap(const Index3& dims) {
  for (int a = 0; a < 3; ++a) nb_[a] = (dims[a] + 7) / 8;
  blocks_.resize(size_t(nb_[0] * nb_[1] * nb_[2]));
}

void OwnerMap::set(int64_t i, int64_t j, int64_t k, uint8_t owner) {
  auto& b = blocks_[size_t(block(i, j, k))];
  if (!b) {
    if (owner == 0) return;
    b = std::make_unique<uint8_t[]>(512);  // zeroed
  }
  b[cell(i, j, k)] = owner;
}

void OwnerMap::clear() {
  for (auto& b : blocks_) b.reset();
}

}  // namespace osteo::segmentation
