#pragma once
/// \file rng.h
/// The seeded random number generator of the planners: xoshiro256** (Blackman & Vigna, 2018)
/// seeded through SplitMix64.
///
/// Why not `std::mt19937_64` + `std::uniform_int_distribution`: the distributions of the standard
/// library are implementation-defined, so the same seed gives different trees with libstdc++ and
/// libc++. Every draw here is specified bit for bit, so a seed reproduces a search on any platform.
/// The state is 32 bytes (cheap to copy), a draw costs about 1 ns.

#include <cstdint>
#include <limits>

#include "hilbert_explorer/splitmix64.h"

namespace hilbert_explorer {

/// xoshiro256**: a 64-bit UniformRandomBitGenerator (usable with `<random>` distributions too),
/// plus the two bounded draws the planner needs, with platform-independent results.
class Rng {
 public:
  using result_type = std::uint64_t;

  /// Seeds the 256-bit state from `seed` with SplitMix64 (any seed is fine, 0 included).
  explicit Rng(std::uint64_t seed = 1) { reseed(seed); }

  /// Restarts the sequence as if constructed with `seed`.
  void reseed(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (std::uint64_t& word : s_) word = splitMix64(x);
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// The next 64 random bits.
  result_type operator()() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform integer in [0, n), exactly unbiased (rejection of the short last block); n >= 1.
  std::uint64_t uniformInt(std::uint64_t n) {
    if (n <= 1) return 0;
    // 2^64 mod n, computed as (2^64 - n) mod n without overflow.
    const std::uint64_t threshold = (0 - n) % n;
    for (;;) {
      const std::uint64_t r = (*this)();
      if (r >= threshold) return r % n;
    }
  }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t s_[4] = {0, 0, 0, 0};
};

}  // namespace hilbert_explorer
