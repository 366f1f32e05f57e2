#include "segmentation/BlockLevelSet.h"

#include <algorithm>
#include <iterator>

namespace osteo::segmentation {

BlockLevelSet::BlockLevelSet(const Index3& dims, float far)
    : dims_(dims), far_(far), inside_(std::make_unique<Block>()), outside_(std::make_unique<Block>()) {
  for (int a = 0; a < 3; ++a) nb_[a] = (dims[a] + kSide - 1) / kSide;
  blockStride_[0] = kCells;
  blockStride_[1] = kCells * nb_[0];
  blockStride_[2] = kCells * nb_[0] * nb_[1];
  std::fill(std::begin(inside_->phi), std::end(inside_->phi), -far);
  std::fill(std::begin(outside_->phi), std::end(outside_->phi), far);
  std::fill(std::begin(inside_->layer), std::end(inside_->layer), int8_t(0));
  std::fill(std::begin(outside_->layer), std::end(outside_->layer), int8_t(0));
  blocks_.assign(size_t(nb_[0] * nb_[1] * nb_[2]), outside_.get());
}

BlockLevelSet::Block& BlockLevelSet::own(int64_t b) {
  Block*& slot = blocks_[size_t(b)];
  if (slot != inside_.get() && slot != outside_.get()) return *slot;
  if (free_.empty()) {
    pool_.push_back(std::make_unique<Block>());
    free_.push_back(pool_.back().get());
  }
  Block* fresh = free_.back();
  free_.pop_back();
  *fresh = *slot;
  slot = fresh;
  return *fresh;
}

void BlockLevelSet::setConstant(int64_t b, bool in) {
  Block*& slot = blocks_[size_t(b)];
  if (stored(b)) free_.push_back(slot);
  slot = in ? inside_.get() : outside_.get();
}

void BlockLevelSet::release(const std::vector<int32_t>& inBand) {
  for (int64_t b = 0; b < blockCount(); ++b) {
    if (!stored(b) || inBand[size_t(b)] != 0) continue;
    // Only the cells on the grid count: those past its far faces are never read.
    const Index3 first = coords(b * kCells);
    const float* phi = blocks_[size_t(b)]->phi;
    const bool in = phi[0] <= 0;
    bool uniform = true;
    for (int64_t c = 0; c < kCells && uniform; ++c)
      uniform = first[0] + (c & 7) >= dims_[0] || first[1] + ((c >> 3) & 7) >= dims_[1] || first[2] + (c >> 6) >= dims_[2] ||
                (phi[c] <= 0) == in;
    if (uniform) setConstant(b, in);
  }
}

}  // namespace osteo::segmentation
