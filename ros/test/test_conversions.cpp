// Unit tests of the stateless conversions (conversions.h): no ROS master needed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include <sensor_msgs/point_cloud2_iterator.h>

#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer_ros/conversions.h"

namespace he = hilbert_explorer;
namespace hr = hilbert_explorer_ros;
using visualization_msgs::Marker;

namespace {

constexpr double kTol = 1e-9;
constexpr double kFloatTol = 1e-6;  // values that pass through float message fields
constexpr double kLn2 = 0.69314718055994530942;

he::GridGeometry geometry(int nx, int ny) {
  he::GridGeometry g;
  g.origin_x_m = -1.5;
  g.origin_y_m = 2.25;
  g.resolution_m = 0.05;
  g.size_x = nx;
  g.size_y = ny;
  return g;
}

const Marker* find(const visualization_msgs::MarkerArray& a, const std::string& ns, int id = 0) {
  for (const Marker& m : a.markers) {
    if (m.ns == ns && m.id == id && m.action == Marker::ADD) return &m;
  }
  return nullptr;
}

TEST(Conversions, OccupancyGridKeepsGeometryAndValues) {
  he::OccupancyGrid g;
  g.geometry = geometry(3, 2);
  g.data = {-1, 0, 100, 37, -1, 5};  // row 0 (lowest y) first, as nav_msgs
  const nav_msgs::OccupancyGrid m = hr::toOccupancyGridMsg(g, "map", ros::Time(12.5));
  EXPECT_EQ(m.header.frame_id, "map");
  EXPECT_EQ(m.header.stamp, ros::Time(12.5));
  EXPECT_EQ(m.info.width, 3u);
  EXPECT_EQ(m.info.height, 2u);
  EXPECT_NEAR(m.info.resolution, 0.05, kFloatTol);
  EXPECT_DOUBLE_EQ(m.info.origin.position.x, -1.5);
  EXPECT_DOUBLE_EQ(m.info.origin.position.y, 2.25);
  EXPECT_DOUBLE_EQ(m.info.origin.orientation.w, 1.0);
  ASSERT_EQ(m.data.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(m.data[i], g.data[i]) << i;
  g.data.pop_back();
  EXPECT_THROW(hr::toOccupancyGridMsg(g, "map", ros::Time(1.0)), std::invalid_argument);
}

TEST(Conversions, ScaledLayerMapsToPercentWithUnknownCells) {
  const he::GridGeometry g = geometry(3, 2);
  cv::Mat layer(2, 3, CV_32F);
  layer.at<float>(0, 0) = 0.0f;
  layer.at<float>(0, 1) = static_cast<float>(kLn2 / 2);
  layer.at<float>(0, 2) = static_cast<float>(kLn2);
  layer.at<float>(1, 0) = std::numeric_limits<float>::quiet_NaN();
  layer.at<float>(1, 1) = -0.3f;  // clamps to 0
  layer.at<float>(1, 2) = 5.0f;   // clamps to 100 (but this cell is unknown)
  cv::Mat known(2, 3, CV_8U, cv::Scalar(1));
  known.at<std::uint8_t>(1, 2) = 0;
  const he::OccupancyGrid out = hr::scaledLayerGrid(layer, known, g, kLn2);
  EXPECT_EQ(out.at(0, 0), 0);
  EXPECT_EQ(out.at(1, 0), 50);
  EXPECT_EQ(out.at(2, 0), 100);
  EXPECT_EQ(out.at(0, 1), -1);
  EXPECT_EQ(out.at(1, 1), 0);
  EXPECT_EQ(out.at(2, 1), -1);
  // Without a mask every finite cell is known.
  EXPECT_EQ(hr::scaledLayerGrid(layer, cv::Mat(), g, kLn2).at(2, 1), 100);
  EXPECT_THROW(hr::scaledLayerGrid(layer, known, geometry(2, 2), kLn2), std::invalid_argument);
  EXPECT_THROW(hr::scaledLayerGrid(layer, known, g, 0.0), std::invalid_argument);
  EXPECT_THROW(hr::scaledLayerGrid(cv::Mat(2, 3, CV_8U), known, g, 1.0), std::invalid_argument);
}

TEST(Conversions, LaserScanFollowsRep117) {
  sensor_msgs::LaserScan m;
  m.header.stamp = ros::Time(7.25);
  m.angle_min = -1.0f;
  m.angle_increment = 0.5f;
  m.range_min = 0.1f;
  m.range_max = 10.0f;
  const float inf = std::numeric_limits<float>::infinity();
  m.ranges = {2.0f, inf, std::numeric_limits<float>::quiet_NaN(), 50.0f, -inf, 0.05f};
  const he::Pose2 T{1.0, 2.0, 0.5};
  const he::LaserScan s = hr::fromLaserScanMsg(m, T);
  EXPECT_DOUBLE_EQ(s.T_map_sensor.theta_rad, 0.5);
  EXPECT_DOUBLE_EQ(s.stamp_s, 7.25);
  EXPECT_NEAR(s.angle_min_rad, -1.0, kFloatTol);
  EXPECT_NEAR(s.range_max_m, 10.0, kFloatTol);
  ASSERT_EQ(s.ranges_m.size(), 6u);
  ASSERT_EQ(s.no_return.size(), 6u);
  EXPECT_FALSE(s.isNoReturn(0));
  EXPECT_NEAR(s.ranges_m[0], 2.0, kFloatTol);
  EXPECT_TRUE(s.isNoReturn(1));   // +inf: nothing within range
  EXPECT_NEAR(s.ranges_m[1], 10.0, kFloatTol);
  EXPECT_TRUE(std::isnan(s.ranges_m[2]));  // invalid: kept for the map to drop
  EXPECT_FALSE(s.isNoReturn(2));
  EXPECT_TRUE(s.isNoReturn(3));   // beyond range_max
  EXPECT_TRUE(std::isinf(s.ranges_m[4]) && s.ranges_m[4] < 0);
  EXPECT_FALSE(s.isNoReturn(4));
  EXPECT_NEAR(s.ranges_m[5], 0.05, kFloatTol);  // below range_min: the map drops it

  // Back to a message: no-returns are +inf again, the geometry is kept.
  const sensor_msgs::LaserScan back = hr::toLaserScanMsg(s, "laser", ros::Time(3.0));
  EXPECT_EQ(back.header.frame_id, "laser");
  EXPECT_TRUE(std::isinf(back.ranges[1]) && back.ranges[1] > 0);
  EXPECT_TRUE(std::isinf(back.ranges[3]) && back.ranges[3] > 0);
  EXPECT_FLOAT_EQ(back.ranges[0], 2.0f);
  EXPECT_NEAR(back.angle_max, -1.0 + 5 * 0.5, kFloatTol);
  EXPECT_FLOAT_EQ(back.range_max, 10.0f);
}

TEST(Conversions, PoseTransformAndTwistRoundTrip) {
  for (const double yaw : {0.0, 0.3, -2.9, 3.14159, -1.5707963}) {
    const he::Pose2 p{1.25, -3.5, yaw};
    const he::Pose2 q = hr::poseFromTransform(hr::transformFromPose(p));
    EXPECT_NEAR(q.x_m, p.x_m, kTol);
    EXPECT_NEAR(q.y_m, p.y_m, kTol);
    EXPECT_NEAR(he::wrapAngle(q.theta_rad - yaw), 0.0, 1e-9) << yaw;
  }
  const geometry_msgs::Twist t = hr::toTwist({0.4, -0.7});
  EXPECT_DOUBLE_EQ(t.linear.x, 0.4);
  EXPECT_DOUBLE_EQ(t.angular.z, -0.7);
  EXPECT_DOUBLE_EQ(t.linear.y, 0.0);
  const he::VelocityCommand c = hr::fromTwist(t);
  EXPECT_DOUBLE_EQ(c.v_mps, 0.4);
  EXPECT_DOUBLE_EQ(c.omega_radps, -0.7);
}

TEST(Conversions, PathPosesFollowThePolyline) {
  const nav_msgs::Path p = hr::toPathMsg({{0, 0}, {1, 0}, {1, 1}}, "map", ros::Time(2.0));
  ASSERT_EQ(p.poses.size(), 3u);
  EXPECT_EQ(p.poses[2].header.frame_id, "map");
  EXPECT_DOUBLE_EQ(p.poses[1].pose.position.x, 1.0);
  const auto yaw = [](const geometry_msgs::Quaternion& q) { return 2.0 * std::atan2(q.z, q.w); };
  EXPECT_NEAR(yaw(p.poses[0].pose.orientation), 0.0, kTol);
  EXPECT_NEAR(yaw(p.poses[1].pose.orientation), M_PI / 2, kTol);
  EXPECT_NEAR(yaw(p.poses[2].pose.orientation), M_PI / 2, kTol);  // the last keeps the last segment's heading
  EXPECT_TRUE(hr::toPathMsg({}, "map", ros::Time(2.0)).poses.empty());
}

// A hand-made tree: root 0; children 1, 2, 3 (arcs of 2 samples); 4 under 1 (no arc).
he::Plan treePlan() {
  auto tree = std::make_shared<he::SearchTreeSnapshot>();
  tree->nodes.resize(5);
  tree->nodes[0].pose = {0, 0, 0};
  for (int i = 1; i <= 3; ++i) {
    tree->nodes[i].parent = 0;
    tree->nodes[i].pose = {1.0, 0.5 * (i - 2), 0};
    tree->nodes[i].arc = {{0.5, 0.25 * (i - 2)}, {1.0, 0.5 * (i - 2)}};
  }
  tree->nodes[4].parent = 1;
  tree->nodes[4].pose = {2.0, -0.5, 0};
  tree->pareto_set = {1, 3};
  tree->best_trajectory = {1, 4};
  he::Plan plan;
  plan.path = {{0, 0}, {1, -0.5}, {2, -0.5}};
  plan.mode = he::PlanMode::kLocal;
  plan.tree = tree;
  return plan;
}

TEST(Conversions, TreeMarkersDrawEveryArcTheParetoSetAndTheBestTrajectory) {
  const he::Plan plan = treePlan();
  const std::vector<std::vector<he::Point2>> frontiers = {{{3, 3}, {3.1, 3}}, {{-2, 1}}};
  const visualization_msgs::MarkerArray a = hr::planMarkers(&plan, frontiers, "map", ros::Time(4.0));
  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers.front().action, Marker::DELETEALL);  // what the previous plan drew goes
  const Marker* tree = find(a, "tree");
  ASSERT_NE(tree, nullptr);
  EXPECT_EQ(tree->type, Marker::LINE_LIST);
  // Segments: 3 arcs of 2 samples (parent + 2 points = 2 segments each) + node 4 (1 segment).
  EXPECT_EQ(tree->points.size(), 2u * (3 * 2 + 1));
  EXPECT_EQ(tree->header.frame_id, "map");
  ASSERT_NE(find(a, "pareto", 0), nullptr);
  ASSERT_NE(find(a, "pareto", 1), nullptr);
  EXPECT_EQ(find(a, "pareto", 2), nullptr);
  EXPECT_DOUBLE_EQ(find(a, "pareto", 1)->points.back().y, 0.5);  // node 3's end
  const Marker* best = find(a, "best_trajectory");
  ASSERT_NE(best, nullptr);
  ASSERT_EQ(best->points.size(), 4u);  // root, node 1's two samples, node 4
  EXPECT_DOUBLE_EQ(best->points.back().x, 2.0);
  const Marker* first = find(a, "first_action");
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->points.size(), 3u);
  EXPECT_DOUBLE_EQ(first->points.back().y, -0.5);
  EXPECT_EQ(find(a, "global_path"), nullptr);  // a local plan has no global path
  ASSERT_NE(find(a, "frontiers", 0), nullptr);
  EXPECT_EQ(find(a, "frontiers", 0)->points.size(), 2u);
  EXPECT_EQ(find(a, "frontiers", 1)->points.size(), 1u);

