// End to end through ROS: sim_node + explorer_node (sim_exploration.test) explore the rooms map.
// Within a bounded (wall) time: the BHM occupancy grid arrives in the map frame on the fused map's
// lattice, covers the map and agrees with the ground truth where it is known; cmd_vel and the
// planner's and OctoMap markers are published; the coverage the simulator reports passes
// kCoverageFraction; and the .bt written by ~save_octomap loads with OctoMap and holds occupied
// voxels up to the wall height.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <mutex>
#include <set>

#include <geometry_msgs/Twist.h>
#include <nlohmann/json.hpp>
#include <nav_msgs/OccupancyGrid.h>
#include <octomap/OcTree.h>
#include <ros/ros.h>
#include <std_msgs/Float64.h>
#include <std_srvs/Trigger.h>
#include <visualization_msgs/MarkerArray.h>

namespace {

constexpr double kCoverageFraction = 0.85;   // of the explorable area (the CLI reaches 0.96 on this map)
constexpr double kTimeoutWallS = 150.0;      // rooms at 2x real time: about 15 s to 0.85 on this machine
constexpr double kMapResolutionM = 0.1;      // the fused map's default cells
constexpr double kMinAgreement = 0.85;       // known BHM cells whose occupied / free call matches the truth
constexpr double kLatticeTol = 1e-6;
constexpr double kWallHeightM = 2.0;         // OctreeExportConfig's default extrusion

struct Seen {
  std::mutex m;
  nav_msgs::OccupancyGrid::ConstPtr map, truth;
  std::size_t cmds = 0, moving_cmds = 0;
  std::set<std::string> marker_namespaces;
  std::size_t voxel_markers = 0;
  double coverage = 0.0;
};

TEST(SimExploration, ExploresTheRoomsMapThroughRos) {
  ros::NodeHandle nh;
  Seen seen;
  auto lock = [&] { return std::lock_guard<std::mutex>(seen.m); };
  auto s1 = nh.subscribe<nav_msgs::OccupancyGrid>("/map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    auto l = lock();
    seen.map = m;
  });
  auto s2 = nh.subscribe<nav_msgs::OccupancyGrid>("/ground_truth_map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) {
    auto l = lock();
    seen.truth = m;
  });
  auto s3 = nh.subscribe<geometry_msgs::Twist>("/cmd_vel", 10, [&](const geometry_msgs::Twist::ConstPtr& t) {
    auto l = lock();
    ++seen.cmds;
    if (std::abs(t->linear.x) > 1e-3 || std::abs(t->angular.z) > 1e-3) ++seen.moving_cmds;
  });
  auto s4 = nh.subscribe<visualization_msgs::MarkerArray>("/explorer/markers", 5, [&](const visualization_msgs::MarkerArray::ConstPtr& a) {
    auto l = lock();
    for (const auto& mk : a->markers) {
      if (mk.action == visualization_msgs::Marker::ADD) seen.marker_namespaces.insert(mk.ns);
    }
  });
  auto s5 = nh.subscribe<visualization_msgs::MarkerArray>("/explorer/octomap_voxels", 2, [&](const visualization_msgs::MarkerArray::ConstPtr& a) {
    auto l = lock();
    for (const auto& mk : a->markers) {
      if (mk.action == visualization_msgs::Marker::ADD && mk.type == visualization_msgs::Marker::CUBE_LIST) seen.voxel_markers += mk.points.size();
    }
  });
  auto s6 = nh.subscribe<std_msgs::Float64>("/coverage", 5, [&](const std_msgs::Float64::ConstPtr& c) {
    auto l = lock();
    seen.coverage = c->data;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime t0 = ros::WallTime::now();
  while ((ros::WallTime::now() - t0).toSec() < kTimeoutWallS) {
    {
      auto l = lock();
      if (seen.coverage >= kCoverageFraction && seen.map && seen.voxel_markers > 0) break;
    }
    ros::WallDuration(0.2).sleep();
  }
  auto l = lock();
  const double wall_s = (ros::WallTime::now() - t0).toSec();
  ASSERT_GE(seen.coverage, kCoverageFraction) << "coverage after " << wall_s << " s wall";
  ASSERT_TRUE(seen.map) << "no occupancy grid on /map";
  ASSERT_TRUE(seen.truth) << "no ground truth map";
  EXPECT_GT(seen.moving_cmds, 10u) << seen.cmds << " cmd_vel messages";
  for (const char* ns : {"tree", "best_trajectory", "frontiers"}) EXPECT_EQ(seen.marker_namespaces.count(ns), 1u) << ns;
  EXPECT_GT(seen.voxel_markers, 100u);

  // Geometry: the map frame, the fused map's cells, origin on its lattice, covering the rooms.
  const nav_msgs::OccupancyGrid& g = *seen.map;
  const nav_msgs::OccupancyGrid& t = *seen.truth;
  EXPECT_EQ(g.header.frame_id, "map");
  EXPECT_NEAR(g.info.resolution, kMapResolutionM, kLatticeTol);
  const double ox = g.info.origin.position.x / kMapResolutionM, oy = g.info.origin.position.y / kMapResolutionM;
  EXPECT_NEAR(ox, std::round(ox), 1e-3);
  EXPECT_NEAR(oy, std::round(oy), 1e-3);
  EXPECT_DOUBLE_EQ(g.info.origin.orientation.w, 1.0);
  ASSERT_EQ(g.data.size(), static_cast<std::size_t>(g.info.width) * g.info.height);
  EXPECT_LE(g.info.origin.position.x, t.info.origin.position.x + 1.0);
  EXPECT_GE(g.info.origin.position.x + g.info.width * g.info.resolution, t.info.origin.position.x + t.info.width * t.info.resolution - 1.0);

  // Values: where both are known, the BHM's occupied / free call matches the ground truth.
  std::size_t compared = 0, agree = 0;
  for (std::uint32_t iy = 0; iy < t.info.height; ++iy) {
    for (std::uint32_t ix = 0; ix < t.info.width; ++ix) {
      const std::int8_t truth = t.data[iy * t.info.width + ix];
      if (truth != 0 && truth != 100) continue;
      const double x = t.info.origin.position.x + (ix + 0.5) * t.info.resolution;
      const double y = t.info.origin.position.y + (iy + 0.5) * t.info.resolution;
      const int gx = static_cast<int>(std::floor((x - g.info.origin.position.x) / g.info.resolution));
      const int gy = static_cast<int>(std::floor((y - g.info.origin.position.y) / g.info.resolution));
      if (gx < 0 || gy < 0 || gx >= static_cast<int>(g.info.width) || gy >= static_cast<int>(g.info.height)) continue;
      const std::int8_t v = g.data[static_cast<std::size_t>(gy) * g.info.width + gx];
      if (v < 0 || (v > 35 && v < 60)) continue;  // unknown, or the band between free and occupied
      ++compared;
      if ((v >= 60) == (truth == 100)) ++agree;
    }
  }
  ASSERT_GT(compared, 3000u);
  EXPECT_GE(static_cast<double>(agree) / compared, kMinAgreement) << agree << " of " << compared;

  // The OctoMap: saved through the service, read back with OctoMap itself.
  std_srvs::Trigger srv;
  ASSERT_TRUE(ros::service::waitForService("/explorer/save_octomap", 10000));
  ASSERT_TRUE(ros::service::call("/explorer/save_octomap", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(srv.response.message)) << srv.response.message;
  std::size_t occupied = 0;
  double z_max = -1e9;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    ++occupied;
    z_max = std::max(z_max, it.getZ() + 0.5 * it.getSize());
  }
  EXPECT_GT(occupied, 100u);
  EXPECT_NEAR(z_max, kWallHeightM, 0.1 + 1e-6);

  // The simulator's summary (the library's schema: mission/report.h's milestones), rewritten with
  // the coverage topic: the 90 % milestone is set exactly when the coverage reached 90 %, and then
  // lies no later than the path and time so far.
  std::string summary_path;
  ASSERT_TRUE(ros::NodeHandle("~").getParam("sim_summary", summary_path));
  ros::Duration(1.0).sleep();  // one more coverage period: the file holds what the topic said
  std::ifstream in(summary_path);
  ASSERT_TRUE(in.good()) << summary_path;
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["seed"], 1);
  EXPECT_GE(j["coverage"].get<double>(), kCoverageFraction);
  EXPECT_EQ(j["collisions"], 0);
  for (const char* k : {"path_m_90", "path_m_95", "path_m_99", "time_s_90", "time_s_95", "time_s_99"}) EXPECT_TRUE(j.contains(k)) << k;
  const bool reached_90 = j["coverage"].get<double>() >= 0.9;
  EXPECT_EQ(j["path_m_90"].is_number(), reached_90);
  if (reached_90) {
    EXPECT_LE(j["path_m_90"].get<double>(), j["path_m"].get<double>());
    EXPECT_LE(j["time_s_90"].get<double>(), j["time_s"].get<double>());
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_exploration");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
