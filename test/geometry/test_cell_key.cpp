// Cell keys (geometry/cell_key.h): a property test that every pair comes back from its key,
// negative and extreme coordinates included, and known answers; SplitMix64's known answers.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "hilbert_explorer/geometry/cell_key.h"
#include "hilbert_explorer/planning/rng.h"
#include "hilbert_explorer/splitmix64.h"

namespace he = hilbert_explorer;

TEST(CellKey, EveryPairComesBackFromItsKey) {
  constexpr std::int32_t kMin = std::numeric_limits<std::int32_t>::min(), kMax = std::numeric_limits<std::int32_t>::max();
  for (const std::int32_t x : {kMin, -1, 0, 1, kMax}) {
    for (const std::int32_t y : {kMin, -1, 0, 1, kMax}) {
      const std::uint64_t k = he::packCellKey(x, y);
      EXPECT_EQ(he::cellKeyX(k), x);
      EXPECT_EQ(he::cellKeyY(k), y);
    }
  }
  he::Rng rng(5);
  for (int n = 0; n < 10000; ++n) {
    const auto x = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    const auto y = static_cast<std::int32_t>(static_cast<std::uint32_t>(rng()));
    const std::uint64_t k = he::packCellKey(x, y);
    ASSERT_EQ(he::cellKeyX(k), x);
    ASSERT_EQ(he::cellKeyY(k), y);
  }
}

// Known answers: x in the high word, y in the low, two's complement (the layout the block index
// and the obstacle marks had before they shared this packing).
TEST(CellKey, KnownAnswers) {
  EXPECT_EQ(he::packCellKey(-1, 2), 0xffffffff00000002ull);
  EXPECT_EQ(he::packCellKey(3, -1), 0x00000003ffffffffull);
  EXPECT_EQ(he::packCellKey(0, 0), 0u);
}

// SplitMix64 from state 0 (the reference sequence of Steele, Lea & Flood's generator), and
// Rng's seeding through it: the shared mixer is the one both had.
TEST(SplitMix64, KnownAnswers) {
  std::uint64_t state = 0;
  EXPECT_EQ(he::splitMix64(state), 0xe220a8397b1dcdafull);
  EXPECT_EQ(he::splitMix64(state), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(state, 2u * 0x9e3779b97f4a7c15ull);
}