  he::Plan global;
  global.mode = he::PlanMode::kFrontier;
  global.path = {{0, 0}, {4, 0}, {4, 4}};
  const visualization_msgs::MarkerArray g = hr::planMarkers(&global, {}, "map", ros::Time(4.0));
  ASSERT_NE(find(g, "global_path"), nullptr);
  EXPECT_EQ(find(g, "global_path")->points.size(), 3u);
  EXPECT_EQ(find(g, "tree"), nullptr);
  // No plan at all: only the DELETEALL.
  EXPECT_EQ(hr::planMarkers(nullptr, {}, "map", ros::Time(4.0)).markers.size(), 1u);
}

TEST(Conversions, FrontierCellsAreViewCellCentres) {
  const he::GridGeometry g = geometry(4, 3);
  he::FrontierSet set;
  he::Frontier f;
  f.cells = {static_cast<std::int32_t>(g.index(1, 2)), static_cast<std::int32_t>(g.index(3, 0))};
  set.frontiers.push_back(f);
  const auto cells = hr::frontierCells(set, g);
  ASSERT_EQ(cells.size(), 1u);
  ASSERT_EQ(cells[0].size(), 2u);
  EXPECT_NEAR(cells[0][0].x_m, g.cellCentre(1, 2).x_m, kTol);
  EXPECT_NEAR(cells[0][0].y_m, g.cellCentre(1, 2).y_m, kTol);
  EXPECT_NEAR(cells[0][1].x_m, g.cellCentre(3, 0).x_m, kTol);
}

