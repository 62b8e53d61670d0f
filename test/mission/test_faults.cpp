// Fault injection between the simulator and the explorer (mission/faults.h): the injector does
// exactly what its settings say (unit tests on scans and poses), and under every fault a whole
// mission on the project's rooms map keeps going, never collides, reaches its coverage target and
// reports counts that match what was injected.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mapping/training_data.h"
#include "hilbert_explorer/mission/faults.h"
#include "hilbert_explorer/mission/mission.h"
#include "test_support.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kScanPeriodS = 0.1;      // the simulator's 10 Hz
constexpr double kTimeTolS = 1e-9;
#ifdef HE_UNDER_SANITIZER
constexpr double kCoverageGoal = 0.8;     // lighter under the sanitizers (about 10x slower)
constexpr int kIterations = 100;
#else
constexpr double kCoverageGoal = 0.9;
constexpr int kIterations = 300;
#endif
constexpr double kMaxTimeS = 400.0;
constexpr double kLearnObstacleS = 5.0;  // simulated time after which an appeared obstacle must be in the map

std::shared_ptr<const he::GroundTruthGrid> rooms() {
  static const auto world =
      std::make_shared<const he::GroundTruthGrid>(he::loadMapYaml(std::string(HE_PROJECT_DATA_DIR) + "/maps/rooms.yaml"));
  return world;
}

// The obstacle missions always run the Release settings: where obstacles appear depends on the
// plans, and the counts below were measured with these (a few seconds under the sanitizers).
constexpr double kObstacleCoverageGoal = 0.9;
constexpr int kObstacleIterations = 300;

he::MissionConfig missionConfig(const std::string& planner = "pareto-mcts", std::uint64_t seed = 1) {
  he::MissionConfig c;
  c.planner = planner;
  c.seed = seed;
  c.coverage_target = kCoverageGoal;
  c.max_time_s = kMaxTimeS;
  c.planners.mcts.mcts.max_iterations = kIterations;
  return c;
}

// What every faulty mission must do: keep going to its target, never touch a wall.
void expectExplored(const he::MissionResult& r, const std::string& what, double goal = kCoverageGoal) {
  EXPECT_EQ(r.collisions, 0u) << what;
  EXPECT_GE(r.final_coverage, goal) << what << ": stopped by " << r.stop_reason;
  EXPECT_EQ(r.stop_reason, "coverage_target") << what;
}

// A scan of `n` beams over the circle with ranges 1, 2, ..., stamped `t`.
he::LaserScan ramp(std::size_t n, double t) {
  he::LaserScan s;
  s.angle_min_rad = -he::kPi;
  s.angle_increment_rad = 2.0 * he::kPi / static_cast<double>(n);
  s.range_max_m = 8.0;
  s.stamp_s = t;
  for (std::size_t i = 0; i < n; ++i) {
    s.ranges_m.push_back(1.0 + 0.01 * static_cast<double>(i));
    s.no_return.push_back(0);
  }
  return s;
}

// ---- the injector, scan by scan -------------------------------------------------------------------

TEST(FaultConfig, NoFaultsByDefaultAndBadValuesAreNamed) {
  he::FaultConfig f;
  EXPECT_FALSE(f.any());
  EXPECT_NO_THROW(f.validate());
  const struct {
    void (*set)(he::FaultConfig&);
    const char* field;
  } cases[] = {
      {[](he::FaultConfig& c) { c.nan_fraction = 1.5; }, "FaultConfig::nan_fraction"},
      {[](he::FaultConfig& c) { c.beam_count_change_every = -1; }, "FaultConfig::beam_count_change_every"},
      {[](he::FaultConfig& c) { c.late_fraction = -0.1; }, "FaultConfig::late_fraction"},
      {[](he::FaultConfig& c) { c.pose_jitter_m = std::nan(""); }, "FaultConfig::pose_jitter_m"},
      {[](he::FaultConfig& c) { c.pose_jitter_rad = -1.0; }, "FaultConfig::pose_jitter_rad"},
      {[](he::FaultConfig& c) { c.obstacle_size_m = 0.0; }, "FaultConfig::obstacle_size_m"},
      {[](he::FaultConfig& c) { c.obstacle_every_s = 0.0; }, "FaultConfig::obstacle_every_s"},
  };
  for (const auto& c : cases) {
    he::FaultConfig bad;
    c.set(bad);
    EXPECT_NE(he::test::errorOf([&] { bad.validate(); }).find(c.field), std::string::npos) << c.field;
    he::MissionConfig m;
    m.faults = bad;
    EXPECT_THROW(m.validate(), std::invalid_argument) << c.field;  // part of the mission's config
  }
}

