// ScanToTrainingData: labelling, free-point sampling, and every kind of bad range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "hilbert_explorer/mapping/training_data.h"

namespace he = hilbert_explorer;

namespace {
constexpr double kPosTol = 1e-12;

he::LaserScan scanOf(std::vector<double> ranges, double range_max = 30.0) {
  he::LaserScan s;
  s.T_map_sensor = {1.0, 2.0, M_PI / 2};
  s.angle_min_rad = -M_PI / 2;
  s.angle_increment_rad = M_PI / 180.0;
  s.range_max_m = range_max;
  s.ranges_m = std::move(ranges);
  return s;
}
}  // namespace

TEST(ScanToTrainingData, EndPointOccupiedAndFreePointsAtTheStrataCentres) {
  he::ScanToTrainingData::Config c;
  c.free_sample_spacing_m = 2.0;
  c.free_point_placement = he::ScanToTrainingData::FreePointPlacement::kStratified;
  const he::ScanToTrainingData f(c);
  // Beam 0 points along the sensor's -90 deg = map +x (theta = 90 deg).
  const auto td = f(scanOf({5.0}));
  ASSERT_EQ(td.points.size(), 3u);  // 1 hit + floor(5 / 2) = 2 free
  EXPECT_TRUE(td.points[0].occupied);
  EXPECT_NEAR(td.points[0].x_m, 6.0, kPosTol);
  EXPECT_NEAR(td.points[0].y_m, 2.0, kPosTol);
  EXPECT_FALSE(td.points[1].occupied);
  EXPECT_NEAR(td.points[1].x_m, 1.0 + 1.25, kPosTol);
  EXPECT_NEAR(td.points[2].x_m, 1.0 + 3.75, kPosTol);
  // A short beam still gets one free point (max(1, floor(d/2))).
  EXPECT_EQ(f(scanOf({0.7})).points.size(), 2u);
}

TEST(ScanToTrainingData, ShiftedFreePointsFillTheirStrataReproducibly) {
  const he::ScanToTrainingData f;  // the defaults: shifted
  const double spacing = f.config().free_sample_spacing_m;
  std::vector<double> ranges;
  for (int i = 0; i < 180; ++i) ranges.push_back(0.5 + 0.05 * i);  // 0.5 .. 9.45 m
  const auto scan = scanOf(ranges);
  const auto td = f(scan);
  std::size_t k = 0, free_points = 0, last_tenth = 0;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double d = ranges[i];
    const int n = std::max(1, static_cast<int>(std::floor(d / spacing)));
    ASSERT_TRUE(td.points[k++].occupied);
    double first_t = 0.0;
    for (int s = 0; s < n; ++s, ++k) {
      const auto& p = td.points[k];
      ASSERT_FALSE(p.occupied);
      const double t = std::hypot(p.x_m - 1.0, p.y_m - 2.0);
      EXPECT_GT(t, s * d / n - kPosTol) << "beam " << i << " stratum " << s;  // inside its stratum
      EXPECT_LT(t, (s + 1) * d / n + kPosTol);
      if (s == 0) first_t = t;
      EXPECT_NEAR(t - first_t, s * d / n, kPosTol);  // the comb keeps its spacing d / n
      ++free_points;
      last_tenth += t > (s + 0.9) * d / n ? 1 : 0;
    }
  }
  EXPECT_EQ(k, td.points.size());
  // Shifted uniformly: about a tenth of the points in their stratum's last tenth (none at the
  // centres); one offset per beam, 180 beams: 3 sigma = 0.07.
  EXPECT_NEAR(static_cast<double>(last_tenth) / free_points, 0.1, 0.07);
  // The same scan gives the same points; another stamp or seed gives others.
  const auto again = he::ScanToTrainingData()(scan);
  ASSERT_EQ(again.points.size(), td.points.size());
  for (std::size_t i = 0; i < td.points.size(); ++i) EXPECT_EQ(again.points[i].x_m, td.points[i].x_m);
  auto later = scan;
  later.stamp_s += 0.1;
  he::ScanToTrainingData::Config c;
  c.seed = 7;
  std::size_t differ_stamp = 0, differ_seed = 0;
  const auto other_stamp = f(later), other_seed = he::ScanToTrainingData(c)(scan);
  for (std::size_t i = 0; i < td.points.size(); ++i) {
    differ_stamp += other_stamp.points[i].x_m != td.points[i].x_m ? 1 : 0;
    differ_seed += other_seed.points[i].x_m != td.points[i].x_m ? 1 : 0;
  }
  EXPECT_GT(differ_stamp, free_points / 2);
  EXPECT_GT(differ_seed, free_points / 2);
  // The same scan carried by another driver: a stamp rounded to whole nanoseconds (ROS), a pose
  // through a quaternion (tf): the same points (the key is the stamp to the microsecond, the
  // pose to the micrometre and microradian).
  auto carried = scan;
  carried.stamp_s += 3e-10;
  carried.T_map_sensor.x_m += 4e-15;
  carried.T_map_sensor.theta_rad = std::nextafter(carried.T_map_sensor.theta_rad, 10.0);
  const auto same = f(carried);
  ASSERT_EQ(same.points.size(), td.points.size());
  for (std::size_t i = 0; i < td.points.size(); ++i) EXPECT_NEAR(same.points[i].x_m, td.points[i].x_m, 1e-12) << i;
  EXPECT_EQ(he::parseFreePointPlacement("stratified"), he::ScanToTrainingData::FreePointPlacement::kStratified);
  EXPECT_EQ(he::toString(he::ScanToTrainingData::FreePointPlacement::kShifted), "shifted");
  EXPECT_THROW(he::parseFreePointPlacement("random"), std::invalid_argument);
}

