// The explorer's collision monitor (safety_governor.h) in a room scanned into the explorer's map:
// a property test (whatever the command, what the governor lets through ends in known-free space,
// or turns on the spot), commands in the open pass untouched, and raw hits the view lacks slow or
// stop the robot only while it moves towards them.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/safety_governor.h"
#include "hilbert_explorer/planning/rng.h"

namespace he = hilbert_explorer;

namespace {

struct Room : ::testing::Test, he::explore_test::ScannedRoom {
  he::SafetyGovernor::Config config;

  // A scan from `pose` with one beam straight ahead hitting at `range_m` (a speck the view lacks).
  static he::LaserScan speck(const he::Pose2& pose, double range_m) {
    he::LaserScan s;
    s.T_map_sensor = pose;
    s.angle_increment_rad = 0.01;
    s.range_max_m = 8.0;
    s.ranges_m = {range_m};
    return s;
  }
  static double uniform(he::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); }
  // A random pose in the room whose robot disc is safe (the property tests' starting points).
  he::Pose2 safePose(he::Rng& rng) const {
    while (true) {
      const he::Pose2 pose{uniform(rng, 0.8, 8.2), uniform(rng, 1.3, 4.7), uniform(rng, -he::kPi, he::kPi)};
      if (view.isSafe(pose.position(), config.robot_radius_m)) return pose;
    }
  }
};

TEST_F(Room, CommandsInTheOpenPassUntouched) {
  const he::SafetyGovernor governor(config);
  const he::SafetyGovernor::Verdict v = governor.govern({4.5, 3.0, 0.0}, {0.5, 0.3}, view);
  EXPECT_FALSE(v.intervened);
  EXPECT_FALSE(v.replan);
  EXPECT_EQ(v.command.v_mps, 0.5);
  EXPECT_EQ(v.command.omega_radps, 0.3);
}

// Property: from random safe poses with random commands, a command the governor lets through with
// v != 0 ends its look-ahead arc with the disc in known-free space; the rest turn on the spot or
// stop. Commands towards a wall are changed at least once.
TEST_F(Room, WhatItLetsThroughEndsInFreeSpace) {
  const he::SafetyGovernor governor(config);
  he::Rng rng(11);
  std::size_t changed = 0, checked = 0;
  while (checked < 500) {
    const he::Pose2 pose = safePose(rng);
    ++checked;
    const he::VelocityCommand cmd{uniform(rng, -0.5, 1.0), uniform(rng, -1.5, 1.5)};
    const he::SafetyGovernor::Verdict v = governor.govern(pose, cmd, view);
    if (v.command.v_mps != cmd.v_mps || v.command.omega_radps != cmd.omega_radps) ++changed;
    EXPECT_EQ(v.intervened, v.command.v_mps != cmd.v_mps || v.command.omega_radps != cmd.omega_radps);
    if (v.command.v_mps == 0.0) continue;
    const he::Pose2 end = he::integrateUnicycle(pose, v.command.v_mps, v.command.omega_radps, config.lookahead_s);
    EXPECT_TRUE(view.isSafe(end.position(), config.robot_radius_m)) << pose.x_m << ", " << pose.y_m << " cmd " << cmd.v_mps;
  }
  EXPECT_GT(changed, 10u);  // near the walls the governor had work to do
}

TEST_F(Room, ARawHitAheadSlowsOrStopsTheRobotButNotOneBehind) {
  const he::Pose2 pose{4.5, 3.0, 0.0};
  he::SafetyGovernor far(config);
  far.takeHits(speck(pose, 0.4), &view);  // 0.4 m ahead: full speed reaches it, half speed does not
  he::SafetyGovernor::Verdict v = far.govern(pose, {0.5, 0.0}, view);
  EXPECT_TRUE(v.intervened && v.for_hit);
  EXPECT_EQ(v.command.v_mps, 0.25);
  EXPECT_TRUE(v.hits_to_mark.empty());

  he::SafetyGovernor near(config);
  near.takeHits(speck(pose, 0.25), &view);  // every speed reaches it: stop, mark it, replan
  v = near.govern(pose, {0.5, 0.0}, view);
  EXPECT_EQ(v.command.v_mps, 0.0);
  EXPECT_EQ(v.command.omega_radps, 0.0);
  EXPECT_TRUE(v.replan && v.for_hit);
  ASSERT_EQ(v.hits_to_mark.size(), 1u);
  EXPECT_NEAR(v.hits_to_mark[0].x_m, 4.75, 1e-6);
  // Backing away from it, or with the check off, nothing stops the robot.
  EXPECT_FALSE(near.govern(pose, {-0.3, 0.0}, view).intervened);
  config.hit_range_m = 0.0;
  he::SafetyGovernor off(config);
  off.takeHits(speck(pose, 0.25), &view);
  EXPECT_FALSE(off.govern(pose, {0.5, 0.0}, view).intervened);
}

