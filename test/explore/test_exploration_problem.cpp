// The exploration Problem under ParetoMcts: invalid actions never enter the tree, the branch
// memory counts a cell once, turning on the spot reveals nothing, the search is deterministic per
// seed, and the MCTS planner's local plans follow safe arcs.
#include <gtest/gtest.h>

#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/exploration_problem.h"
#include "hilbert_explorer/explore/mcts_planner.h"
#include "hilbert_explorer/planning/pareto_mcts.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;
using he::explore_test::scannedMap;

namespace {

constexpr double kGainTol = 1e-9;

// A corridor with side rooms, scanned only near its west end: lots of unknown space to gain.
struct PartlySeen : ::testing::Test {
  std::shared_ptr<const he::GroundTruthGrid> world =
      paintWorld(20.0, 12.0, {{0.3, 4.0, 19.7, 6.0}, {3.0, 6.0, 7.0, 11.7}, {10.0, 0.3, 14.0, 4.0}, {15.0, 6.0, 19.7, 11.7}});
  he::RealTimeHilbertMap map = scannedMap(*world, {{1.5, 5.0, 0.0}});
  he::MapView view{map.map(), nullptr, he::MapViewConfig()};
  he::ExplorationProblem::Config cfg;
  he::UnicycleLimits limits;
  he::InformationGrid info{view, cfg.information};
};

TEST_F(PartlySeen, InvalidActionsNeverEnterTheTree) {
  he::ExplorationProblem problem(cfg, limits);
  problem.setMap(view, info, false);
  he::ParetoMctsConfig mc;
  mc.max_iterations = 600;
  mc.rollout_depth = 3;
  he::ParetoMcts<he::ExplorationProblem> mcts(problem, mc);
  he::ExplorationProblem::State root;
  root.pose = {1.5, 5.0, 0.0};
  const auto result = mcts.plan(root);
  ASSERT_TRUE(result.has_action);
  const auto tree = mcts.tree();
  ASSERT_GT(tree.size(), 20u);
  for (std::size_t i = 1; i < tree.size(); ++i) {
    const auto& parent = tree[static_cast<std::size_t>(tree[i].parent)];
    for (const he::Point2& p : problem.samplePositions(parent.state.pose, tree[i].action)) {
      ASSERT_TRUE(view.isSafe(p)) << "node " << i << " has an unsafe arc";
    }
  }
  // The chosen trajectory heads east, where the unknown corridor and rooms are.
  EXPECT_GT(result.best_trajectory.back().state.pose.x_m, root.pose.x_m);
}

TEST_F(PartlySeen, BranchMemoryCountsEachCellOnce) {
  he::ExplorationProblem problem(cfg, limits);
  problem.setMap(view, info, false);
  he::ExplorationProblem::State s;
  s.pose = {1.5, 5.0, 0.0};
  const auto straight = static_cast<he::ExplorationProblem::Action>(cfg.turn_rates_radps.size() / 2);  // omega 0
  ASSERT_EQ(problem.primitives()[straight].omega_radps, 0.0);
  he::ExplorationProblem::Reward r1 = he::ExplorationProblem::Reward::Zero(2), r2 = r1, r3 = r1;
  he::ExplorationProblem::State s1, s2, s3;
  ASSERT_TRUE(problem.step(s, straight, s1, r1));
  ASSERT_TRUE(problem.step(s1, straight, s2, r2));
  EXPECT_GT(r1(0), 0.0);
  // The second step's new entropy is what its end pose sees beyond what the first counted.
  double alone = 0.0;
  info.gainAt(s2.pose.position(), &alone, nullptr);
  EXPECT_LT(r2(0), alone);
  double e = 0.0, f = 0.0;
  problem.transitionGain(s1.trace, s2.pose, &e, &f);
  EXPECT_NEAR(e, r2(0), kGainTol);
  EXPECT_NEAR(f, r2(1), kGainTol);
  // Turning on the spot: valid, nothing new, the same branch memory.
  const auto turn = static_cast<he::ExplorationProblem::Action>(cfg.turn_rates_radps.size());
  ASSERT_TRUE(problem.primitives()[turn].turn_in_place);
  ASSERT_TRUE(problem.step(s2, turn, s3, r3));
  EXPECT_EQ(r3(0), 0.0);
  EXPECT_EQ(s3.trace, s2.trace);
  EXPECT_NEAR(std::hypot(s3.pose.x_m - s2.pose.x_m, s3.pose.y_m - s2.pose.y_m), 0.0, 1e-12);
  // Stepping twice from the same state gives the same reward (the memory is the branch's, not global).
  he::ExplorationProblem::Reward again = he::ExplorationProblem::Reward::Zero(2);
  he::ExplorationProblem::State s1b;
  ASSERT_TRUE(problem.step(s, straight, s1b, again));
  EXPECT_NEAR(again(0), r1(0), kGainTol);
}

TEST_F(PartlySeen, AnArcIntoAWallIsInvalid) {
  he::ExplorationProblem problem(cfg, limits);
  problem.setMap(view, info, false);
  he::ExplorationProblem::State s;
  s.pose = {1.5, 5.0, he::kPi / 2};  // facing the corridor's north wall, 1 m away
  const auto straight = static_cast<he::ExplorationProblem::Action>(cfg.turn_rates_radps.size() / 2);
  he::ExplorationProblem::Reward r = he::ExplorationProblem::Reward::Zero(2);
  he::ExplorationProblem::State next;
  EXPECT_FALSE(problem.step(s, straight, next, r));
}

TEST_F(PartlySeen, TheSearchIsDeterministicPerSeed) {
  const auto run = [&](std::uint64_t seed) {
    he::ExplorationProblem problem(cfg, limits);
    problem.setMap(view, info, false);
    he::ParetoMctsConfig mc;
    mc.max_iterations = 300;
    mc.seed = seed;
    he::ParetoMcts<he::ExplorationProblem> mcts(problem, mc);
    he::ExplorationProblem::State root;
    root.pose = {1.5, 5.0, 0.0};
    const auto r = mcts.plan(root);
    return std::make_pair(r.tree_nodes, r.best_trajectory.back().state.pose.x_m);
  };
  EXPECT_EQ(run(5), run(5));
}

TEST_F(PartlySeen, TheMctsPlannerFollowsSafeArcsOrFallsBackToAFrontier) {
  he::MctsPlanner::Config config;
  config.max_plan_s = 0.0;  // no wall-clock cap: the iteration count below must not depend on the machine's load
  he::MctsPlanner planner(config, limits);
  const he::FrontierSet frontiers = he::detectFrontiers(view);
  const he::GoalBlacklist blacklist;
  const he::PlanningContext ctx(view, frontiers, {1.5, 5.0, 0.0}, 0.0, he::PathSearchConfig(), blacklist, nullptr, 0.0, false);
  const he::PlanOutcome out = planner.plan(ctx);
  ASSERT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_EQ(out.plan.mode, he::PlanMode::kLocal);
  EXPECT_GT(out.plan.commit_m, 0.0);
  ASSERT_TRUE(out.plan.tree);
  EXPECT_FALSE(out.plan.tree->best_trajectory.empty());
  for (std::size_t i = 1; i < out.plan.path.size(); ++i) EXPECT_TRUE(view.isSafe(out.plan.path[i]));
  EXPECT_GT(planner.lastSearch().trajectory_entropy, planner.config().min_local_gain_nats_m2);
  EXPECT_EQ(planner.lastSearch().iterations, planner.config().mcts.max_iterations);
}

TEST(ExplorationProblemConfig, TurnRatesMustFitTheRobot) {
  he::ExplorationProblem::Config c;
  he::UnicycleLimits limits;
  c.turn_rates_radps = {0.0, 2.0};
  EXPECT_THROW(he::ExplorationProblem(c, limits), std::invalid_argument);
  c = {};
  c.cruise_speed_mps = 3.0;
  EXPECT_THROW(he::ExplorationProblem(c, limits), std::invalid_argument);
  c = {};
  c.discount = 0.0;
  EXPECT_THROW(he::ExplorationProblem(c, limits), std::invalid_argument);
}

}  // namespace
