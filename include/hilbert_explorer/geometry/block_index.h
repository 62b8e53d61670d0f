#pragma once
/// \file block_index.h
/// The block index of block-sparse 2D storage (voxblox's Layer / Block idea, written once): an
/// unbounded integer lattice (of hinges, cells, ...) is stored in square blocks of
/// `block_size`^2 elements, allocated on first touch. BlockIndex maps block coordinates to dense
/// block numbers 0, 1, 2, ... in allocation order; the owner keeps its per-element arrays itself
/// (one slot range [block * block_size^2, (block + 1) * block_size^2) per block, any layout of
/// struct-of-arrays), so memory grows with the touched area, not with a bounding box.
///
/// Element (i, j) lies in block (floorDiv(i, B), floorDiv(j, B)) at local offset
/// (i - bi B) + (j - bj B) B. Lookup and insertion are O(1) (hash map).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hilbert_explorer/geometry/cell_key.h"

namespace hilbert_explorer {

/// floor(a / b) for b > 0 (C++ division truncates towards zero).
inline std::int32_t floorDiv(std::int32_t a, std::int32_t b) {
  std::int32_t q = a / b;
  if ((a % b != 0) && ((a < 0) != (b < 0))) --q;
  return q;
}

class BlockIndex {
 public:
  /// Coordinates of a block.
  struct BlockCoord {
    std::int32_t bi = 0;
    std::int32_t bj = 0;
  };

  BlockIndex() = default;
  /// `block_size` >= 1 elements per block side (not checked here: the owner's Config is).
  explicit BlockIndex(std::int32_t block_size) : block_size_(block_size), block_area_(block_size * block_size) {}

  std::int32_t blockSize() const { return block_size_; }
  /// Elements per block (block_size^2).
  std::int32_t blockArea() const { return block_area_; }
  /// Number of allocated blocks.
  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }

  /// Block number of block (bi, bj), or -1 if not allocated.
  std::int32_t find(std::int32_t bi, std::int32_t bj) const {
    const auto it = block_of_key_.find(key(bi, bj));
    return it == block_of_key_.end() ? -1 : it->second;
  }
  /// Block number of (bi, bj), allocating it (as the next number) if new; `*added` tells which.
  std::int32_t findOrAdd(std::int32_t bi, std::int32_t bj, bool* added) {
    const auto [it, inserted] = block_of_key_.emplace(key(bi, bj), static_cast<std::int32_t>(keys_.size()));
    if (inserted) keys_.push_back(key(bi, bj));
    if (added) *added = inserted;
    return it->second;
  }
  /// Appends a block in allocation order (loading a saved map); false if it already exists.
  bool add(std::uint64_t block_key) {
    if (!block_of_key_.emplace(block_key, static_cast<std::int32_t>(keys_.size())).second) return false;
    keys_.push_back(block_key);
    return true;
  }
  /// Block coordinates of block number b.
  BlockCoord coord(std::size_t b) const { return unpack(keys_[b]); }
  /// Keys of all blocks, in allocation order (block number = position).
  const std::vector<std::uint64_t>& keys() const { return keys_; }

  /// Slot of element (i, j) given its block number: block * area + local offset.
  std::int64_t slot(std::int32_t block, std::int32_t i, std::int32_t j) const {
    const std::int32_t bi = floorDiv(i, block_size_), bj = floorDiv(j, block_size_);
    return static_cast<std::int64_t>(block) * block_area_ + (i - bi * block_size_) + (j - bj * block_size_) * block_size_;
  }
  /// Slot of element (i, j), or -1 if its block is not allocated.
  std::int64_t findSlot(std::int32_t i, std::int32_t j) const {
    const std::int32_t b = find(floorDiv(i, block_size_), floorDiv(j, block_size_));
    return b < 0 ? -1 : slot(b, i, j);
  }

  /// Packs block coordinates into one 64-bit key (every value is some block's key).
  static std::uint64_t key(std::int32_t bi, std::int32_t bj) { return packCellKey(bi, bj); }
  static BlockCoord unpack(std::uint64_t k) { return {cellKeyX(k), cellKeyY(k)}; }

  /// Bytes held by the index: one bucket pointer per bucket and one node (key, value, next, hash)
  /// per entry, plus the key list.
  std::size_t memoryBytes() const {
    return block_of_key_.bucket_count() * sizeof(void*) + block_of_key_.size() * 32 +
           keys_.capacity() * sizeof(std::uint64_t);
  }

 private:
  std::int32_t block_size_ = 1;
  std::int32_t block_area_ = 1;
  std::unordered_map<std::uint64_t, std::int32_t> block_of_key_;
  std::vector<std::uint64_t> keys_;
};

/// Visits the allocated elements of `blocks` inside a window of `size_x` x `size_y` elements whose
/// first element is (i0, j0): f(row, col, slot) per element, row and col relative to the window,
/// block by block (so a dense layer's window is one pass over its touched blocks, O(window +
/// blocks), and elements of no block are left to the caller's default).
template <typename F>
void forEachInWindow(const BlockIndex& blocks, std::int64_t i0, std::int64_t j0, std::int64_t size_x, std::int64_t size_y, F&& f) {
  const std::int64_t B = blocks.blockSize();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto [bi, bj] = blocks.coord(b);
    const std::int64_t c_lo = std::max<std::int64_t>(std::int64_t{bi} * B - i0, 0);
    const std::int64_t c_hi = std::min<std::int64_t>(std::int64_t{bi} * B + B - i0, size_x);
    const std::int64_t r_lo = std::max<std::int64_t>(std::int64_t{bj} * B - j0, 0);
    const std::int64_t r_hi = std::min<std::int64_t>(std::int64_t{bj} * B + B - j0, size_y);
    for (std::int64_t r = r_lo; r < r_hi; ++r) {
      for (std::int64_t c = c_lo; c < c_hi; ++c) {
        f(r, c, blocks.slot(static_cast<std::int32_t>(b), static_cast<std::int32_t>(c + i0), static_cast<std::int32_t>(r + j0)));
      }
    }
  }
}

}  // namespace hilbert_explorer