// A hit next to something the view holds (here a one-cell mark: a door jamb the map only just
// knows) is no open hit to stop for with a margin, but the disc itself must not reach it.
TEST_F(Room, HitsNextToKnownWallsAreCheckedForContactOnly) {
  const he::MapView marked(map.map(), nullptr, he::MapViewConfig(), 1.0, {{5.25, 3.0}});
  const he::Pose2 pose{4.5, 3.0, 0.0};
  const he::LaserScan scan = speck(pose, 0.65);  // the hit at (5.15, 3.0): beside the mark
  ASSERT_FALSE(he::inTheOpen(&marked, {5.15, 3.0}));
  he::SafetyGovernor g(config);
  g.takeHits(scan, &marked);
  EXPECT_TRUE(g.hitsInTheWay(pose, 1.0, 0.0).empty());  // not in the open
  EXPECT_FALSE(g.contactInTheWay(pose, 1.0, 0.0));       // 0.4 m ahead: the disc stops 0.25 m short
  EXPECT_TRUE(g.contactInTheWay({4.8, 3.0, 0.0}, 1.0, 0.0));   // 0.35 m: the disc would reach it
  EXPECT_FALSE(g.contactInTheWay({4.8, 3.0, 0.0}, -0.5, 0.0)); // backing away: never
  config.contact_check = false;
  he::SafetyGovernor off(config);
  off.takeHits(scan, &marked);
  EXPECT_FALSE(off.contactInTheWay({4.8, 3.0, 0.0}, 1.0, 0.0));
}

// A hit lies on a wall cell's face: the contact check keeps contact_margin_m (1 cm) from it, so
// the disc does not come to touch it (with no margin an arc that ends 5 mm short passed).
TEST_F(Room, TheContactCheckKeepsItsMargin) {
  const he::MapView marked(map.map(), nullptr, he::MapViewConfig(), 1.0, {{5.25, 3.0}});
  const he::Pose2 pose{4.8, 3.0, 0.0};
  const he::LaserScan scan = speck(pose, 0.35);  // the hit at (5.15, 3.0)
  const double v_mps = (5.15 - 0.205 - 4.8) / config.lookahead_s;  // the arc ends 0.205 m from it
  he::SafetyGovernor with_margin(config);
  with_margin.takeHits(scan, &marked);
  EXPECT_TRUE(with_margin.contactInTheWay(pose, v_mps, 0.0));
  config.contact_margin_m = 0.0;
  he::SafetyGovernor none(config);
  none.takeHits(scan, &marked);
  EXPECT_FALSE(none.contactInTheWay(pose, v_mps, 0.0));
}

// A hit seen from `pose` at `hit`: one beam aimed at it.
he::LaserScan beamAt(const he::Pose2& pose, const he::Point2& hit) {
  he::LaserScan s;
  s.T_map_sensor = {pose.x_m, pose.y_m, std::atan2(hit.y_m - pose.y_m, hit.x_m - pose.x_m)};
  s.angle_increment_rad = 0.01;
  s.range_max_m = 8.0;
  s.ranges_m = {std::hypot(hit.x_m - pose.x_m, hit.y_m - pose.y_m)};
  return s;
}

// A speck ahead and to the right: the straight arc at full speed brings the disc within the
// margin; the governor steers round it with the least change of turn that is clear, to the left.
TEST_F(Room, ASpeckAheadIsSteeredRoundWithTheLeastTurn) {
  const he::Pose2 pose{4.5, 3.0, 0.0};
  const he::Point2 speck{4.9, 2.9};
  he::SafetyGovernor g(config);
  g.takeHits(beamAt(pose, speck), &view);
  ASSERT_FALSE(g.hitsInTheWay(pose, 0.5, 0.0).empty());
  const std::optional<he::VelocityCommand> d = g.deflected(pose, {0.5, 0.0}, view);
  ASSERT_TRUE(d.has_value());
  EXPECT_GT(d->v_mps, 0.0);
  EXPECT_GT(d->omega_radps, 0.0);  // away from the speck
  EXPECT_LE(d->omega_radps, 0.25 * config.max_deflection_radps + 1e-9);  // the least change that is clear
  EXPECT_TRUE(g.hitsInTheWay(pose, d->v_mps, d->omega_radps).empty());
  const he::Pose2 end = he::integrateUnicycle(pose, d->v_mps, d->omega_radps, config.lookahead_s);
  EXPECT_TRUE(view.isSafe(end.position(), config.robot_radius_m));
  config.max_deflection_radps = 0.0;  // off: never steers
  he::SafetyGovernor off(config);
  off.takeHits(beamAt(pose, speck), &view);
  EXPECT_FALSE(off.deflected(pose, {0.5, 0.0}, view).has_value());
}