TEST(FaultInjector, WithoutFaultsHandsOnEveryScanUnchanged) {
  he::FaultInjector inj(he::FaultConfig(), 1, {});
  for (int k = 0; k < 20; ++k) {
    const he::LaserScan s = ramp(36, k * kScanPeriodS);
    const auto out = inj.deliver(s);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].ranges_m, s.ranges_m);
    EXPECT_EQ(out[0].stamp_s, s.stamp_s);
    const he::Pose2 p{1.0, 2.0, 0.5};
    const he::Pose2 told = inj.reportedPose(p, k * kScanPeriodS);
    EXPECT_EQ(told.x_m, p.x_m);
    EXPECT_EQ(told.theta_rad, p.theta_rad);
  }
  EXPECT_EQ(inj.counts().scans_taken, 20u);
  EXPECT_EQ(inj.counts().scans_delivered, 20u);
}

TEST(FaultInjector, InvalidRangesAreNanOrInfAtTheGivenRateAndTheMapDropsExactlyThose) {
  he::FaultConfig f;
  f.nan_fraction = 0.3;
  he::FaultInjector inj(f, 7, {});
  constexpr std::size_t kBeams = 360, kScans = 50;
  std::size_t nan = 0, inf = 0, dropped = 0;
  const he::ScanToTrainingData to_points;
  for (std::size_t k = 0; k < kScans; ++k) {
    const auto out = inj.deliver(ramp(kBeams, static_cast<double>(k)));
    ASSERT_EQ(out.size(), 1u);
    for (const double r : out[0].ranges_m) {
      nan += std::isnan(r) ? 1 : 0;
      inf += std::isinf(r) ? 1 : 0;
    }
    dropped += to_points(out[0]).dropped_invalid;
  }
  EXPECT_EQ(nan, inj.counts().beams_nan);
  EXPECT_EQ(inf, inj.counts().beams_inf);
  EXPECT_EQ(dropped, nan + inf);  // the mapping layer drops every one, and nothing else
  // Binomial: 18,000 beams at 0.3, standard deviation 0.0034 of the fraction.
  constexpr double kRateTol = 0.015;
  EXPECT_NEAR(static_cast<double>(nan + inf) / (kBeams * kScans), f.nan_fraction, kRateTol);
  EXPECT_NEAR(static_cast<double>(nan) / static_cast<double>(nan + inf), 0.5, 0.05);
}

TEST(FaultInjector, EveryNthScanHasHalfTheBeamsWithTwiceTheIncrement) {
  he::FaultConfig f;
  f.beam_count_change_every = 3;
  he::FaultInjector inj(f, 1, {});
  for (int k = 1; k <= 9; ++k) {
    const he::LaserScan s = ramp(361, k);  // odd: ceil(361 / 2) = 181 beams kept
    const he::LaserScan out = inj.deliver(s).at(0);
    if (k % 3 != 0) {
      EXPECT_EQ(out.ranges_m.size(), 361u);
      continue;
    }
    ASSERT_EQ(out.ranges_m.size(), 181u);
    ASSERT_EQ(out.no_return.size(), 181u);
    EXPECT_DOUBLE_EQ(out.angle_increment_rad, 2.0 * s.angle_increment_rad);
    EXPECT_EQ(out.angle_min_rad, s.angle_min_rad);
    for (std::size_t i = 0; i < out.ranges_m.size(); ++i) EXPECT_EQ(out.ranges_m[i], s.ranges_m[2 * i]) << i;
  }
  EXPECT_EQ(inj.counts().scans_other_beam_count, 3u);
}

