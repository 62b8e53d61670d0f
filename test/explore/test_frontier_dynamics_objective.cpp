// The second objective with a non-zero frontier-dynamics memory (map_view.h, information.h): a
// 40 m corridor scanned from x = 20 and then x = 21.5, the memory keeping the last scan only, so
// it lies where that scan changed the map: the east end. A robot planning from x = 19 is nearer
// the west end: entropy alone turns it west, the frontier dynamics east. A bug that zeroed the
// memory (or dropped it from the view) would leave both objectives pointing the same way.
#include <gtest/gtest.h>

#include <memory>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/information.h"
#include "hilbert_explorer/explore/mcts_planner.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;

namespace {

constexpr double kStartX = 19.0, kY = 2.0;

struct CorridorWithDynamics : ::testing::Test {
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(40.0, 4.0, {{0.3, 1.2, 39.7, 2.8}});
  he::RealTimeHilbertMap map{he::Explorer::Config().map};
  he::FrontierDynamicsMemory memory{he::Explorer::Config().map.map, 0.0};  // the last scan only
  CorridorWithDynamics() {
    he::LaserScanner laser;
    for (const double x : {20.0, 21.5}) {
      map.integrate(laser.scan(*world, {x, kY, 0.0}));
      memory.update(map.map(), map.lastSelection().reprediction_region);
    }
  }
  he::MapView view(bool with_memory) const {
    return he::MapView(map.map(), with_memory ? &memory : nullptr, he::MapViewConfig());
  }
  // The first trajectory's end, from (kStartX, kY) heading north (neither way favoured).
  double plannedEndX(he::ExplorationObjectives objectives, bool with_memory) const {
    const he::MapView v = view(with_memory);
    const he::FrontierSet frontiers = he::detectFrontiers(v);
    const he::GoalBlacklist blacklist;
    const he::PlanningContext context(v, frontiers, {kStartX, kY, he::kPi / 2}, 0.0, he::PathSearchConfig(), blacklist,
                                      nullptr, 0.0, false);
    he::MctsPlanner::Config c;
    c.problem.objectives = objectives;
    c.problem.frontier_weight = 1e3;  // kWeighted: the dynamics decide
    c.max_plan_s = 0.0;
    c.mcts.seed = 1;
    he::MctsPlanner planner(c, he::UnicycleLimits());
    const he::PlanOutcome out = planner.plan(context);
    EXPECT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
    EXPECT_EQ(out.plan.mode, he::PlanMode::kLocal) << "a tree plan, not the fallback";
    return out.plan.path.empty() ? kStartX : out.plan.path.back().x_m;
  }
};

TEST_F(CorridorWithDynamics, TheMemoryReachesTheInformationGridWhereTheMapChanged) {
  const he::MapView with = view(true), without = view(false);
  const he::InformationConfig ic;
  const he::InformationGrid info(with, ic), none(without, ic);
  EXPECT_GT(info.totalFrontier(), 0.0);
  EXPECT_EQ(none.totalFrontier(), 0.0);
  EXPECT_NEAR(info.totalEntropy(), none.totalEntropy(), 1e-6) << "the memory does not touch entropy";
  // Near either end of what was seen: the east end holds the last scan's dynamics.
  double e_west = 0.0, f_west = 0.0, e_east = 0.0, f_east = 0.0;
  info.gainAt({13.0, kY}, &e_west, &f_west);
  info.gainAt({28.5, kY}, &e_east, &f_east);
  EXPECT_GT(e_west, 0.0);
  EXPECT_GT(e_east, 0.0);
  EXPECT_GT(f_east, 2.0 * f_west);
}

TEST_F(CorridorWithDynamics, TheSecondObjectiveTurnsTheChoiceTowardsTheDynamics) {
  EXPECT_LT(plannedEndX(he::ExplorationObjectives::kEntropy, true), kStartX) << "entropy: the nearer, west end";
  EXPECT_GT(plannedEndX(he::ExplorationObjectives::kWeighted, true), kStartX) << "dynamics: east";
  // Without the memory the weighted tree has only entropy to go by, and turns west too.
  EXPECT_LT(plannedEndX(he::ExplorationObjectives::kWeighted, false), kStartX);
}

}  // namespace
