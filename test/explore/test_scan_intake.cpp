// The explorer's scan intake (scan_intake.h): inputs on fixed grids and the explorer's clock, scan
// health counted for every scan, the integration gate's travel / turn rule with its tie tolerance,
// and the no-return filter against a wall the view holds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/scan_intake.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

he::LaserScan scanOf(std::vector<double> ranges, double stamp_s, he::Pose2 pose = {1.0, 2.0, 0.0}) {
  he::LaserScan s;
  s.T_map_sensor = pose;
  s.angle_min_rad = -he::kPi;
  s.angle_increment_rad = 2.0 * he::kPi / static_cast<double>(ranges.size());
  s.range_max_m = 8.0;
  s.ranges_m = std::move(ranges);
  s.stamp_s = stamp_s;
  return s;
}
TEST(ScanIntake, PutsInputsOnTheGridsAndTheClockOnTheFirstInput) {
  he::ScanIntake in;
  he::LaserScan s = scanOf({1.0 + 1e-12, 2.0}, 1000.25);
  s.T_map_sensor = {1.0 + 1e-13, 2.0 - 3e-12, 2.0 * he::kPi + 1.0};
  const he::LaserScan t = in.take(s);
  EXPECT_EQ(t.stamp_s, 0.0);  // the first input starts the clock
  EXPECT_EQ(t.ranges_m[0], static_cast<double>(static_cast<float>(1.0 + 1e-12)));
  EXPECT_EQ(t.T_map_sensor.x_m, 1.0);
  EXPECT_EQ(t.T_map_sensor.y_m, 2.0);
  EXPECT_NEAR(t.T_map_sensor.theta_rad, 1.0, 1e-9);  // wrapped to (-pi, pi]
  EXPECT_DOUBLE_EQ(in.onClock(1000.3500004), 0.1);          // 1 us grid
  EXPECT_EQ(in.onClock(1000.3500004), in.onClock(1000.3500001));
}

TEST(ScanIntake, CountsWhatTheScansLookLike) {
  he::ScanIntake in;
  in.take(scanOf({1.0, kNan, -1.0, 8.0}, 0.0));                 // one invalid NaN, one negative, one at range_max
  in.take(scanOf({1.0, 2.0}, 0.2));                             // another beam count
  const he::LaserScan late = in.take(scanOf({1.0, 2.0, 3.0, 4.0}, 0.05));  // 0.15 s late
  EXPECT_FALSE(in.lastWasNewest());
  EXPECT_EQ(late.stamp_s, 0.05);
  in.take(scanOf({1.0, 2.0, 3.0, 4.0}, 0.3));
  EXPECT_TRUE(in.lastWasNewest());
  const he::ScanHealth& h = in.health();
  EXPECT_EQ(h.scans, 4u);
  EXPECT_EQ(h.beams, 14u);
  EXPECT_EQ(h.beams_invalid, 2u);
  EXPECT_EQ(h.beams_no_return, 1u);
  EXPECT_EQ(h.scans_other_beam_count, 1u);
  EXPECT_EQ(h.scans_out_of_order, 1u);
  EXPECT_NEAR(h.max_lateness_s, 0.15, 1e-9);
  EXPECT_DOUBLE_EQ(in.newestStampS(), 0.3);
}

TEST(ScanIntake, RefusesABadScanAndCountsNothing) {
  he::ScanIntake in;
  he::LaserScan s = scanOf({1.0, 2.0}, 0.0, {kNan, 0.0, 0.0});
  EXPECT_THROW(in.take(s), std::invalid_argument);
  s = scanOf({1.0, 2.0}, 0.0);
  s.no_return = {0};
  EXPECT_THROW(in.take(s), std::invalid_argument);
  EXPECT_EQ(in.health().scans, 0u);
}

TEST(IntegrationGate, MapsTheFirstScanThenEveryTravelOrTurn) {
  he::IntegrationGate gate(0.2, 0.3);
  const he::Pose2 a{0.0, 0.0, 0.0};
  EXPECT_TRUE(gate.due(a));
  gate.integrated(a);
  EXPECT_FALSE(gate.due({0.1, 0.0, 0.0}));
  EXPECT_FALSE(gate.due({0.0, 0.0, 0.29}));
  EXPECT_TRUE(gate.due({0.2 - 1e-9, 0.0, 0.0}));  // a tie within rounding counts as met
  EXPECT_TRUE(gate.due({0.0, 0.0, -0.3}));
  EXPECT_TRUE(gate.due({0.0, 0.0, 2.0 * he::kPi - 0.3}));  // the turn is wrapped
  EXPECT_FALSE(gate.due({0.0, 0.0, 2.0 * he::kPi - 0.1}));
}

// Two rooms behind a 0.2 m wall at x 4.4-4.6: from (2.5, 3) a no-return beam eastwards crosses the
// wall the view holds within 8 m, but not within 1 m; one westwards crosses the room's west wall.
TEST(NoReturnFilter, FlagsTheBeamsWhoseFreeStretchCrossesAKnownWall) {
  const auto world = he::explore_test::paintWorld(9.0, 6.0, {{0.5, 1.0, 4.4, 5.0}, {4.6, 1.0, 8.5, 5.0}});
  const he::RealTimeHilbertMap map = he::explore_test::scannedMap(*world, {{2.5, 3.0, 0.0}, {3.5, 3.0, 0.0}});
  const he::MapView view(map.map(), nullptr, he::MapViewConfig());
  he::LaserScan s = scanOf({8.0, 8.0, 8.0}, 0.0, {2.5, 3.0, 0.0});
  s.angle_min_rad = 0.0;
  s.angle_increment_rad = he::kPi / 2.0;  // east, north, west
  s.no_return = {1, 0, 1};                    // the north beam returned: never flagged
  EXPECT_EQ(he::noReturnBeamsThroughWalls(s, view, 8.0), (std::vector<std::size_t>{0, 2}));
  EXPECT_TRUE(he::noReturnBeamsThroughWalls(s, view, 1.0).empty());
}

}  // namespace