TEST(Conversions, OctreeMarkersAreOneCubeListPerDepth) {
  std::vector<he::OccupancyOctree::Voxel> voxels = {
      {0.05, 0.05, 0.05, 0.1, 16}, {0.15, 0.05, 1.95, 0.1, 16}, {0.5, 0.5, 1.0, 0.2, 15}};
  const visualization_msgs::MarkerArray a = hr::octreeMarkers(voxels, "map", ros::Time(1.0), 0.0, 2.0);
  EXPECT_EQ(a.markers.size(), 17u);  // depths 0..16, the empty ones DELETE
  const Marker* d16 = find(a, "occupied_voxels", 16);
  const Marker* d15 = find(a, "occupied_voxels", 15);
  ASSERT_NE(d16, nullptr);
  ASSERT_NE(d15, nullptr);
  EXPECT_EQ(d16->type, Marker::CUBE_LIST);
  EXPECT_EQ(d16->points.size(), 2u);
  EXPECT_EQ(d16->colors.size(), 2u);
  EXPECT_DOUBLE_EQ(d16->scale.x, 0.1);
  EXPECT_DOUBLE_EQ(d15->scale.z, 0.2);
  EXPECT_EQ(find(a, "occupied_voxels", 3), nullptr);
  // Coloured by height: the floor and the top differ (octomap_server's hue ramp).
  const std_msgs::ColorRGBA lo = d16->colors[0], hi = d16->colors[1];
  EXPECT_GT(std::abs(lo.r - hi.r) + std::abs(lo.g - hi.g) + std::abs(lo.b - hi.b), 0.5f);
}