TEST(FaultInjector, ALateScanArrivesRightAfterTheNextOneWithItsOwnStampAndPose) {
  he::FaultConfig f;
  f.late_fraction = 0.4;
  he::FaultInjector inj(f, 3, {});
  std::vector<double> stamps;
  for (int k = 0; k < 200; ++k) {
    he::LaserScan s = ramp(8, k * kScanPeriodS);
    s.T_map_sensor = {static_cast<double>(k), 0.0, 0.0};  // the pose of its own time
    for (const he::LaserScan& d : inj.deliver(s)) {
      EXPECT_EQ(d.T_map_sensor.x_m, std::round(d.stamp_s / kScanPeriodS));
      stamps.push_back(d.stamp_s);
    }
  }
  inj.finish();
  std::size_t out_of_order = 0;
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    if (stamps[i] < stamps[i - 1]) {
      ++out_of_order;
      EXPECT_NEAR(stamps[i - 1] - stamps[i], kScanPeriodS, kTimeTolS) << "exactly one scan late";
    }
  }
  const he::FaultCounts& c = inj.counts();
  EXPECT_EQ(out_of_order, c.scans_late);
  EXPECT_EQ(c.scans_delivered + c.scans_undelivered, 200u);
  EXPECT_EQ(stamps.size(), c.scans_delivered);
  // p / (1 + p) of the scans when a held scan's successor is never held: 0.29 at 0.4.
  EXPECT_NEAR(static_cast<double>(c.scans_late) / 200.0, 0.4 / 1.4, 0.08);
}

TEST(FaultInjector, PoseJitterHasTheGivenSpreadOneErrorPerTimeAndMovesTheSensorWithTheBase) {
  he::FaultConfig f;
  f.pose_jitter_m = 0.05;
  f.pose_jitter_rad = 0.02;
  const he::Pose2 T_base_sensor{0.1, 0.0, 0.0};
  he::FaultInjector inj(f, 5, T_base_sensor);
  constexpr int kN = 20000;
  double sx = 0.0, sxx = 0.0, stt = 0.0;
  const he::Pose2 truth{3.0, 4.0, 1.0};
  for (int k = 0; k < kN; ++k) {
    const double t = 0.05 * k;
    const he::Pose2 a = inj.reportedPose(truth, t);
    const he::Pose2 b = inj.reportedPose(truth, t);  // the same time: the same error
    ASSERT_EQ(a.x_m, b.x_m);
    sx += a.x_m - truth.x_m;
    sxx += (a.x_m - truth.x_m) * (a.x_m - truth.x_m);
    stt += he::wrapAngle(a.theta_rad - truth.theta_rad) * he::wrapAngle(a.theta_rad - truth.theta_rad);
    if (k % 100 == 0) {
      // A scan of this time: its sensor pose is the told base pose composed with the mounting.
      he::LaserScan s = ramp(4, t);
      s.T_map_sensor = truth * T_base_sensor;
      const he::Pose2 sensor = inj.deliver(s).at(0).T_map_sensor;
      const he::Pose2 expect = a * T_base_sensor;
      EXPECT_NEAR(sensor.x_m, expect.x_m, 1e-12);
      EXPECT_NEAR(sensor.y_m, expect.y_m, 1e-12);
      EXPECT_NEAR(sensor.theta_rad, expect.theta_rad, 1e-12);
    }
  }
  constexpr double kSpreadTol = 0.03;  // relative, 20,000 samples
  EXPECT_NEAR(sx / kN, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sxx / kN), f.pose_jitter_m, kSpreadTol * f.pose_jitter_m);
  EXPECT_NEAR(std::sqrt(stt / kN), f.pose_jitter_rad, kSpreadTol * f.pose_jitter_rad);
  EXPECT_NEAR(inj.counts().pose_error_rms_m, std::sqrt(2.0) * f.pose_jitter_m, kSpreadTol * f.pose_jitter_m);
}