// Property: from random safe poses with a random speck near by and random commands, an arc the
// governor steers onto ends with the disc in known-free space, clear of the speck, and turns by at
// most max_deflection_radps more or less than the command; some commands are steered.
TEST_F(Room, WhatItSteersOntoIsClear) {
  he::Rng rng(12);
  std::size_t steered = 0, checked = 0;
  while (checked < 500) {
    const he::Pose2 pose = safePose(rng);
    const double bearing = pose.theta_rad + uniform(rng, -1.0, 1.0), range = uniform(rng, 0.25, 0.6);
    const he::Point2 speck{pose.x_m + range * std::cos(bearing), pose.y_m + range * std::sin(bearing)};
    if (!he::inTheOpen(&view, speck)) continue;
    ++checked;
    he::SafetyGovernor g(config);
    g.takeHits(beamAt(pose, speck), &view);
    const he::VelocityCommand cmd{uniform(rng, 0.1, 0.5), uniform(rng, -1.5, 1.5)};
    const std::optional<he::VelocityCommand> d = g.deflected(pose, cmd, view);
    if (!d) continue;
    ++steered;
    EXPECT_TRUE(g.hitsInTheWay(pose, d->v_mps, d->omega_radps).empty());
    EXPECT_LE(std::abs(d->omega_radps - cmd.omega_radps), config.max_deflection_radps + 1e-9);
    EXPECT_LE(std::abs(d->omega_radps), config.max_angular_speed_radps + 1e-9);
    const he::Pose2 end = he::integrateUnicycle(pose, d->v_mps, d->omega_radps, config.lookahead_s);
    EXPECT_TRUE(view.isSafe(end.position(), config.robot_radius_m)) << pose.x_m << ", " << pose.y_m;
  }
  EXPECT_GT(steered, 50u);
}

// Two specks 0.3 m apart ahead, a slot narrower than the disc: no arc is clear, so nothing.
TEST_F(Room, NoArcThroughASlotNarrowerThanTheDisc) {
  const he::Pose2 pose{4.5, 3.0, 0.0};
  he::SafetyGovernor g(config);
  g.takeHits(beamAt(pose, {4.75, 2.85}), &view);
  g.takeHits(beamAt(pose, {4.75, 3.15}), &view);  // the two newest scans are both kept
  EXPECT_FALSE(g.deflected(pose, {0.5, 0.0}, view).has_value());
  EXPECT_FALSE(g.deflected(pose, {0.0, 1.0}, view).has_value());  // nothing to steer on the spot
}

// "Next to a blocked cell" is its 8-neighbourhood: a hit in a cell beside a speck the view holds
// (here a mark's band) is the contact check's, one cell farther it is in the open. (With the
// 4-neighbours counted as open, hits on a small thing's face were marked, and each mark closed a
// narrow passage beside it for its memory.)
TEST_F(Room, HitsBesideABlockedCellAreNotInTheOpen) {
  const he::MapView marked(map.map(), nullptr, he::MapViewConfig(), 1.0, {{5.25, 3.0}});
  const double res = marked.geometry().resolution_m;
  double x = 4.05;  // a cell centre
  while (marked.classAt({x, 3.05}) == he::CellClass::kFree) x += res;
  ASSERT_LT(x, 5.3) << "the mark's band is blocked";
  EXPECT_FALSE(he::inTheOpen(&marked, {x - res, 3.05}));        // beside it
  EXPECT_FALSE(he::inTheOpen(&marked, {x - res, 3.05 + res}));  // a diagonal neighbour at most
  EXPECT_TRUE(he::inTheOpen(&marked, {x - 2.0 * res, 3.05}));   // one cell farther
}

TEST_F(Room, HitsOnWallsTheViewKnowsAreLeftToTheView) {
  EXPECT_FALSE(he::inTheOpen(&view, {4.5, 4.95}));  // the north wall's band
  EXPECT_TRUE(he::inTheOpen(&view, {4.5, 3.0}));
  EXPECT_TRUE(he::inTheOpen(nullptr, {4.5, 4.95}));  // no view yet: every hit counts
}

}  // namespace
