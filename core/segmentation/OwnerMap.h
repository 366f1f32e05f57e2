#pragma once
// Which of several competing fronts holds each voxel of a grid: 0 none, a front's code (its index
// + 1) that one alone, kSeveral two or more. Kept in 8 x 8 x 8 blocks, stored only where some front
// has held a voxel: most of a whole scan is no bone.
#include <cstdint>
#include <memory>
#include <vector>

#include "base/Geometry.h"

namespace osteo::segmentation {

class OwnerMap {
 public:
  static constexpr uint8_t kSeveral = 255;
  explicit OwnerMap(const Index3& dims);
  uint8_t at(int64_t i, int64_t j, int64_t k) const {
    const uint8_t* b = blocks_[size_t(block(i, j, k))].get();
    return b ? b[cell(i, j, k)] : 0;
  }
  void set(int64_t i, int64_t j, int64_t k, uint8_t owner);  // not thread safe
  // The owner once front `code` also holds a voxel whose owner is `now`: code where there was
  // none, else kSeveral.
  static uint8_t claimed(uint8_t now, uint8_t code) { return now == 0 ? code : kSeveral; }
  void claim(int64_t i, int64_t j, int64_t k, uint8_t code) { set(i, j, k, claimed(at(i, j, k), code)); }
  void clear();  // no voxel held (the blocks are handed back)

 private:
  int64_t block(int64_t i, int64_t j, int64_t k) const { return (i >> 3) + nb_[0] * ((j >> 3) + nb_[1] * (k >> 3)); }
  static int64_t cell(int64_t i, int64_t j, int64_t k) { return (i & 7) + 8 * ((j & 7) + 8 * (k & 7)); }
  Index3 nb_;
  std::vector<std::unique_ptr<uint8_t[]>> blocks_;
};

}  // namespace osteo::segmentation
