// The explorer's recovery behaviours (recovery.h) in a room scanned into the explorer's map: a
// robot inside a wall's margin gets a move to clearer space, recoveries in a row are bounded and
// end in "stuck", a robot with nothing left stops with "no_frontiers" at once, and an approach
// move heads for frontiers no path reaches.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/recovery.h"
#include "hilbert_explorer/geometry/grid_mask.h"

namespace he = hilbert_explorer;

namespace {

struct Room : ::testing::Test, he::explore_test::ScannedRoom {
  static constexpr double kLeastMoveM = 0.2;  // RecoveryPlanner::Config's default
  he::FrontierSet none;  // no frontiers: the room is explored
  he::GoalBlacklist blacklist;
  he::PathSearchConfig paths;

  he::PlanningContext at(const he::Pose2& robot, const he::FrontierSet& frontiers) const {
    return he::PlanningContext(view, frontiers, robot, 0.0, paths, blacklist, nullptr, 0.0, false);
  }
};

TEST_F(Room, ARobotInAWallsMarginMovesToClearerSpace) {
  const he::Pose2 robot{4.5, 4.65, 0.0};  // 0.35 m from the north wall: inside the 0.3 m disc's band
  ASSERT_FALSE(view.isSafe(robot.position()));
  const auto plan = he::RecoveryPlanner::recoveryPlan(at(robot, none), 1.0, kLeastMoveM);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->mode, he::PlanMode::kRecovery);
  ASSERT_EQ(plan->path.size(), 2u);
  const he::Point2 target = plan->path.back();
  EXPECT_TRUE(view.isSafe(target));
  EXPECT_GT(view.clearanceM(target), view.clearanceM(robot.position()));
  EXPECT_LE(std::hypot(target.x_m - robot.x_m, target.y_m - robot.y_m), 1.0 + 1e-9);
}

// A recovery move goes somewhere: never to the robot's own cell or the next (it would end at once,
// and the run of recoveries would be used up standing still). At the room's middle, the clearest
// cell is the robot's own; from anywhere in the room, every target is two cells away or more.
TEST_F(Room, ARecoveryMoveNeverEndsWhereItStarts) {
  const double least_m = kLeastMoveM;
  for (double x = 1.0; x <= 8.0; x += 0.35) {
    for (double y = 1.4; y <= 4.6; y += 0.3) {
      const he::Pose2 robot{x, y, 0.0};
      const auto plan = he::RecoveryPlanner::recoveryPlan(at(robot, none), 1.0, kLeastMoveM);
      if (!plan) continue;
      const he::Point2 target = plan->path.back();
      EXPECT_GE(std::hypot(target.x_m - x, target.y_m - y), least_m - 1e-9) << x << ", " << y;
    }
  }
  const auto middle = he::RecoveryPlanner::recoveryPlan(at({4.55, 3.05, 0.0}, none), 1.0, kLeastMoveM);
  ASSERT_TRUE(middle.has_value());
  EXPECT_GE(std::hypot(middle->path.back().x_m - 4.55, middle->path.back().y_m - 3.05), least_m - 1e-9);
}

TEST(RecoveryConfig, TheRadiusMustReachBeyondTheLeastMove) {
  he::RecoveryPlanner::Config c;
  c.recovery_radius_m = c.min_move_m;
  EXPECT_THROW(he::RecoveryPlanner{c}, std::invalid_argument);
  c.recovery_radius_m = 2.0 * c.min_move_m;
  EXPECT_NO_THROW(he::RecoveryPlanner{c});
}

TEST_F(Room, RecoveriesInARowAreBoundedThenTheExplorerIsStuck) {
  he::RecoveryPlanner::Config c;
  c.max_recoveries = 3;
  he::RecoveryPlanner rp(c);
  const he::PlanningContext ctx = at({4.5, 4.65, 0.0}, none);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(rp.decide(ctx, /*blocked=*/true).action, he::RecoveryPlanner::Action::kRecovery);
  const he::RecoveryPlanner::Decision last = rp.decide(ctx, true);
  EXPECT_EQ(last.action, he::RecoveryPlanner::Action::kStop);
  EXPECT_EQ(last.stop, he::ExplorerStop::kStuck);
  rp.plannerSucceeded();  // a planner's plan ends the run
  EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kRecovery);
}

TEST_F(Room, ABackOutStartsAFreshRunOfRecoveriesThreeTimes) {
  he::RecoveryPlanner::Config c;
  c.max_recoveries = 2;
  he::RecoveryPlanner rp(c);
  const he::PlanningContext ctx = at({4.5, 4.65, 0.0}, none);
  for (int run = 0; run < he::RecoveryPlanner::kMaxBackOutRuns; ++run) {
    for (int k = 0; k < 2; ++k) EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kRecovery) << run;
    EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kStop) << run;
    ASSERT_TRUE(rp.backOutsLeft()) << run;
    rp.backedOut();
  }
  EXPECT_FALSE(rp.backOutsLeft());
  for (int k = 0; k < 2; ++k) EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kRecovery);
  EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kStop);
  rp.backedOut();  // no fresh run now
  EXPECT_EQ(rp.decide(ctx, true).action, he::RecoveryPlanner::Action::kStop);
  rp.plannerSucceeded();  // a planner's plan gives the back-outs back
  EXPECT_TRUE(rp.backOutsLeft());
}

