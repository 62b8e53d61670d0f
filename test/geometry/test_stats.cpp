// stats.h: the one quantile every report uses, against a brute-force oracle (numpy's "linear"
// definition written out: the value at rank q (n - 1), interpolated between its two neighbours).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "hilbert_explorer/stats.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kTol = 1e-12;

double oracle(const std::vector<double>& v, double q) {
  // The k-th smallest by counting, no sort: rank r holds the element with exactly r smaller ones
  // (ties broken by index).
  const auto kth = [&](std::size_t r) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      std::size_t below = 0;
      for (std::size_t j = 0; j < v.size(); ++j) below += v[j] < v[i] || (v[j] == v[i] && j < i);
      if (below == r) return v[i];
    }
    return std::nan("");
  };
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return kth(lo) + (pos - static_cast<double>(lo)) * (kth(hi) - kth(lo));
}

}  // namespace

TEST(Quantile, MatchesTheRankOracleOnRandomSamples) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> value(-5.0, 5.0);
  std::uniform_int_distribution<int> size(1, 40);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(static_cast<std::size_t>(size(rng)));
    for (double& x : v) x = std::round(value(rng) * 4.0) / 4.0;  // ties on purpose
    for (double q : {0.0, 0.1, 0.25, 0.5, 0.9, 0.99, 1.0}) EXPECT_NEAR(he::quantile(v, q), oracle(v, q), kTol) << "n " << v.size() << " q " << q;
  }
}

TEST(Quantile, KnownAnswers) {
  EXPECT_DOUBLE_EQ(he::quantile({3.0, 1.0, 2.0, 4.0}, 0.5), 2.5);  // the two middle ones averaged
  EXPECT_DOUBLE_EQ(he::quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(he::quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.9), 4.6);
  EXPECT_DOUBLE_EQ(he::quantile({1.0, 9.0}, 1.0), 9.0);
  EXPECT_DOUBLE_EQ(he::quantile({1.0, 9.0}, 2.0), 9.0);  // q is clamped to [0, 1]
}

TEST(Quantile, EmptyIsNaNOrTheCallersValue) {
  EXPECT_TRUE(std::isnan(he::quantile({}, 0.5)));
  EXPECT_EQ(he::quantileOr({}, 0.5, 0.0), 0.0);
  EXPECT_EQ(he::quantileOr({}, 0.99, -1.0), -1.0);
  EXPECT_DOUBLE_EQ(he::quantileOr({3.0, 1.0}, 0.5, 0.0), 2.0);
}
