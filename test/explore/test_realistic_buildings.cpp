// The failure classes of realistic buildings, each on a small map the project makes itself
// (hilbert-make-maps: data/maps/pillars, house, aisles, wall_end): Pareto-MCTS and nearest
// frontier explore each to 95 % with no contact at all (no collision event, no blocked step).
// explore-lite, the port of explore_lite (explore_lite.h), drives without contact too, but may
// stop early as explore_lite does, and then only for its own reason ("no_frontiers": every
// cluster left is under its 0.75 m min_frontier_size or blacklisted): on the house it stops at
// 89.6 % with the corridor's far end split into two clusters of under 0.75 m each.
// Before the fixes they stopped early or touched a wall:
// - pillars (the TurtleBot3 world): the shadows behind 0.2 m pillars read free in the smooth map,
//   no frontier led there: 93 % then "no_frontiers" (BeamCoverage, map_view.h);
// - aisles (a shop): nearest frontier approached the unseen aisle along the outer wall and gave up
//   half way after ten approach moves, 90 % (an approach under way is now followed to its end);
//   greedy information never looks into the aisle under the shelves along its axis, and from the
//   side the wall band of the shelf's end and of the outer wall leaves 0.4 m of the 0.8 m mouth's
//   frontier, under the 0.5 m least cluster: 82 % then "no_frontiers". Counting the band at a
//   cluster's ends (explorer.frontier_size_counts_wall_band) explores it to 95 % (97 %), but costs
//   the dungeon maps' frontier planners 2-6 % more path, so it is off (frontiers.h);
// - house (0.05 m walls, a 0.85 m corridor seen end-on, 0.8 m side doors) and wall_end (a wall
//   ending at unmapped space, its corner seen edge-on): explored before the fixes too; they guard
//   the corridor, the doors and the edge-on wall end against the coverage rule (a wall end seen
//   edge-on must give no frontier that cannot be resolved). Past 95 %, without the contact check
//   of safety_governor.h, nearest frontier clipped a door jamb of the house (58 s).
// With 0.03 m range noise and 5 % dropout (RealisticBuildingWithNoise, the house, seeds 1-3),
// found with the explore_lite cost that came before the port (its goal choice differs, the
// harness is the same):
// - explore-lite, seed 1, turned in front of a side door for good: pure pursuit cut the corner
//   into the jamb, whose noisy hits stopped it at every scan, 89.9 % "stuck" (the tight look-ahead
//   of explorer.h);
// - explore-lite, seed 2, turned on the spot in the corridor for a minute, towards a recovery
//   target behind the wall in the next room, 89.8 % "no_frontiers" (recovery.h: a straight line
//   through free cells; spin_watch.h: back out the way it came);
// - nearest frontier, seed 3, used up its ten retries in half a second standing still (no new
//   scan, the same view each time), 42.9 % "no_frontiers" after 9 s (a retry turns on the spot).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <tuple>

#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mission/mission.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kCoverageGoal = 0.95;
constexpr double kMaxTimeS = 600.0;

class RealisticBuilding : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

constexpr double kNoiseStddevM = 0.03;
constexpr double kDropout = 0.05;

