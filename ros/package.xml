<?xml version="1.0"?>
<package format="2">
  <name>hilbert_explorer_ros</name>
  <version>0.1.0</version>
  <description>
    ROS 1 nodes over the hilbert_explorer core library: the real-time Bayesian Hilbert map explorer
    (Pareto MCTS and frontier planners), the 2D simulator as a node, a CARMEN log replay, OccupancyGrid,
    marker and OctoMap (voxel markers, PointCloud2, .bt) outputs, launch files and an rviz config.
  </description>
  <maintainer email="dev@hilbert-explorer.invalid">hilbert_explorer developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <!-- The core library (find_package(hilbert_explorer)), installed from the repository root; it
       brings Eigen, OpenCV, yaml-cpp, FCL, OctoMap and nlohmann_json (the nodes' reports use the
       last directly, through the core's public dependency). Not a catkin package. -->
  <build_depend>liboctomap-dev</build_depend>

  <exec_depend>rviz</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
