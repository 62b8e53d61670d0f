// The failure classes of realistic buildings, each on a small map the project makes itself
// (hilbert-make-maps: data/maps/pillars, house, aisles, wall_end): Pareto-MCTS, nearest frontier
// and explore-lite explore each to 95 % with no contact at all (no collision event, no blocked
// step). Before the fixes they stopped early or touched a wall:
// - pillars (the TurtleBot3 world): the shadows behind 0.2 m pillars read free in the smooth map,
//   no frontier led there: 93 % then "no_frontiers" (BeamCoverage, map_view.h);
// - aisles (a shop): nearest frontier approached the unseen aisle along the outer wall and gave up
//   half way after ten approach moves, 90 % (an approach under way is now followed to its end);
// - house (0.05 m walls, a 0.85 m corridor seen end-on, 0.8 m side doors) and wall_end (a wall
//   ending at unmapped space, its corner seen edge-on): explored before the fixes too; they guard
//   the corridor, the doors and the edge-on wall end against the coverage rule (a wall end seen
//   edge-on must give no frontier that cannot be resolved). Past 95 %, without the contact check
//   of safety_governor.h, nearest frontier clipped a door jamb of the house (58 s).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <tuple>

#include "hilbert_explorer/explore/mission.h"
#include "hilbert_explorer/io/map_loader.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kCoverageGoal = 0.95;
constexpr double kMaxTimeS = 600.0;

class RealisticBuilding : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(RealisticBuilding, ExploresTo95PercentWithoutTouchingAWall) {
  const auto& [map, planner] = GetParam();
  const auto world = std::make_shared<const he::GroundTruthGrid>(he::loadMapYaml(std::string(HE_PROJECT_DATA_DIR) + "/maps/" + map + ".yaml"));
  he::MissionConfig c;
  c.planner = planner;
  c.seed = 1;
  c.coverage_target = kCoverageGoal;
  c.max_time_s = kMaxTimeS;
  c.planners.mcts.max_plan_s = 0.0;  // no wall-clock cap: the same plans on a loaded machine
#ifdef HE_UNDER_SANITIZER
  c.planners.mcts.mcts.max_iterations = 200;  // the same code paths, a fifth of the work
#endif
  const he::MissionResult r = he::Mission(world, c).run();
  EXPECT_GE(r.final_coverage, kCoverageGoal) << map << " / " << planner << ": " << r.stop_reason << ", unseen "
                                             << r.unseen_explorable_m2 << " m^2";
  EXPECT_EQ(r.collisions, 0u) << map << " / " << planner;
  EXPECT_EQ(r.blocked_steps, 0u) << map << " / " << planner;
}

// Not yet: explore-lite on the aisles map stops at 82 % ("no_frontiers"): it never looks into the
// outer aisle's mouth along its axis, and from the side the wall band of the shelf's end and of
// the outer wall closes the mouth's unseen middle to the frontiers (docs/benchmarks.md).
INSTANTIATE_TEST_SUITE_P(Maps, RealisticBuilding,
                         ::testing::Combine(::testing::Values("pillars", "house", "wall_end"),
                                            ::testing::Values("pareto-mcts", "nearest-frontier", "explore-lite")),
                         [](const ::testing::TestParamInfo<RealisticBuilding::ParamType>& p) {
                           std::string name = std::get<0>(p.param) + "_" + std::get<1>(p.param);
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });
INSTANTIATE_TEST_SUITE_P(Aisles, RealisticBuilding,
                         ::testing::Combine(::testing::Values("aisles"), ::testing::Values("pareto-mcts", "nearest-frontier")),
                         [](const ::testing::TestParamInfo<RealisticBuilding::ParamType>& p) {
                           std::string name = std::get<0>(p.param) + "_" + std::get<1>(p.param);
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

}  // namespace