TEST(FaultInjector, CorrelatedJitterDriftsSlowlyWithTheSameSpread) {
  he::FaultConfig f;
  f.pose_jitter_m = 0.05;
  f.pose_jitter_correlation_s = 2.0;
  he::FaultInjector inj(f, 5, {});
  constexpr double kDt = 0.05;
  constexpr int kN = 200000;
  double sxx = 0.0, step2 = 0.0, prev = 0.0;
  for (int k = 0; k < kN; ++k) {
    const double e = inj.reportedPose({}, kDt * k).x_m;
    sxx += e * e;
    if (k > 0) step2 += (e - prev) * (e - prev);
    prev = e;
  }
  EXPECT_NEAR(std::sqrt(sxx / kN), f.pose_jitter_m, 0.1 * f.pose_jitter_m);
  // Step to step: 2 (1 - rho) sigma^2 with rho = exp(-dt / tau): 0.0079 m, against 0.071 m white.
  const double rho = std::exp(-kDt / f.pose_jitter_correlation_s);
  EXPECT_NEAR(std::sqrt(step2 / (kN - 1)), std::sqrt(2.0 * (1.0 - rho)) * f.pose_jitter_m, 0.1 * f.pose_jitter_m);
}

TEST(FaultInjector, TheSameSeedGivesTheSameFaultsAndEachFaultHasItsOwnStream) {
  he::FaultConfig f;
  f.nan_fraction = 0.2;
  f.late_fraction = 0.3;
  he::FaultConfig only_nan;
  only_nan.nan_fraction = 0.2;
  he::FaultInjector a(f, 11, {}), b(f, 11, {}), c(only_nan, 11, {});
  for (int k = 0; k < 50; ++k) {
    const auto da = a.deliver(ramp(100, k)), db = b.deliver(ramp(100, k)), dc = c.deliver(ramp(100, k));
    ASSERT_EQ(da.size(), db.size());
    for (std::size_t i = 0; i < da.size(); ++i) {
      for (std::size_t j = 0; j < 100; ++j) ASSERT_EQ(std::isnan(da[i].ranges_m[j]), std::isnan(db[i].ranges_m[j]));
    }
  }
  // Late scans on or off: the same beams are invalid (the scans of c arrive in their own order).
  EXPECT_EQ(a.counts().beams_nan, c.counts().beams_nan);
  EXPECT_EQ(a.counts().beams_inf, c.counts().beams_inf);
}

// Free rectangles in a solid 10 m x 6 m world at 0.1 m cells.
he::GroundTruthGrid carve(const std::vector<std::array<double, 4>>& free) {
  he::GridGeometry g{0.0, 0.0, 0.1, 100, 60};
  std::vector<std::uint8_t> solid(g.numCells(), 1);
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const he::Point2 p = g.cellCentre(ix, iy);
      for (const auto& r : free) {
        if (p.x_m > r[0] && p.x_m < r[2] && p.y_m > r[1] && p.y_m < r[3]) solid[g.index(ix, iy)] = 0;
      }
    }
  }
  return he::GroundTruthGrid(g, solid);
}

