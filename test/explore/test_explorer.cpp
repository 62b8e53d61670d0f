// The explorer loop's sensor handling (explorer.h): a beam that did not return is free space up
// to the sensor's range, except through a wall the view already knows; two rooms apart behind a
// wall, the second must stay unknown when dropped-out beams from the first cross the wall. The
// same measurements in another driver's representation (ROS: float32 ranges, tf quaternions,
// nanosecond stamps from another clock origin) give the same run, bit for bit. Specks smaller
// than the map's kernel are not driven into.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/explorer.h"
#include "hilbert_explorer/explore/planners.h"
#include "hilbert_explorer/mission/mission.h"
#include "hilbert_explorer/sim/simulation.h"
#include "test_support.h"
#include "hilbert_explorer/io/map_loader.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;

namespace {

constexpr double kUnknownTolP = 0.05;  // "unknown": p within this of 0.5

struct TwoRoomsBehindAWall : ::testing::Test {
  // Two 4 m rooms with a 0.2 m wall between them (x 4.4 - 4.6) and no door.
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(9.0, 6.0, {{0.5, 1.0, 4.4, 5.0}, {4.6, 1.0, 8.5, 5.0}});
  const he::Point2 behind_wall{6.5, 3.0};

  // Room A scanned for real, a planning cycle (the view knows the wall), then a scan from 0.5 m
  // further on in which every beam dropped out.
  double pBehindTheWallAfterADroppedOutScan(bool stop_at_walls, std::size_t* dropped) const {
    he::Explorer::Config c;
    c.no_return_stops_at_known_walls = stop_at_walls;
    he::Explorer ex(c, he::makePlanner("nearest-frontier", he::PlannerSettings(), c.limits));
    he::LaserScanner laser;
    const he::Pose2 a{2.5, 3.0, 0.0}, b{3.0, 3.0, 0.0};
    ex.addScan(laser.scan(*world, a, 0.0));
    ex.update(a, 0.0);
    he::LaserScan blind = laser.scan(*world, b, 0.1);
    for (std::size_t i = 0; i < blind.ranges_m.size(); ++i) {
      blind.ranges_m[i] = blind.range_max_m;
      blind.no_return[i] = 1;
    }
    EXPECT_TRUE(ex.addScan(blind));
    *dropped = ex.counters().no_return_beams_dropped;
    return ex.map().map().at(behind_wall.x_m, behind_wall.y_m).p_occupied;
  }
};

TEST_F(TwoRoomsBehindAWall, DroppedOutBeamsDoNotClearTheRoomBehindAKnownWall) {
  std::size_t dropped = 0;
  const double p = pBehindTheWallAfterADroppedOutScan(true, &dropped);
  EXPECT_NEAR(p, 0.5, kUnknownTolP) << "the room behind the wall was never seen";
  EXPECT_GT(dropped, 0u);
  // Without the rule the same beams clear a fan through the wall: the room reads free.
  std::size_t none = 0;
  const double p_free = pBehindTheWallAfterADroppedOutScan(false, &none);
  EXPECT_EQ(none, 0u);
  EXPECT_LT(p_free, he::MapViewConfig().free_max_p);
}

// What the ROS nodes hand the explorer for what the simulator measured: a sensor_msgs/LaserScan's
// float32 ranges and angles, a heading through a tf quaternion, stamps in whole nanoseconds on a
// clock that started long ago.
constexpr double kRosClockOriginS = 1.7e9;  // Unix time of late 2023: stamps carry ~0.2 us of rounding
double rosStamp(double t_s) {
  const double ns = std::round((kRosClockOriginS + t_s) * 1e9);
  return ns * 1e-9;
}
he::Pose2 throughQuaternion(const he::Pose2& p) {
  const double z = std::sin(0.5 * p.theta_rad), w = std::cos(0.5 * p.theta_rad);
  return {p.x_m, p.y_m, he::wrapAngle(std::atan2(2.0 * w * z, 1.0 - 2.0 * z * z))};
}
he::LaserScan asRosScan(const he::LaserScan& s) {
  he::LaserScan r = s;
  r.T_map_sensor = throughQuaternion(s.T_map_sensor);
  r.angle_min_rad = static_cast<float>(s.angle_min_rad);
  r.angle_increment_rad = static_cast<float>(s.angle_increment_rad);
  for (double& v : r.ranges_m) v = static_cast<float>(v);
  r.stamp_s = rosStamp(s.stamp_s);
  return r;
}

// Two explorers on one simulated robot: one fed the simulator's doubles from time 0 (as Mission
// does), the other the same measurements as ROS carries them. Every command must be the same bits;
// without the explorer's input grids the first turn already differs in the last digits, and a
// mission's tail amplifies that into another path (docs/benchmarks.md, "ROS package").
TEST(Explorer, TheSameMeasurementsAsRosCarriesThemGiveTheSameCommandsBitForBit) {
  const auto world = paintWorld(12.0, 8.0, {{0.5, 0.5, 5.8, 7.5}, {6.2, 0.5, 11.5, 7.5}, {5.7, 3.5, 6.3, 4.5}});
  he::MissionConfig mc;
  mc.sim.scanner.range_noise_stddev_m = 0.03;  // ranges with every digit used
  mc.sim.scanner.seed = 7;
  mc.planners.mcts.mcts.max_iterations = 300;
  mc = he::fitExplorerToRobot(mc);
  const auto explorer = [&] {
    return he::Explorer(mc.explorer, he::makePlanner("pareto-mcts", mc.planners, mc.explorer.limits));
  };
  he::Explorer sim_driven = explorer(), ros_driven = explorer();
  he::Simulation sim(world, he::Pose2{2.0, 4.0, 0.3}, mc.sim);
  const auto deliver = [&](const he::LaserScan& scan) {
    EXPECT_EQ(sim_driven.addScan(scan), ros_driven.addScan(asRosScan(scan)));
  };
  deliver(sim.scan());
  std::size_t moving = 0;
  for (int step = 0; step < 600 && !sim_driven.finished(); ++step) {  // both rooms, through the doorway: about 10 s
    const he::VelocityCommand a = sim_driven.update(sim.pose(), sim.timeS());
    const he::VelocityCommand b = ros_driven.update(throughQuaternion(sim.pose()), rosStamp(sim.timeS()));
    ASSERT_EQ(a.v_mps, b.v_mps) << "step " << step;
    ASSERT_EQ(a.omega_radps, b.omega_radps) << "step " << step;
    moving += a.v_mps != 0.0 ? 1 : 0;
    const he::Simulation::StepResult r = sim.step(a);
    if (r.scan) deliver(*r.scan);
  }
  EXPECT_GT(moving, 100u);  // the robot drove: the commands compared were not all zero
  EXPECT_TRUE(sim_driven.finished() && ros_driven.finished());
  EXPECT_EQ(sim_driven.stopReason(), ros_driven.stopReason());
  EXPECT_EQ(sim_driven.cycles().size(), ros_driven.cycles().size());
  EXPECT_EQ(sim_driven.counters().scans_integrated, ros_driven.counters().scans_integrated);
  const he::Point2 probe{8.0, 4.0};  // in the second room: seen, and the same bits
  EXPECT_LT(sim_driven.map().map().at(probe.x_m, probe.y_m).p_occupied, he::MapViewConfig().free_max_p);
  EXPECT_EQ(sim_driven.map().map().at(probe.x_m, probe.y_m).p_occupied, ros_driven.map().map().at(probe.x_m, probe.y_m).p_occupied);
}

// Single-cell specks (0.1 m: a chair leg; willow's floor plan has many) are smaller than the
// map's kernel: the BHM smooths them away and the view holds their cells free. On willow from
// (20, 30) with seed 4 the robot drove into one at 53 s before the raw-hit check (8df5770); with
// the frontiers needing beams its path no longer meets one within 150 s for seeds 4-7, even with
// the look-ahead off, so this is a guard (no contact, every collision logged on the path) and the
// check itself is tested on its own (test_safety_governor.cpp: a raw hit ahead slows or stops).
// willow-full.pgm at the MANIFEST's 0.1 m/px.
std::shared_ptr<const he::GroundTruthGrid> willow(const std::string& path) {
  he::MapImageOptions image;
  image.resolution_m = 0.1;
  return std::make_shared<const he::GroundTruthGrid>(he::loadMap(path, image));
}
const std::string kWillowPath = std::string(HE_SHARED_DATA_DIR) + "/maps/other/willow-full.pgm";

TEST(Explorer, SpecksTheMapSmoothsAwayAreNotDrivenInto) {
  HE_SKIP_UNLESS_SHARED_DATA(kWillowPath);
  const auto world = willow(kWillowPath);
  he::MissionConfig c;
  c.seed = 4;
  c.start = he::Pose2{20.0, 30.0, 0.0};
  c.max_time_s = 60.0;
  c.planners.mcts.max_plan_s = 0.0;  // no wall-clock cap: the same plans on a loaded machine
  const he::MissionResult r = he::Mission(world, c).run();
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_EQ(r.blocked_steps, 0u);
  EXPECT_GT(r.path_m, 20.0) << "it explored";
  // Each collision is logged where and when it began: on the robot's path, within the mission.
  ASSERT_EQ(r.collision_events.size(), r.collisions);
  for (const auto& e : r.collision_events) {
    double nearest_m = 1e9;
    for (const auto& t : r.trajectory) nearest_m = std::min(nearest_m, std::hypot(t.pose.x_m - e.pose.x_m, t.pose.y_m - e.pose.y_m));
    EXPECT_LT(nearest_m, 0.5);  // trajectory samples are 0.25 s apart, at most 0.5 m/s
  }
}

// Willow's start hall with laser noise, nearest frontier, the first 240 s: with seed 3 the robot
// drove into a gap between the hall's furniture that the noisy map then closed behind it, and
// stopped "no_frontiers" at 9.8 % after 174 s (the way it came is passable now, driven_space.h);
// with seed 1 it spent its three back-outs of the clutter north of the hall in 0.15 s, each cut
// short by a safety stop, and stopped "stuck" after 166 s (a back-out now runs to its end). Both
// must still be exploring at 240 s, without a collision. Under the sanitizers seed 3 only.
class WillowWithNoise : public ::testing::TestWithParam<int> {};

// A mission on willow from the start hall (20, 30) with 0.03 m range noise and 5 % dropout, the
// plans' wall-clock cap off (the same tree on any machine), for `max_time_s`.
he::MissionResult willowWithNoise(const std::shared_ptr<const he::GroundTruthGrid>& world, const std::string& planner,
                                  int seed, double max_time_s) {
  he::MissionConfig c;
  c.planner = planner;
  c.planners.mcts.max_plan_s = 0.0;
  c.seed = static_cast<std::uint64_t>(seed);
  c.start = he::Pose2{20.0, 30.0, 0.0};
  c.max_time_s = max_time_s;
  c.sim.scanner.range_noise_stddev_m = 0.03;
  c.sim.scanner.dropout_probability = 0.05;
  return he::Mission(world, c).run();
}

TEST_P(WillowWithNoise, TheStartHallDoesNotTrapTheRobot) {
#ifdef HE_UNDER_SANITIZER
  if (GetParam() != 3) GTEST_SKIP() << "seed 3 only under the sanitizers";
#endif
  HE_SKIP_UNLESS_SHARED_DATA(kWillowPath);
  constexpr double kLeastPathM = 80.0;  // the trapped runs stopped after 65.0 and 68.5 m
  const he::MissionResult r = willowWithNoise(willow(kWillowPath), "nearest-frontier", GetParam(), 240.0);
  EXPECT_EQ(r.stop_reason, "max_time") << "coverage " << r.final_coverage << ", path " << r.path_m << " m";
  EXPECT_GT(r.path_m, kLeastPathM);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_EQ(r.blocked_steps, 0u);
}

INSTANTIATE_TEST_SUITE_P(Seeds, WillowWithNoise, ::testing::Values(1, 3));

// Pareto-MCTS, the same start and noise: the way out of the start hall is a 0.8 m gap between two
// specks the map holds. Stopped there by the specks' noisy hits, it marked them, the marks closed
// the gap, and it gave the goals beyond up one by one: "no_frontiers" at 10.6 % (seed 3 at
// b23a15d, seed 1 with the hits beside a speck's cell counted as open). Out of the hall, the
// first 400 s see more than that.
class ParetoWillowWithNoise : public ::testing::TestWithParam<int> {};

TEST_P(ParetoWillowWithNoise, LeavesTheStartHall) {
#ifdef HE_UNDER_SANITIZER
  if (GetParam() != 3) GTEST_SKIP() << "seed 3 only under the sanitizers";
#endif
  HE_SKIP_UNLESS_SHARED_DATA(kWillowPath);
  constexpr double kTrappedCoverage = 0.106;  // what the trapped runs ended at
  constexpr double kLeastCoverage = 0.13;
  static_assert(kLeastCoverage > kTrappedCoverage);
  const he::MissionResult r = willowWithNoise(willow(kWillowPath), "pareto-mcts", GetParam(), 400.0);
  EXPECT_EQ(r.stop_reason, "max_time") << "coverage " << r.final_coverage;
  EXPECT_GT(r.final_coverage, kLeastCoverage);
  EXPECT_EQ(r.collisions, 0u);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ParetoWillowWithNoise, ::testing::Values(1, 3));

}  // namespace