TEST(ScanToTrainingData, BadRangesAreDroppedAndCounted) {
  he::ScanToTrainingData::Config c;
  c.min_range_m = 0.1;
  const he::ScanToTrainingData f(c);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const auto td = f(scanOf({nan, inf, -inf, -1.0, 0.05, 0.0, 3.0}));
  EXPECT_EQ(td.dropped_invalid, 4u);    // NaN, +inf, -inf, negative
  EXPECT_EQ(td.dropped_below_min, 2u);  // 0.05 and 0 are below 0.1
  EXPECT_EQ(td.beams_used, 1u);
  for (const auto& p : td.points) {
    EXPECT_TRUE(std::isfinite(p.x_m) && std::isfinite(p.y_m));
  }
  // The sensor's own minimum counts too.
  auto s = scanOf({0.3, 3.0});
  s.range_min_m = 0.5;
  EXPECT_EQ(he::ScanToTrainingData()(s).dropped_below_min, 1u);
}

TEST(ScanToTrainingData, NoReturnBeamsGiveFreePointsUpToMaxRangeOrAreDropped) {
  he::ScanToTrainingData::Config c;
  c.max_range_m = 8.0;
  c.free_sample_spacing_m = 1.0;
  auto s = scanOf({81.83, 12.0, 4.0}, 81.83);
  s.no_return = {1, 0, 0};
  const auto td = he::ScanToTrainingData(c)(s);
  std::size_t occupied = 0;
  for (const auto& p : td.points) {
    occupied += p.occupied;
    EXPECT_LE(std::hypot(p.x_m - 1.0, p.y_m - 2.0), 8.0 + kPosTol);
  }
  EXPECT_EQ(occupied, 1u);                   // only the 4 m beam returned within max range
  EXPECT_EQ(td.points.size(), 8u + 8u + 5u);  // 8 + 8 free (no-return, beyond max), 4 free + 1 hit
  c.free_space_from_no_return = false;
  const auto dropped = he::ScanToTrainingData(c)(s);
  EXPECT_EQ(dropped.dropped_no_return, 2u);
  EXPECT_EQ(dropped.points.size(), 5u);
}

TEST(ScanToTrainingData, ConfigAndScanErrorsNameTheProblem) {
  he::ScanToTrainingData::Config c;
  c.free_sample_spacing_m = 0.0;
  EXPECT_THROW(he::ScanToTrainingData{c}, std::invalid_argument);
  c = {};
  c.max_range_m = std::nan("");
  EXPECT_THROW(he::ScanToTrainingData{c}, std::invalid_argument);
  c = {};
  c.min_range_m = 5.0;
  c.max_range_m = 4.0;
  try {
    he::ScanToTrainingData f(c);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_range_m"), std::string::npos);
  }
  auto s = scanOf({1.0, 2.0});
  s.no_return = {0};
  EXPECT_THROW(he::ScanToTrainingData()(s), std::invalid_argument);
}

