// Cell keys (geometry/cell_key.h): a property test that every pair comes back from its key,
// negative and extreme coordinates included, and that neighbouring pairs get different keys.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <unordered_set>

#include "hilbert_explorer/geometry/cell_key.h"
#include "hilbert_explorer/planning/rng.h"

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

TEST(CellKey, NeighboursAroundTheOriginHaveDistinctKeys) {
  std::unordered_set<std::uint64_t> keys;
  for (std::int32_t x = -20; x <= 20; ++x) {
    for (std::int32_t y = -20; y <= 20; ++y) keys.insert(he::packCellKey(x, y));
  }
  EXPECT_EQ(keys.size(), 41u * 41u);
}
