// rocAuc against a brute-force pair-counting oracle; held-out masks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hilbert_explorer/mapping/evaluation.h"

namespace he = hilbert_explorer;

namespace {
constexpr double kAucTol = 1e-12;

double pairOracle(const std::vector<double>& s, const std::vector<std::uint8_t>& y) {
  double wins = 0.0, pairs = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t j = 0; j < s.size(); ++j) {
      if (y[i] && !y[j]) {
        pairs += 1.0;
        wins += s[i] > s[j] ? 1.0 : (s[i] == s[j] ? 0.5 : 0.0);
      }
    }
  }
  return wins / pairs;
}
}  // namespace

TEST(RocAuc, MatchesPairCountingOracleWithTies) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> level(0, 9);  // coarse scores: many ties
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> s;
    std::vector<std::uint8_t> y;
    for (int k = 0; k < 300; ++k) {
      const bool pos = rng() % 3 == 0;
      y.push_back(pos);
      s.push_back(0.1 * level(rng) + (pos ? 0.2 : 0.0));
    }
    EXPECT_NEAR(he::rocAuc(s, y), pairOracle(s, y), kAucTol);
  }
}

TEST(RocAuc, ExtremesAndErrors) {
  EXPECT_DOUBLE_EQ(he::rocAuc({0.1, 0.2, 0.9}, {0, 0, 1}), 1.0);
  EXPECT_DOUBLE_EQ(he::rocAuc({0.9, 0.2, 0.1}, {0, 0, 1}), 0.0);
  EXPECT_DOUBLE_EQ(he::rocAuc({0.5, 0.5}, {0, 1}), 0.5);
  EXPECT_TRUE(std::isnan(he::rocAuc({0.5, 0.6}, {1, 1})));
  EXPECT_THROW(he::rocAuc({0.5}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(he::rocAuc({std::nan(""), 0.5}, {0, 1}), std::invalid_argument);
}

TEST(Holdout, EveryKAndBlocks) {
  const auto every = he::holdoutEveryK(910, 10);
  EXPECT_EQ(std::count(every.begin(), every.end(), true), 91);
  EXPECT_TRUE(every[9]);
  EXPECT_FALSE(every[0]);
  EXPECT_THROW(he::holdoutEveryK(10, 1), std::invalid_argument);

  const auto blocks = he::holdoutBlocks(910, 0.1, 40);
  EXPECT_EQ(std::count(blocks.begin(), blocks.end(), true), 91);
  // Consecutive runs: 40, 40, 11.
  std::vector<int> runs;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i] && (i == 0 || !blocks[i - 1])) runs.push_back(0);
    if (blocks[i]) ++runs.back();
  }
  EXPECT_EQ(runs, (std::vector<int>{40, 40, 11}));
  EXPECT_THROW(he::holdoutBlocks(10, 1.5, 4), std::invalid_argument);
  // Exactly round(fraction * n) held out for any split (found in review: 10 / 0.9 / 4 gave 8).
  for (std::size_t n : {10u, 37u, 100u, 910u}) {
    for (double f : {0.05, 0.1, 0.5, 0.9}) {
      for (std::size_t len : {1u, 4u, 40u}) {
        const auto m = he::holdoutBlocks(n, f, len);
        EXPECT_EQ(static_cast<long>(std::count(m.begin(), m.end(), true)), std::lround(f * n)) << n << " " << f << " " << len;
      }
    }
  }
}
