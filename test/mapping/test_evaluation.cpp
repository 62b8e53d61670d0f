// rocAuc against a brute-force pair-counting oracle; held-out masks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "hilbert_explorer/mapping/evaluation.h"
#include "test_support.h"

namespace he = hilbert_explorer;

namespace {
constexpr double kAucTol = 1e-12;
constexpr double kOnBeamTol = 1e-9;  // distance of a test point from its beam's line, m
// Random placement: with 9,000 uniform draws the share in the last 10% of the beams is 0.1 within
// about 3 standard deviations (0.003 each).
constexpr double kUniformShareTol = 0.01;

// `n` beams of lengths 0.3 .. 12 m fanning out of (1, 2), every third one without a return.
std::vector<he::UsableBeam> fan(int n) {
  std::vector<he::UsableBeam> beams;
  for (int k = 0; k < n; ++k) {
    const double a = 0.05 * k, d = 0.3 + std::fmod(1.7 * k, 11.7);
    beams.push_back({{1.0, 2.0}, {1.0 + d * std::cos(a), 2.0 + d * std::sin(a)}, d, k % 3 != 0});
  }
  return beams;
}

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

TEST(HeldOutPoints, StratifiedIsTheOldProtocolExactly) {
  // A scan through ScanToTrainingData with 2 m free spacing gave the old test points.
  he::LaserScan scan;
  scan.T_map_sensor = {0.5, -1.0, 0.3};
  scan.angle_min_rad = -1.5;
  scan.angle_increment_rad = 0.01;
  scan.range_max_m = 20.0;
  for (int i = 0; i < 300; ++i) scan.ranges_m.push_back(0.2 + std::fmod(0.37 * i, 25.0));
  he::ScanToTrainingData::Config tc;
  tc.max_range_m = 20.0;
  const he::ScanToTrainingData train(tc);
  tc.free_sample_spacing_m = 2.0;
  tc.free_point_placement = he::ScanToTrainingData::FreePointPlacement::kStratified;
  const auto old_points = he::ScanToTrainingData(tc)(scan).points;
  he::HeldOutPoints::Config hc;
  hc.placement = he::HoldoutPlacement::kStratified;
  const auto pts = he::HeldOutPoints(hc)(train.usableBeams(scan), 7);
  ASSERT_EQ(pts.size(), old_points.size());
  for (std::size_t k = 0; k < pts.size(); ++k) {
    EXPECT_EQ(pts[k].x_m, old_points[k].x_m);
    EXPECT_EQ(pts[k].y_m, old_points[k].y_m);
    EXPECT_EQ(pts[k].occupied, old_points[k].occupied);
  }
}

TEST(HeldOutPoints, RandomPointsAreUniformOnTheBeamsAndReachTheHit) {
  const auto beams = fan(3000);
  const he::HeldOutPoints held;  // random, 2 m, seed 1
  const auto pts = held(beams, 3);
  std::size_t k = 0, free_points = 0, near_end = 0, within_10cm_of_hit = 0;
  for (const auto& b : beams) {
    if (b.hit) {
      ASSERT_TRUE(pts[k].occupied);
      EXPECT_EQ(pts[k].x_m, b.end.x_m);
      EXPECT_EQ(pts[k].y_m, b.end.y_m);
      ++k;
    }
    const int n = std::max(1, static_cast<int>(std::floor(b.length_m / 2.0)));
    for (int f = 0; f < n; ++f, ++k) {
      const he::LabelledPoint& p = pts[k];
      ASSERT_FALSE(p.occupied);
      const double dx = p.x_m - b.origin.x_m, dy = p.y_m - b.origin.y_m;
      const double ux = (b.end.x_m - b.origin.x_m) / b.length_m, uy = (b.end.y_m - b.origin.y_m) / b.length_m;
      const double t = dx * ux + dy * uy;
      EXPECT_NEAR(dx * uy - dy * ux, 0.0, kOnBeamTol);  // on the beam's line
      EXPECT_GT(t, 0.0);
      EXPECT_LT(t, b.length_m);
      ++free_points;
      near_end += t > 0.9 * b.length_m ? 1 : 0;
      within_10cm_of_hit += b.hit && t > b.length_m - 0.1 ? 1 : 0;
    }
  }
  EXPECT_EQ(k, pts.size());
  EXPECT_GT(free_points, 8000u);
  EXPECT_NEAR(static_cast<double>(near_end) / free_points, 0.1, kUniformShareTol);
  // The stratified protocol never comes this close to a wall; the random one does.
  EXPECT_GT(within_10cm_of_hit, 50u);
}

// The distances to the beams' ends come out beside the points, one each, in the same order: 0 for
// a hit, length - t for a free point at t along its beam; the points are those of the plain call.
TEST(HeldOutPoints, EndDistancesMatchThePointsOneForOne) {
  const auto beams = fan(500);
  const he::HeldOutPoints held;
  std::vector<double> end_m{-1.0};  // appended to, not replaced
  const auto pts = held(beams, 3, &end_m);
  const auto plain = held(beams, 3);
  ASSERT_EQ(pts.size(), plain.size());
  ASSERT_EQ(end_m.size(), pts.size() + 1);
  std::size_t k = 0;
  for (const auto& b : beams) {
    if (b.hit) {
      EXPECT_EQ(end_m[k + 1], 0.0);
      ++k;
    }
    const int n = std::max(1, static_cast<int>(std::floor(b.length_m / 2.0)));
    for (int f = 0; f < n; ++f, ++k) {
      EXPECT_EQ(pts[k].x_m, plain[k].x_m);
      const double t = std::hypot(pts[k].x_m - b.origin.x_m, pts[k].y_m - b.origin.y_m);
      EXPECT_NEAR(end_m[k + 1], b.length_m - t, kOnBeamTol);
    }
  }
  EXPECT_EQ(k, pts.size());
}

TEST(HeldOutPoints, RandomPointsAreReproducibleAndPerScan) {
  const auto beams = fan(200);
  he::HeldOutPoints::Config c;
  const he::HeldOutPoints a(c), b(c);
  const auto first = a(beams, 11);
  const auto again = b(beams, 11);  // another object, same seed and scan: the same points
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].x_m, again[k].x_m);
    EXPECT_EQ(first[k].y_m, again[k].y_m);
  }
  a(beams, 12);  // asking for other scans in between changes nothing
  const auto third = a(beams, 11);
  EXPECT_EQ(third.back().x_m, first.back().x_m);
  // Another scan index or another seed gives other points (same count).
  const auto other_scan = a(beams, 12);
  c.seed = 2;
  const auto other_seed = he::HeldOutPoints(c)(beams, 11);
  ASSERT_EQ(other_scan.size(), first.size());
  ASSERT_EQ(other_seed.size(), first.size());
  std::size_t differ_scan = 0, differ_seed = 0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    if (first[k].occupied) continue;
    differ_scan += other_scan[k].x_m != first[k].x_m ? 1 : 0;
    differ_seed += other_seed[k].x_m != first[k].x_m ? 1 : 0;
  }
  EXPECT_GT(differ_scan, first.size() / 2);
  EXPECT_GT(differ_seed, first.size() / 2);
}

TEST(HeldOutPoints, ConfigAndNames) {
  he::HeldOutPoints::Config c;
  c.free_spacing_m = 0.0;
  EXPECT_NE(he::test::errorOf([&] { he::HeldOutPoints{c}; }).find("HeldOutPoints::Config::free_spacing_m"),
            std::string::npos);
  EXPECT_EQ(he::parseHoldoutPlacement("random"), he::HoldoutPlacement::kRandom);
  EXPECT_EQ(he::toString(he::HoldoutPlacement::kStratified), "stratified");
  EXPECT_NE(he::test::errorOf([] { he::parseHoldoutPlacement("strata"); }).find("'strata'"), std::string::npos);
  // A beam of length 0.3 m still gets one free point; 5 m gets floor(5 / 2) = 2.
  const std::vector<he::UsableBeam> beams{{{0, 0}, {0.3, 0}, 0.3, true}, {{0, 0}, {0, 5}, 5.0, false}};
  EXPECT_EQ(he::HeldOutPoints()(beams, 0).size(), 1u + 1u + 2u);
}
