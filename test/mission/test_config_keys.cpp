// The settings table: YAML files set the structs, unknown or mistyped keys are named, values the
// structs refuse are named, and the printed config reads back to the same settings.
#include <gtest/gtest.h>

#include <string>

#include "hilbert_explorer/mission/config_keys.h"
#include "test_support.h"

namespace he = hilbert_explorer;
using he::test::errorOf;

namespace {

TEST(ConfigKeys, YamlSetsNestedAndTopLevelSettings) {
  he::MissionConfig c;
  he::loadMissionConfigYamlString(
      "planner: nearest-frontier\nseed: 9\nmcts:\n  iterations: 250\n  turn_rates_radps: [-0.5, 0, 0.5]\n"
      "laser:\n  range_noise_stddev_m: 0.02\nmap:\n  use_bias: true\n",
      "test", c);
  EXPECT_EQ(c.planner, "nearest-frontier");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.planners.mcts.mcts.max_iterations, 250u);
  EXPECT_EQ(c.planners.mcts.problem.turn_rates_radps, (std::vector<double>{-0.5, 0.0, 0.5}));
  EXPECT_DOUBLE_EQ(c.sim.scanner.range_noise_stddev_m, 0.02);
  EXPECT_TRUE(c.explorer.map.bhm.use_bias);
  // Dotted keys work at the top level too.
  he::loadMissionConfigYamlString("mcts.iterations: 42\n", "test", c);
  EXPECT_EQ(c.planners.mcts.mcts.max_iterations, 42u);
}

TEST(ConfigKeys, ErrorsNameTheKeyAndTheFile) {
  he::MissionConfig c;
  const auto load = [&](const std::string& text) { return errorOf([&] { he::loadMissionConfigYamlString(text, "my.yaml", c); }); };
  EXPECT_NE(load("mcts:\n  iteratons: 5\n").find("unknown setting 'mcts.iteratons'"), std::string::npos);
  EXPECT_NE(load("seed: abc\n").find("setting 'seed' must be a int"), std::string::npos);
  EXPECT_NE(load("mcts:\n  turn_rates_radps: 3\n").find("list of numbers"), std::string::npos);
  EXPECT_NE(load("a: [1, 2\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(load("- 1\n- 2\n").find("expected a map"), std::string::npos);
  EXPECT_NE(load("coverage_target: 3\n").find("MissionConfig::coverage_target"), std::string::npos);  // struct check
  EXPECT_NE(load("laser:\n  num_beams: 1e12\n").find("laser.num_beams"), std::string::npos);
  EXPECT_NE(errorOf([&] { he::loadMissionConfigYaml("/nonexistent/x.yaml", c); }).find("cannot open config"), std::string::npos);
  EXPECT_NE(errorOf([&] { he::setConfigValue(c, "nope", 1.0); }).find("unknown setting 'nope'"), std::string::npos);
  EXPECT_NE(errorOf([&] { he::setConfigValue(c, "mcts.iterations", 2.5); }).find("integer"), std::string::npos);
}

TEST(ConfigKeys, ThePrintedConfigReadsBackToTheSameSettings) {
  he::MissionConfig a;
  a.planner = "explore-lite";
  a.planners.mcts.problem.turn_rates_radps = {-0.7, 0.1, 0.7};
  a.explorer.view.clearance_margin_m = 0.15;
  a.seed = 123;
  const std::string yaml = he::missionConfigYaml(a);
  he::MissionConfig b;
  he::loadMissionConfigYamlString(yaml, "printed", b);
  for (const he::ConfigKey& k : he::missionConfigKeys()) EXPECT_EQ(k.get(a), k.get(b)) << k.name;
  // Every key is unique and documented by its section.
  for (const he::ConfigKey& k : he::missionConfigKeys()) EXPECT_EQ(he::findConfigKey(k.name), &k);
}

TEST(ConfigKeys, FitExplorerToRobotCopiesTheRobotAndTheLaserIntoTheExplorer) {
  // What a driver of a real robot (the ROS node) sets through "robot.*" / "laser.*" must reach
  // the explorer, the map and the planners as it does in a simulated mission.
  he::MissionConfig c;
  he::setConfigValue(c, "robot.radius_m", 0.31);
  he::setConfigValue(c, "robot.max_linear_speed_mps", 0.4);
  he::setConfigValue(c, "laser.range_max_m", 12.0);
  he::setConfigValue(c, "follower.cruise_speed_mps", 0.35);
  c.seed = 77;
  const he::MissionConfig f = he::fitExplorerToRobot(c);
  EXPECT_DOUBLE_EQ(f.explorer.view.robot_radius_m, 0.31);
  EXPECT_DOUBLE_EQ(f.explorer.limits.max_linear_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(f.explorer.map.training.max_range_m, 12.0);
  EXPECT_DOUBLE_EQ(f.planners.mcts.problem.information.range_m, 12.0);
  EXPECT_DOUBLE_EQ(f.planners.greedy.scoring.information.range_m, 12.0);
  EXPECT_DOUBLE_EQ(f.planners.mcts.problem.cruise_speed_mps, 0.35);
  EXPECT_EQ(f.planners.mcts.mcts.seed, 77u);
  EXPECT_EQ(f.sim.scanner.seed, c.sim.scanner.seed);  // the simulated laser's seed is the mission's business
  // It validates: a value the structs refuse is named.
  he::setConfigValue(c, "robot.radius_m", -1.0);
  EXPECT_NE(errorOf([&] { he::fitExplorerToRobot(c); }).find("radius_m"), std::string::npos);
}

}  // namespace
