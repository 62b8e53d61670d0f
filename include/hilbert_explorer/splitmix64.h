#pragma once
/// \file splitmix64.h
/// SplitMix64 (Steele, Lea & Flood 2014), the project's one 64-bit mixer: it seeds the planners'
/// generator (planning/rng.h) and places the seeded points of training and held-out data
/// (mapping/). Specified bit for bit, so the same seed gives the same numbers on every platform
/// (the standard library's distributions are implementation-defined). O(1) each.
#include <cstdint>

namespace hilbert_explorer {

/// The next output; advances `state` by the golden-ratio increment.
inline std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Uniform on the open interval (0, 1): 53 random bits, offset by half a step (never 0 or 1).
inline double uniformOpen01(std::uint64_t& state) {
  return (static_cast<double>(splitMix64(state) >> 11) + 0.5) * 0x1.0p-53;
}

/// A stream state from a seed and a 64-bit key (scan index, hash of a scan, ...): two SplitMix64
/// steps apart, so that neighbouring keys give unrelated streams.
inline std::uint64_t streamState(std::uint64_t seed, std::uint64_t key) {
  std::uint64_t state = seed;
  state ^= splitMix64(state) + key;
  splitMix64(state);
  return state;
}

}  // namespace hilbert_explorer