TEST(ScanToTrainingData, NoReturnFreeSpaceStopsAtTheSensorsOwnRange) {
  he::ScanToTrainingData::Config c;
  c.max_range_m = 30.0;
  c.free_sample_spacing_m = 1.0;
  auto s = scanOf({8.0}, 8.0);  // an 8 m sensor that saw nothing
  s.no_return = {1};
  const auto td = he::ScanToTrainingData(c)(s);
  ASSERT_EQ(td.points.size(), 8u);
  for (const auto& p : td.points) {
    EXPECT_FALSE(p.occupied);
    EXPECT_LE(std::hypot(p.x_m - 1.0, p.y_m - 2.0), 8.0 + kPosTol);
  }
}

TEST(ScanToTrainingData, AScanWithoutRangeMaxKeepsItsHits) {
  // Found in review: range_max_m = 0 (the LaserScan default) made every beam a no-return.
  he::LaserScan s = scanOf({10.0}, 0.0);
  const auto td = he::ScanToTrainingData()(s);
  ASSERT_FALSE(td.points.empty());
  EXPECT_TRUE(td.points[0].occupied);
  for (const auto& p : td.points) EXPECT_LE(std::hypot(p.x_m - 1.0, p.y_m - 2.0), 10.0 + kPosTol);
}

TEST(ScanToTrainingData, FreeSpacingHasASaneMinimum) {
  he::ScanToTrainingData::Config c;
  c.free_sample_spacing_m = 1e-12;  // would ask for 1e13 points per beam
  EXPECT_THROW(he::ScanToTrainingData{c}, std::invalid_argument);
}

TEST(ScanToTrainingData, NearHitFreePointsLieJustInFrontOfTheHitAndLeaveTheCombAlone) {
  std::vector<double> ranges;
  for (int i = 0; i < 180; ++i) ranges.push_back(0.15 + 0.05 * i);  // 0.15 .. 9.1 m
  const auto scan = scanOf(ranges);
  const auto plain = he::ScanToTrainingData()(scan);
  he::ScanToTrainingData::Config c;
  c.near_hit_free_points = 2;
  c.near_hit_free_min_m = 0.1;
  c.near_hit_free_max_m = 0.3;
  const auto td = he::ScanToTrainingData(c)(scan);
  // Per beam: the hit, the comb (the same points as without the option), then the near-hit points
  // at 0.1 .. 0.3 m before the hit; a beam no longer than the distance gets none.
  std::size_t k = 0, j = 0, near = 0;
  for (const double d : ranges) {
    ASSERT_TRUE(td.points[k].occupied);
    ASSERT_TRUE(plain.points[j].occupied);
    ++k, ++j;
    while (j < plain.points.size() && !plain.points[j].occupied) {
      ASSERT_LT(k, td.points.size());
      EXPECT_EQ(td.points[k].x_m, plain.points[j].x_m);
      EXPECT_EQ(td.points[k].y_m, plain.points[j].y_m);
      ++k, ++j;
    }
    while (k < td.points.size() && !td.points[k].occupied) {
      const double t = std::hypot(td.points[k].x_m - 1.0, td.points[k].y_m - 2.0);
      EXPECT_GE(d - t, 0.1 - kPosTol);
      EXPECT_LE(d - t, 0.3 + kPosTol);
      ++k, ++near;
    }
  }
  EXPECT_EQ(k, td.points.size());
  EXPECT_GT(near, 2u * 170u);  // all but the shortest beams get both
  EXPECT_LE(near, 2u * 180u);
  c.near_hit_free_max_m = 0.05;  // below the minimum
  EXPECT_THROW(he::ScanToTrainingData{c}, std::invalid_argument);
  c.near_hit_free_max_m = 0.3;
  c.near_hit_free_points = -1;
  EXPECT_THROW(he::ScanToTrainingData{c}, std::invalid_argument);
}