TEST_F(Room, NothingLeftToExploreStopsAtOnce) {
  he::RecoveryPlanner rp{he::RecoveryPlanner::Config()};
  const he::RecoveryPlanner::Decision d = rp.decide(at({4.5, 3.0, 0.0}, none), false);
  EXPECT_EQ(d.action, he::RecoveryPlanner::Action::kStop);
  EXPECT_EQ(d.stop, he::ExplorerStop::kNoFrontiers);
  EXPECT_STREQ(he::toString(d.stop), "no_frontiers");
}

// A corridor 1 m wide (x 3.4-4.4) beside a large room (x 4.5-8.5) behind a 0.1 m wall: from
// within the corridor wall's margin, the clearest cell within 1 m lies in the room, through the
// wall. The recovery move stays on this side (recovery.h).
TEST(RecoveryPlan, NeverLeadsThroughTheWallBesideTheRobot) {
  const auto world = he::explore_test::paintWorld(9.0, 6.0, {{3.4, 1.0, 4.4, 5.0}, {4.5, 1.0, 8.5, 5.0}});
  const he::RealTimeHilbertMap map = he::explore_test::scannedMap(*world, {{4.0, 3.0, 0.0}, {4.0, 2.0, 0.0}, {6.5, 3.0, 0.0}});
  const he::MapView view{map.map(), nullptr, he::MapViewConfig()};
  const he::Pose2 robot{4.15, 3.0, 0.0};
  ASSERT_FALSE(view.isSafe(robot.position()));  // within the margin of the wall at x 4.4
  // The scene's point: by clearance alone (recovery.h's score) the best cell is behind the wall.
  const he::GridGeometry& g = view.geometry();
  const cv::Mat cspace = he::fitMask(view.blockedMask(), view.config().safetyRadiusM());
  double best = -1.0;
  he::Point2 best_cell;
  for (int y = 0; y < g.size_y; ++y) {
    for (int x = 0; x < g.size_x; ++x) {
      const he::Point2 c = g.cellCentre(x, y);
      const double d = std::hypot(c.x_m - robot.x_m, c.y_m - robot.y_m);
      if (d > 1.0 || !cspace.at<std::uint8_t>(y, x)) continue;
      const double score = view.distanceField().at<float>(y, x) - 0.1 * d;
      if (score > best) {
        best = score;
        best_cell = c;
      }
    }
  }
  ASSERT_GT(best_cell.x_m, 4.5) << "the scene no longer puts the clearest cell behind the wall";
  he::FrontierSet none;
  he::GoalBlacklist blacklist;
  const he::PlanningContext ctx(view, none, robot, 0.0, he::PathSearchConfig(), blacklist, nullptr, 0.0, false);
  const auto plan = he::RecoveryPlanner::recoveryPlan(ctx, 1.0, he::RecoveryPlanner::Config().min_move_m);
  ASSERT_TRUE(plan.has_value());
  const he::Point2 target = plan->path.back();
  EXPECT_LT(target.x_m, 4.4) << "the target (" << target.x_m << ", " << target.y_m << ") lies behind the wall";
  // The straight move crosses free cells only.
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const he::Point2 q{robot.x_m + u * (target.x_m - robot.x_m), robot.y_m + u * (target.y_m - robot.y_m)};
    EXPECT_GT(view.clearanceM(q), 0.0) << "at u = " << u;
  }
}

// A frontier no path reaches: the unknown corridor beyond a 0.3 m gap in the east wall (too
// narrow for the robot). The approach move ends nearer to it than the robot starts.
TEST(Recovery, AnApproachMoveHeadsForFrontiersNoPathReaches) {
  const auto world = he::explore_test::paintWorld(12.0, 6.0, {{0.5, 1.0, 8.0, 5.0}, {8.0, 2.85, 8.3, 3.15}, {8.3, 1.0, 11.5, 5.0}});
  const he::RealTimeHilbertMap map = he::explore_test::scannedMap(*world, {{2.0, 3.0, 0.0}, {4.0, 3.0, 0.0}});
  const he::MapView view(map.map(), nullptr, he::MapViewConfig());
  const he::FrontierSet frontiers = he::detectFrontiers(view);
  ASSERT_FALSE(frontiers.frontiers.empty());
  const he::GoalBlacklist blacklist;
  const he::Pose2 robot{2.0, 3.0, 0.0};
  const he::PlanningContext ctx(view, frontiers, robot, 0.0, he::PathSearchConfig(), blacklist, nullptr, 0.0, false);
  const auto plan = he::RecoveryPlanner::approachPlan(ctx, 0.3);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->mode, he::PlanMode::kApproach);
  EXPECT_GT(plan->path.back().x_m, robot.x_m + 3.0);  // towards the east wall's gap
  // With the gain asked for out of reach, no approach.
  EXPECT_FALSE(he::RecoveryPlanner::approachPlan(ctx, 50.0).has_value());
}

}  // namespace