// The real path: a scan into the real-time map, the map into an octree, the octree into messages.
TEST(Conversions, OctreeOfARealMapGivesMatchingMarkersAndCloud) {
  he::RealTimeHilbertMap map;
  he::LaserScan scan;
  scan.angle_min_rad = -M_PI;
  scan.angle_increment_rad = 2 * M_PI / 360;
  scan.range_max_m = 8.0;
  for (int i = 0; i < 360; ++i) {
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    // A 6 x 4 m box room around the sensor.
    scan.ranges_m.push_back(std::min(3.0 / std::max(std::abs(std::cos(a)), 1e-9), 2.0 / std::max(std::abs(std::sin(a)), 1e-9)));
  }
  map.integrate(scan);
  he::OctreeExportConfig cfg;
  cfg.wall_height_m = 1.0;
  const he::OccupancyOctree octree = he::OccupancyOctree::fromFusedMap(map.map(), map.map().extent(), cfg);
  const auto voxels = octree.occupiedVoxels();
  ASSERT_GT(voxels.size(), 50u);
  const visualization_msgs::MarkerArray a = hr::octreeMarkers(voxels, "map", ros::Time(1.0), 0.0, 1.0);
  std::size_t drawn = 0;
  for (const Marker& m : a.markers) {
    if (m.action != Marker::ADD) continue;
    drawn += m.points.size();
    for (const auto& p : m.points) EXPECT_TRUE(octree.isOccupied(p.x, p.y, p.z));
  }
  EXPECT_EQ(drawn, voxels.size());
  const sensor_msgs::PointCloud2 cloud = hr::octreeCloud(voxels, "map", ros::Time(1.0));
  EXPECT_EQ(cloud.width * cloud.height, voxels.size());
  EXPECT_EQ(cloud.header.frame_id, "map");
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
  for (std::size_t i = 0; i < voxels.size(); ++i, ++x, ++y, ++z) {
    EXPECT_NEAR(*x, voxels[i].x_m, kFloatTol * 10);
    EXPECT_NEAR(*y, voxels[i].y_m, kFloatTol * 10);
    EXPECT_NEAR(*z, voxels[i].z_m, kFloatTol * 10);
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