// A robot that does not move although it is told to (a bumper, a wheel against something no
// sensor saw) stops within the stall timeout, marks the point just beyond its disc ahead, and
// plans again; one that moves as told is never taken for stalled. The same scans and commands in
// both, from a corridor whose frontier lies beyond the laser's range.
TEST(Explorer, ARobotThatDoesNotMoveAsToldStopsAndMarksWhatIsAhead) {
  const auto world = paintWorld(30.0, 6.0, {{0.5, 1.0, 29.5, 5.0}});
  const auto run = [&](bool frozen, he::Pose2* last_pose) {
    he::MissionConfig mc = he::fitExplorerToRobot(he::MissionConfig());
    he::Explorer ex(mc.explorer, he::makePlanner("nearest-frontier", mc.planners, mc.explorer.limits));
    he::Simulation sim(world, he::Pose2{2.0, 3.0, 0.0}, mc.sim);
    he::LaserScanner laser(mc.sim.scanner);
    ex.addScan(sim.scan());
    he::Pose2 pose = sim.pose();
    double first_stall_s = -1.0, told_s = -1.0;
    for (int step = 0; step < 60 && !ex.finished(); ++step) {  // 3 s at the simulator's 0.05 s
      const double t = step * mc.sim.dt_s;
      const std::size_t before = ex.counters().stalls;
      const he::VelocityCommand cmd = ex.update(pose, t);
      if (told_s < 0.0 && std::abs(cmd.v_mps) >= mc.explorer.stall_min_speed_mps) told_s = t;
      if (ex.counters().stalls > before && first_stall_s < 0.0) {
        first_stall_s = t;
        EXPECT_EQ(cmd.v_mps, 0.0) << "a stall stops the robot";
      }
      if (!frozen) pose = he::integrateUnicycle(pose, cmd.v_mps, cmd.omega_radps, mc.sim.dt_s);
      if (step % 2 == 1) ex.addScan(laser.scan(*world, pose, t));
    }
    *last_pose = pose;
    EXPECT_GE(told_s, 0.0) << "the robot was told to drive";
    if (frozen) {
      EXPECT_GE(ex.counters().stalls, 1u);
      EXPECT_GE(first_stall_s - told_s, mc.explorer.stall_timeout_s - 1e-9);
      EXPECT_LE(first_stall_s - told_s, mc.explorer.stall_timeout_s + 2.0 * mc.sim.dt_s);
      bool marked = false;  // a mark just beyond the disc, in front of the robot (it faced +x)
      for (const he::Point2& m : ex.obstacleMarks()) marked = marked || (m.x_m > 2.1 && m.x_m < 2.45 && std::abs(m.y_m - 3.0) < 0.2);
      EXPECT_TRUE(marked);
    }
    return ex.counters().stalls;
  };
  he::Pose2 frozen_pose, moving_pose;
  EXPECT_GE(run(true, &frozen_pose), 1u);
  EXPECT_EQ(run(false, &moving_pose), 0u);
  EXPECT_GT(moving_pose.x_m, 2.5);  // it drove towards the frontier
}