TEST(ObstaclePlacement, OnThePathAheadOfTheRobotOnFreeGround) {
  constexpr double kRobotM = 0.2, kSizeM = 0.4, kGapM = 0.25, kWayM = 0.3;
  const he::GroundTruthGrid room = carve({{0.1, 0.1, 9.9, 5.9}});
  const std::vector<he::Point2> path{{1.0, 3.0}, {5.0, 3.0}, {5.0, 5.5}};
  const auto spot = he::placeObstacleOnPath(path, {2.0, 3.05}, kRobotM, room, 1.5, kSizeM, kGapM, kWayM);
  ASSERT_TRUE(spot.has_value());
  EXPECT_NEAR(spot->x_m, 3.5, 1e-9);
  EXPECT_NEAR(spot->y_m, 3.0, 1e-9);
  // Around the corner: arc length, not straight-line distance.
  const auto corner = he::placeObstacleOnPath(path, {4.5, 3.0}, kRobotM, room, 1.5, kSizeM, kGapM, kWayM);
  ASSERT_TRUE(corner.has_value());
  EXPECT_NEAR(corner->x_m, 5.0, 1e-9);
  EXPECT_NEAR(corner->y_m, 4.0, 1e-9);
  // The path ends too soon; too close to the robot; into the wall; no path.
  EXPECT_FALSE(he::placeObstacleOnPath(path, {4.5, 3.0}, kRobotM, room, 3.0, kSizeM, kGapM, kWayM).has_value());
  EXPECT_FALSE(he::placeObstacleOnPath(path, {2.0, 3.0}, kRobotM, room, 0.5, kSizeM, kGapM, kWayM).has_value());
  // Into the wall: the square [9.6, 10.0] holds the wall column at x = 9.95; [9.2, 9.6] is free.
  EXPECT_FALSE(he::placeObstacleOnPath({{1.0, 3.0}, {10.5, 3.0}}, {1.0, 3.0}, kRobotM, room, 8.8, kSizeM, kGapM, 0.0));
  EXPECT_TRUE(he::placeObstacleOnPath({{1.0, 3.0}, {10.5, 3.0}}, {1.0, 3.0}, kRobotM, room, 8.4, kSizeM, kGapM, 0.0));
  EXPECT_FALSE(he::placeObstacleOnPath({{1.0, 3.0}}, {1.0, 3.0}, kRobotM, room, 1.0, kSizeM, kGapM, kWayM).has_value());
}

TEST(ObstaclePlacement, LeavesAWayRoundUnlessItMayBlock) {
  constexpr double kRobotM = 0.2, kSizeM = 0.4, kGapM = 0.25, kWayM = 0.3;
  // Two rooms joined by a 1 m corridor: a 0.4 m square in it leaves 0.3 m each side, too little
  // for a 0.6 m disc.
  const he::GroundTruthGrid two_rooms = carve({{0.1, 0.1, 3.0, 5.9}, {2.9, 2.5, 7.1, 3.5}, {7.0, 0.1, 9.9, 5.9}});
  const std::vector<he::Point2> path{{1.0, 3.0}, {9.0, 3.0}};
  EXPECT_FALSE(he::placeObstacleOnPath(path, {1.0, 3.0}, kRobotM, two_rooms, 4.0, kSizeM, kGapM, kWayM).has_value());
  const auto blocking = he::placeObstacleOnPath(path, {1.0, 3.0}, kRobotM, two_rooms, 4.0, kSizeM, kGapM, 0.0);
  ASSERT_TRUE(blocking.has_value());
  EXPECT_NEAR(blocking->x_m, 5.0, 1e-9);
  // In a room the way round is there.
  EXPECT_TRUE(he::placeObstacleOnPath(path, {1.0, 3.0}, kRobotM, two_rooms, 7.0, kSizeM, kGapM, kWayM).has_value());
}

// ---- whole missions on the rooms map, one fault each -----------------------------------------------

TEST(FaultyMission, WithoutFaultsNothingIsInjectedAndTheExplorerSeesEveryScan) {
  const he::MissionResult r = he::Mission(rooms(), missionConfig()).run();
  expectExplored(r, "no faults");
  EXPECT_EQ(r.faults.scans_taken, r.faults.scans_delivered);
  EXPECT_EQ(r.scan_health.scans, r.faults.scans_delivered);
  EXPECT_EQ(r.scan_health.beams_invalid + r.scan_health.scans_other_beam_count + r.scan_health.scans_out_of_order, 0u);
  EXPECT_EQ(r.faults.pose_error_max_m, 0.0);
  EXPECT_TRUE(r.faults.obstacles.empty());
}