// One mission on the project's map `map` to kCoverageGoal, no wall-clock cap on the plans (the
// same plans on a loaded machine); with `noise`, kNoiseStddevM range noise and kDropout dropout.
// Asserts the coverage reached and no contact at all (no collision event, no blocked step);
// explore-lite may stop short of it for explore_lite's own reason (file comment).
// `count_wall_band`: FrontierConfig::count_wall_band.
void exploresWithoutTouchingAWall(const std::string& map, const std::string& planner, std::uint64_t seed, bool noise,
                                  bool count_wall_band = false) {
  const auto world = std::make_shared<const he::GroundTruthGrid>(he::loadMapYaml(std::string(HE_PROJECT_DATA_DIR) + "/maps/" + map + ".yaml"));
  he::MissionConfig c;
  c.planner = planner;
  c.seed = seed;
  c.coverage_target = kCoverageGoal;
  c.max_time_s = kMaxTimeS;
  if (noise) {
    c.sim.scanner.range_noise_stddev_m = kNoiseStddevM;
    c.sim.scanner.dropout_probability = kDropout;
  }
  c.explorer.frontiers.count_wall_band = count_wall_band;
  c.planners.mcts.max_plan_s = 0.0;
#ifdef HE_UNDER_SANITIZER
  c.planners.mcts.mcts.max_iterations = 200;  // the same code paths, a fifth of the work
#endif
  const he::MissionResult r = he::Mission(world, c).run();
  const std::string what = map + " / " + planner + " / seed " + std::to_string(seed) + (noise ? " / noise" : "");
  if (planner == "explore-lite" && r.final_coverage < kCoverageGoal) {
    EXPECT_EQ(r.stop_reason, "no_frontiers") << what << ": explore_lite stops only when its frontiers run out";
  } else {
    EXPECT_GE(r.final_coverage, kCoverageGoal) << what << ": " << r.stop_reason << ", unseen " << r.unseen_explorable_m2 << " m^2";
  }
  EXPECT_EQ(r.collisions, 0u) << what;
  EXPECT_EQ(r.blocked_steps, 0u) << what;
}

TEST_P(RealisticBuilding, ExploresTo95PercentWithoutTouchingAWall) {
  const auto& [map, planner] = GetParam();
  exploresWithoutTouchingAWall(map, planner, 1, false);
}

INSTANTIATE_TEST_SUITE_P(Maps, RealisticBuilding,
                         ::testing::Combine(::testing::Values("pillars", "house", "wall_end"),
                                            ::testing::Values("pareto-mcts", "nearest-frontier", "explore-lite")),
                         [](const ::testing::TestParamInfo<RealisticBuilding::ParamType>& p) {
                           std::string name = std::get<0>(p.param) + "_" + std::get<1>(p.param);
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

// The house with laser noise (file comment). Under the sanitizers seed 1 only.
INSTANTIATE_TEST_SUITE_P(Aisles, RealisticBuilding,
                         ::testing::Combine(::testing::Values("aisles"), ::testing::Values("pareto-mcts", "nearest-frontier")),
                         [](const ::testing::TestParamInfo<RealisticBuilding::ParamType>& p) {
                           std::string name = std::get<0>(p.param) + "_" + std::get<1>(p.param);
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

// Greedy information on the aisles map with the band counted (the option's own guard: it must
// stay able to explore the aisle; without it, 82 % "no_frontiers").
TEST(RealisticBuildingOptions, CountingTheWallBandOpensTheAislesMouthToGreedyInformation) {
  exploresWithoutTouchingAWall("aisles", "greedy-info", 1, false, /*count_wall_band=*/true);
}

class RealisticBuildingWithNoise : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(RealisticBuildingWithNoise, TheHouseTo95PercentWithoutTouchingAWall) {
  const auto& [planner, seed] = GetParam();
#ifdef HE_UNDER_SANITIZER
  if (seed != 1) GTEST_SKIP() << "seed 1 only under the sanitizers";
#endif
  exploresWithoutTouchingAWall("house", planner, static_cast<std::uint64_t>(seed), true);
}

INSTANTIATE_TEST_SUITE_P(House, RealisticBuildingWithNoise,
                         ::testing::Combine(::testing::Values("pareto-mcts", "nearest-frontier", "explore-lite"), ::testing::Values(1, 2, 3)),
                         [](const ::testing::TestParamInfo<RealisticBuildingWithNoise::ParamType>& p) {
                           std::string name = std::get<0>(p.param) + "_seed" + std::to_string(std::get<1>(p.param));
                           for (char& ch : name) ch = ch == '-' ? '_' : ch;
                           return name;
                         });

}  // namespace
