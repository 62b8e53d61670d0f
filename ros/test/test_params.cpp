// Parameters are read in one place (params.h) into the core's Config structs: defaults come from
// the structs, every core setting has its parameter, a mistyped, unknown or refused parameter is an
// error naming it, and a node started with one exits non-zero.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <sys/wait.h>

#include <ros/ros.h>

#include "hilbert_explorer/mission/config_keys.h"
#include "hilbert_explorer_ros/params.h"

namespace he = hilbert_explorer;
namespace hr = hilbert_explorer_ros;

namespace {

std::string errorOf(const std::string& ns) {
  try {
    hr::readExplorerNodeConfig(ros::NodeHandle(ns));
  } catch (const hr::ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(Params, DefaultsAreTheCoreStructsFittedToTheRobot) {
  const hr::ExplorerNodeConfig c = hr::readExplorerNodeConfig(ros::NodeHandle("/defaults"));
  const he::MissionConfig fitted = he::fitExplorerToRobot(he::MissionConfig());
  for (const he::ConfigKey& k : he::missionConfigKeys()) EXPECT_EQ(k.get(c.mission), k.get(fitted)) << k.name;
  EXPECT_EQ(c.frames.map_frame, "map");
  EXPECT_EQ(c.frames.base_frame, "base_link");
  EXPECT_TRUE(c.explore);
  EXPECT_DOUBLE_EQ(c.octomap.wall_height_m, he::OctreeExportConfig().wall_height_m);
}

TEST(Params, CoreSettingsAndNodeSettingsAreRead) {
  ros::NodeHandle nh("/set");
  nh.setParam("mcts/iterations", 250);
  nh.setParam("robot/radius_m", 0.3);
  nh.setParam("laser/range_max_m", 12);  // an int for a number is fine
  nh.setParam("planner", "nearest-frontier");
  nh.setParam("map/use_bias", true);
  nh.setParam("mcts/turn_rates_radps", std::vector<double>{-0.5, 0.0, 0.5});
  nh.setParam("base_frame", "base_footprint");
  nh.setParam("explore", false);
  nh.setParam("octomap/wall_height_m", 2.5);
  const hr::ExplorerNodeConfig c = hr::readExplorerNodeConfig(nh);
  EXPECT_EQ(c.mission.planners.mcts.mcts.max_iterations, 250u);
  EXPECT_DOUBLE_EQ(c.mission.explorer.view.robot_radius_m, 0.3);  // fitted into the explorer
  EXPECT_DOUBLE_EQ(c.mission.explorer.map.training.max_range_m, 12.0);
  EXPECT_DOUBLE_EQ(c.mission.planners.mcts.problem.information.range_m, 12.0);
  EXPECT_EQ(c.mission.planner, "nearest-frontier");
  EXPECT_TRUE(c.mission.explorer.map.bhm.use_bias);
  EXPECT_EQ(c.mission.planners.mcts.problem.turn_rates_radps, (std::vector<double>{-0.5, 0.0, 0.5}));
  EXPECT_EQ(c.frames.base_frame, "base_footprint");
  EXPECT_FALSE(c.explore);
  EXPECT_DOUBLE_EQ(c.octomap.wall_height_m, 2.5);
}

TEST(Params, BadParametersAreNamed) {
  ros::param::set("/bad_type/mcts/iterations", std::string("many"));
  EXPECT_NE(errorOf("/bad_type").find("~mcts/iterations"), std::string::npos) << errorOf("/bad_type");
  EXPECT_NE(errorOf("/bad_type").find("must be an int (got the text 'many')"), std::string::npos);
  ros::param::set("/unknown/mcts/iteratons", 5);
  EXPECT_NE(errorOf("/unknown").find("unknown parameter ~mcts/iteratons"), std::string::npos) << errorOf("/unknown");
  ros::param::set("/bad_value/robot/radius_m", -1.0);
  EXPECT_NE(errorOf("/bad_value").find("radius_m"), std::string::npos) << errorOf("/bad_value");
  ros::param::set("/bad_planner/planner", std::string("teleport"));
  EXPECT_NE(errorOf("/bad_planner").find("unknown planner 'teleport'"), std::string::npos) << errorOf("/bad_planner");
  ros::param::set("/bad_frame/map_frame", std::string(""));
  EXPECT_NE(errorOf("/bad_frame").find("map_frame"), std::string::npos);
  ros::param::set("/bad_rate/control_rate_hz", 0.0);
  EXPECT_NE(errorOf("/bad_rate").find("control_rate_hz"), std::string::npos);
  ros::param::set("/bad_lockstep/lockstep", true);
  ros::param::set("/bad_lockstep/explore", false);
  EXPECT_NE(errorOf("/bad_lockstep").find("lockstep needs explore"), std::string::npos) << errorOf("/bad_lockstep");
  ros::param::set("/bad_list/mcts/turn_rates_radps", std::string("fast"));
  EXPECT_NE(errorOf("/bad_list").find("a list of numbers"), std::string::npos);
  try {
    hr::readSimNodeConfig(ros::NodeHandle("/sim_without_map"));
    ADD_FAILURE() << "a sim without ~map must be refused";
  } catch (const hr::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("~map is required"), std::string::npos) << e.what();
  }
  ros::param::set("/bad_start/map", std::string("x.yaml"));
  ros::param::set("/bad_start/start", std::vector<double>{1.0});
  try {
    hr::readSimNodeConfig(ros::NodeHandle("/bad_start"));
    ADD_FAILURE() << "a one-number start must be refused";
  } catch (const hr::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("~start"), std::string::npos) << e.what();
  }
}

// The node itself: a bad parameter is ROS_FATAL and exit code 1, not a crash or a running node.
int exitCodeOf(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Params, NodesExitNonZeroOnABadParameterOrMap) {
  const std::string q = " > /dev/null 2>&1";
  EXPECT_EQ(exitCodeOf(std::string(HE_EXPLORER_NODE) + " __name:=bad_explorer _mcts/iterations:=many" + q), 1);
  EXPECT_EQ(exitCodeOf(std::string(HE_SIM_NODE) + " __name:=bad_sim _map:=/nonexistent/map.yaml" + q), 1);
  EXPECT_EQ(exitCodeOf(std::string(HE_REPLAY_NODE) + " __name:=bad_replay _log:=/nonexistent/x.log" + q), 1);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_params");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