TEST(FaultyMission, HalfTheBeamsDroppedOut) {
  he::MissionConfig c = missionConfig();
  c.sim.scanner.dropout_probability = 0.5;
  const he::MissionResult r = he::Mission(rooms(), c).run();
  expectExplored(r, "dropout 0.5");
  const double beams = static_cast<double>(r.scan_health.beams);
  EXPECT_NEAR(static_cast<double>(r.faults.beams_dropped_out) / beams, 0.5, 0.01);
  EXPECT_GE(r.scan_health.beams_no_return, r.faults.beams_dropped_out);  // dropped beams read as no-returns
}

TEST(FaultyMission, RangeNoise) {
  he::MissionConfig c = missionConfig();
  c.sim.scanner.range_noise_stddev_m = 0.05;
  expectExplored(he::Mission(rooms(), c).run(), "noise 0.05 m");
}

TEST(FaultyMission, NanAndInfRanges) {
  for (const char* planner : {"pareto-mcts", "nearest-frontier"}) {
    he::MissionConfig c = missionConfig(planner);
    c.faults.nan_fraction = 0.25;
    const he::MissionResult r = he::Mission(rooms(), c).run();
    expectExplored(r, std::string("NaN/inf 0.25, ") + planner);
    EXPECT_GT(r.faults.beams_nan, 0u);
    EXPECT_GT(r.faults.beams_inf, 0u);
    EXPECT_EQ(r.scan_health.beams_invalid, r.faults.beams_nan + r.faults.beams_inf) << planner;
    EXPECT_NEAR(static_cast<double>(r.scan_health.beams_invalid) / static_cast<double>(r.scan_health.beams), 0.25, 0.01);
  }
}

TEST(FaultyMission, ScansWithAnotherBeamCount) {
  for (const char* planner : {"pareto-mcts", "nearest-frontier"}) {
    he::MissionConfig c = missionConfig(planner);
    c.faults.beam_count_change_every = 3;
    const he::MissionResult r = he::Mission(rooms(), c).run();
    expectExplored(r, std::string("beam count, ") + planner);
    EXPECT_EQ(r.faults.scans_other_beam_count, r.faults.scans_taken / 3);
    EXPECT_EQ(r.scan_health.scans_other_beam_count, r.faults.scans_other_beam_count) << planner;
  }
}

TEST(FaultyMission, LateScansOutOfOrder) {
  he::MissionConfig c = missionConfig();
  c.faults.late_fraction = 0.3;
  const he::MissionResult r = he::Mission(rooms(), c).run();
  expectExplored(r, "late 0.3");
  EXPECT_GT(r.faults.scans_late, r.faults.scans_taken / 10);
  EXPECT_EQ(r.scan_health.scans_out_of_order, r.faults.scans_late);
  EXPECT_NEAR(r.scan_health.max_lateness_s, kScanPeriodS, kTimeTolS);
  EXPECT_EQ(r.scan_health.scans + r.faults.scans_undelivered, r.faults.scans_taken);
}

TEST(FaultyMission, PoseJitterWithinTheClearanceMargin) {
  // 0.02 m per axis (0.028 m RMS, 0.1 m is 3.5 sigma of one axis) and 0.01 rad: within the
  // 0.1 m clearance margin, so the planner's slack absorbs it.
  for (const double tau : {0.0, 2.0}) {
    he::MissionConfig c = missionConfig();
    c.faults.pose_jitter_m = 0.02;
    c.faults.pose_jitter_rad = 0.01;
    c.faults.pose_jitter_correlation_s = tau;
    const he::MissionResult r = he::Mission(rooms(), c).run();
    expectExplored(r, "pose jitter, correlation " + std::to_string(tau));
    EXPECT_NEAR(r.faults.pose_error_rms_m, std::sqrt(2.0) * c.faults.pose_jitter_m, 0.3 * c.faults.pose_jitter_m);
  }
}

