#pragma once
// A level set stored in blocks of 8 x 8 x 8 voxels: only the blocks the narrow band has reached hold
// values; every other block lies wholly on one side of the contour and is one of two shared constant
// blocks (all +far or all -far). A whole scan's level set then costs the band's blocks, not a float
// per voxel. Voxels are addressed by a block-major offset (the block, then x, y, z inside it): a face
// neighbour is one add and a compare, and offsets sort in a fixed order.
#include <cstdint>
#include <memory>
#include <vector>

#include "base/Geometry.h"

namespace osteo::segmentation {

class BlockLevelSet {
 public:
  static constexpr int64_t kSide = 8, kCells = kSide * kSide * kSide;

  // Every voxel outside (+far).
  BlockLevelSet(const Index3& dims, float far);
  BlockLevelSet(BlockLevelSet&&) = default;
  BlockLevelSet& operator=(BlockLevelSet&&) = default;

  const Index3& dims() const { return dims_; }
  int64_t offset(int64_t i, int64_t j, int64_t k) const {
    const int64_t b = (i >> 3) + nb_[0] * ((j >> 3) + nb_[1] * (k >> 3));
    return b * kCells + (i & 7) + 8 * ((j & 7) + 8 * (k & 7));
  }
  Index3 coords(int64_t o) const {
    const int64_t b = o >> 9, c = o & 511;
    return {(b % nb_[0]) * 8 + (c & 7), ((b / nb_[0]) % nb_[1]) * 8 + ((c >> 3) & 7), (b / (nb_[0] * nb_[1])) * 8 + (c >> 6)};
  }
  // The face neighbour of o along axis a, up or down (it must exist: o is not on the grid's face).
  int64_t up(int64_t o, int a) const {
    return (o & kMask[a]) != kMask[a] ? o + kUnit[a] : o + blockStride_[a] - kMask[a];
  }
  int64_t down(int64_t o, int a) const { return (o & kMask[a]) != 0 ? o - kUnit[a] : o - blockStride_[a] + kMask[a]; }

  float phi(int64_t o) const { return blocks_[size_t(o >> 9)]->phi[o & 511]; }
  int8_t layer(int64_t o) const { return blocks_[size_t(o >> 9)]->layer[o & 511]; }
  // Writable cells: a constant block is given storage of its own first (not thread safe; the values
  // of an already stored block may be written from several threads, a cell each).
  float& phiAt(int64_t o) { return own(o >> 9).phi[o & 511]; }
  int8_t& layerAt(int64_t o) { return own(o >> 9).layer[o & 511]; }
  float& storedPhi(int64_t o) { return blocks_[size_t(o >> 9)]->phi[o & 511]; }  // o's block is stored

  int64_t blockCount() const { return int64_t(blocks_.size()); }
  bool stored(int64_t b) const { return blocks_[size_t(b)] != inside_.get() && blocks_[size_t(b)] != outside_.get(); }
  bool wholly(int64_t b, bool in) const { return blocks_[size_t(b)] == (in ? inside_ : outside_).get(); }
  void setConstant(int64_t b, bool in);  // the block becomes wholly inside or outside (its storage freed)
  float far() const { return far_; }
  int64_t storedBlocks() const { return int64_t(pool_.size() - free_.size()); }
  // Blocks no band voxel lies in (`inBand` counts them per block) and whose voxels are all on one
  // side go back to being constant.
  void release(const std::vector<int32_t>& inBand);

 private:
  struct Block {
    float phi[kCells];
    int8_t layer[kCells];
  };
  static constexpr int64_t kMask[3] = {7, 7 << 3, 7 << 6}, kUnit[3] = {1, 8, 64};
  Block& own(int64_t b);
  Index3 dims_, nb_;
  int64_t blockStride_[3];
  float far_;
  std::unique_ptr<Block> inside_, outside_;
  std::vector<Block*> blocks_;
  std::vector<std::unique_ptr<Block>> pool_;
  std::vector<Block*> free_;
};

}  // namespace osteo::segmentation
