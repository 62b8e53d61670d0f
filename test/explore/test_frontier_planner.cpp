// The frontier planners' goal keeping (frontier_planner.h): on a corridor scanned from its west
// end only, a frontier lies at the edge of what was seen. A periodic re-plan that picks the same
// goal keeps the current path (explore_lite sends move_base a goal only when it changed); a
// blocked path or a gone frontier gives a new plan.
#include <gtest/gtest.h>

#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontier_planner.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/planners.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;
using he::explore_test::scannedMap;

namespace {

constexpr double kReplanPeriodS = 3.0;

// The corridor scanned from its west end (explore_worlds.h).
struct HalfSeenCorridor : ::testing::Test, he::explore_test::HalfSeenCorridorScene {

  he::FrontierPlanner planner() const {
    he::FrontierPlanner::Config c;
    c.scoring.strategy = he::FrontierStrategy::kExploreLite;
    c.replan_period_s = kReplanPeriodS;
    return he::FrontierPlanner(c);
  }
  he::PlanOutcome plan(he::FrontierPlanner& p, const he::Pose2& robot, double t, const he::Plan* current, bool blocked) {
    const he::PlanningContext context(view, frontiers, robot, t, paths, blacklist, current, 0.0, blocked);
    return p.plan(context);
  }
};

TEST_F(HalfSeenCorridor, APeriodicReplanToTheSameGoalKeepsThePath) {
  ASSERT_FALSE(frontiers.frontiers.empty());
  he::FrontierPlanner p = planner();
  const he::PlanOutcome first = plan(p, {2.0, 2.0, 0.0}, 0.0, nullptr, false);
  ASSERT_EQ(first.kind, he::PlanOutcome::Kind::kNewPlan);
  ASSERT_TRUE(first.plan.goal.has_value());
  EXPECT_GT(first.plan.goal->x_m, 5.0) << "the frontier is east, at the edge of what was seen";
  // Within the period: kept. After it, from a little further on: the same goal again, still kept.
  EXPECT_EQ(plan(p, {2.5, 2.0, 0.0}, 1.0, &first.plan, false).kind, he::PlanOutcome::Kind::kKeepCurrent);
  EXPECT_EQ(plan(p, {3.0, 2.0, 0.0}, kReplanPeriodS + 1.0, &first.plan, false).kind, he::PlanOutcome::Kind::kKeepCurrent);
  // A blocked path is planned afresh, to the same goal.
  const he::PlanOutcome blocked = plan(p, {3.0, 2.0, 0.0}, kReplanPeriodS + 2.0, &first.plan, true);
  ASSERT_EQ(blocked.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_NEAR(blocked.plan.goal->x_m, first.plan.goal->x_m, 1.0);
}

TEST_F(HalfSeenCorridor, AGoalWithoutItsFrontierIsReplacedAtOnce) {
  he::FrontierPlanner p = planner();
  he::Plan stale;
  stale.mode = he::PlanMode::kFrontier;
  stale.goal = he::Point2{1.5, 2.0};  // explored: no frontier cell near it
  stale.path = {{2.0, 2.0}, {1.5, 2.0}};
  const he::PlanOutcome out = plan(p, {2.0, 2.0, 0.0}, 0.5, &stale, false);
  ASSERT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_GT(out.plan.goal->x_m, 5.0);
}

}  // namespace