TEST(FaultyMission, DriftingPoseErrorDoesNotTrapTheNearestFrontierPlanner) {
  // Drifting jitter (time constant 2 s) smears walls by a few centimetres. With seed 1 the
  // nearest-frontier planner used to end in a room at 68 % ("no_frontiers" after its 10 recovery
  // moves) unless it made approach moves: the last frontier lay at the narrow end of a wedge of
  // free space seen through a gap. Since frontiers need beams (map_view.h) no seed of 1-16 traps
  // it even without approach moves (the approach move itself: test_recovery.cpp); asserted: seeds
  // 1, 5 and 9 explore with no collision, with and without approach moves.
  const auto mission = [](std::uint64_t seed, bool approach) {
    he::MissionConfig c = missionConfig("nearest-frontier", seed);
    c.faults.pose_jitter_m = 0.02;
    c.faults.pose_jitter_rad = 0.01;
    c.faults.pose_jitter_correlation_s = 2.0;
    if (!approach) c.explorer.approach_min_gain_m = 1e9;
    return he::Mission(rooms(), c).run();
  };
  for (const std::uint64_t seed : {1, 5, 9}) {
    const he::MissionResult with = mission(seed, true);
    expectExplored(with, "drifting pose jitter, nearest frontier, seed " + std::to_string(seed));
    EXPECT_LE(with.approaches, with.recoveries);
    const he::MissionResult without = mission(seed, false);
    EXPECT_EQ(without.approaches, 0u);
    expectExplored(without, "drifting pose jitter, nearest frontier, no approach moves, seed " + std::to_string(seed));
  }
}

TEST(FaultyMission, UnmappedObstaclesOnThePathAreSeenAndAvoided) {
  // The rooms map is small and its corridors narrow: a 0.3 m square, 0.8 m ahead, is placed only
  // where it leaves a way round, so how many of the three appear in a 20 - 30 s mission depends on
  // the plans (one to three so far): at least one must, and every one that does must be seen,
  // avoided and learned. (At 0.7 m ahead one lands in a doorway of the lower right room, which
  // the view then shows too narrow to pass, and Pareto-MCTS stops at 89.5 % with "no_frontiers".)
  const struct {
    const char* planner;
    double ahead_m;
    std::size_t min_obstacles;
  } cases[] = {{"pareto-mcts", 0.8, 1}, {"nearest-frontier", 0.8, 1}};
  for (const auto& k : cases) {
    const char* planner = k.planner;
    he::MissionConfig c = missionConfig(planner);
    // To the explorer's own end, not the other missions' goal: an obstacle that appears late
    // then still has time to be seen before the run ends (kLearnObstacleS).
    c.coverage_target = 1.0;
    c.planners.mcts.mcts.max_iterations = kObstacleIterations;
    c.planners.mcts.max_plan_s = 0.0;  // no wall-clock cap: the same plans, so the same obstacles
    c.faults.obstacle_count = 3;
    c.faults.obstacle_first_s = 2.0;
    c.faults.obstacle_every_s = 3.0;
    c.faults.obstacle_size_m = 0.3;
    c.faults.obstacle_ahead_m = k.ahead_m;
    he::Mission mission(rooms(), c);
    const he::MissionResult r = mission.run();
    EXPECT_EQ(r.collisions, 0u) << planner;
    EXPECT_GE(r.final_coverage, kObstacleCoverageGoal) << planner << ": stopped by " << r.stop_reason;
    EXPECT_EQ(r.stop_reason, "no_frontiers") << planner << ": the explorer's own end";
    ASSERT_GE(r.faults.obstacles.size(), k.min_obstacles) << planner;
    EXPECT_EQ(mission.sim().obstacleCount(), r.faults.obstacles.size());
    EXPECT_GE(r.paths_blocked, 1u) << planner << ": an obstacle on the path must make the explorer replan";
    EXPECT_GT(r.min_clearance_m, 0.0) << planner << ": never touching";
    std::size_t learned = 0;
    for (const auto& o : r.faults.obstacles) {
      EXPECT_GT(o.cells, 0u);
      EXPECT_TRUE(mission.sim().world().isSolid(mission.sim().world().geometry().cellX(o.centre.x_m),
                                                mission.sim().world().geometry().cellY(o.centre.y_m)));
      // The explorer's map has it, once the robot had time to see it: an occupied cell within
      // the square; not one that appeared in the last seconds of the run. (Nearest frontier's
      // obstacles now appear after 90 %, at 33 and 36 s of 67 s, and are learned too: p 0.98, 0.93.)
      if (r.time_s - o.time_s < kLearnObstacleS) continue;
      ++learned;
      double p_max = 0.0;
      for (double dy = -0.5 * o.size_m; dy <= 0.5 * o.size_m + 1e-9; dy += 0.05) {
        for (double dx = -0.5 * o.size_m; dx <= 0.5 * o.size_m + 1e-9; dx += 0.05) {
          p_max = std::max(p_max, static_cast<double>(mission.explorer().map().map().at(o.centre.x_m + dx, o.centre.y_m + dy).p_occupied));
        }
      }
      EXPECT_GE(p_max, mission.explorer().config().view.occupied_min_p) << planner << " at t " << o.time_s;
    }
    EXPECT_GE(learned, 1u) << planner;
    EXPECT_FALSE(rooms()->isSolid(rooms()->geometry().cellX(r.faults.obstacles[0].centre.x_m),
                                  rooms()->geometry().cellY(r.faults.obstacles[0].centre.y_m)))
        << "the shared world is never changed";
  }
}

