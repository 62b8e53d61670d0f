#pragma once
/// \file cell_key.h
/// One 64-bit key for a pair of 32-bit integer coordinates (a cell, a block): x in the high and y
/// in the low 32 bits, packed through unsigned arithmetic (shifting a negative value is undefined
/// before C++20), so that every pair has one key, every key one pair, and negative coordinates
/// come back. For hash maps of sparse cells and blocks (BlockIndex, the information grid's cell
/// keys, the obstacle marks). O(1).
#include <cstdint>

namespace hilbert_explorer {

/// The key of (x, y).
constexpr std::uint64_t packCellKey(std::int32_t x, std::int32_t y) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y);
}
/// The x of a key (the inverse of packCellKey).
constexpr std::int32_t cellKeyX(std::uint64_t key) { return static_cast<std::int32_t>(static_cast<std::uint32_t>(key >> 32)); }
/// The y of a key.
constexpr std::int32_t cellKeyY(std::uint64_t key) { return static_cast<std::int32_t>(static_cast<std::uint32_t>(key & 0xffffffffu)); }

}  // namespace hilbert_explorer