he::MissionConfig everyFault(std::uint64_t seed) {
  he::MissionConfig c = missionConfig("pareto-mcts", seed);
  c.coverage_target = kObstacleCoverageGoal;
  c.planners.mcts.mcts.max_iterations = kObstacleIterations;
  c.sim.scanner.dropout_probability = 0.2;
  c.sim.scanner.range_noise_stddev_m = 0.02;
  c.faults.nan_fraction = 0.1;
  c.faults.beam_count_change_every = 5;
  c.faults.late_fraction = 0.1;
  c.faults.pose_jitter_m = 0.01;
  c.faults.pose_jitter_rad = 0.005;
  c.faults.obstacle_count = 2;
  c.faults.obstacle_first_s = 2.0;
  c.faults.obstacle_every_s = 3.0;
  c.faults.obstacle_size_m = 0.3;
  c.faults.obstacle_ahead_m = 0.8;
  c.planners.mcts.max_plan_s = 0.0;  // no wall-clock cap: the same plans on a loaded machine
  return c;
}

TEST(FaultyMission, EveryFaultAtOnceIsDeterministic) {
  // Every fault at once is a hard mission: seed 2 once ended in the start room with its doorway
  // closed in the view (20 % dropout, noise, jitter and an obstacle next to it) at 59 %, before
  // the raw-hit check and the approach moves. Asserted: all of seeds 1-4 reach the target with no
  // collision, and a run repeats exactly.
  int explored = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const he::MissionResult r = he::Mission(rooms(), everyFault(seed)).run();
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
    explored += r.final_coverage >= kObstacleCoverageGoal && r.stop_reason == "coverage_target" ? 1 : 0;
  }
  EXPECT_EQ(explored, 4);
  const he::MissionConfig c = everyFault(1);
  const he::MissionResult a = he::Mission(rooms(), c).run();
  expectExplored(a, "every fault", kObstacleCoverageGoal);
  EXPECT_GE(a.faults.obstacles.size(), 1u);
  EXPECT_EQ(a.scan_health.beams_invalid, a.faults.beams_nan + a.faults.beams_inf);
  EXPECT_EQ(a.scan_health.scans_out_of_order, a.faults.scans_late);
  const he::MissionResult b = he::Mission(rooms(), c).run();
  EXPECT_EQ(a.path_m, b.path_m);
  EXPECT_EQ(a.final_coverage, b.final_coverage);
  EXPECT_EQ(a.faults.beams_nan, b.faults.beams_nan);
  EXPECT_EQ(a.faults.scans_late, b.faults.scans_late);
  EXPECT_EQ(a.faults.pose_error_max_m, b.faults.pose_error_max_m);
}

}  // namespace
