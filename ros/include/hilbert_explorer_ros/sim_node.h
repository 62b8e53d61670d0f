#pragma once
/// \file sim_node.h
/// sim_node: the core simulator (hilbert_explorer/sim/simulation.h) as a ROS node: a unicycle robot
/// with a 2D laser in a map read from a map_server YAML or an image.
///
/// Every 1 / realtime_factor x `sim.dt_s` wall seconds it steps the simulation under the newest
/// `cmd_vel` (zero when older than cmd_timeout_s simulated seconds) and publishes, stamped with the
/// simulated time (1 s + simulation time, so that no stamp is zero):
///   /clock (rosgraph_msgs/Clock; when publish_clock: run the other nodes with /use_sim_time true),
///   tf odom -> base_link (the true pose: the simulator has no odometry drift), odom
///   (nav_msgs/Odometry), scan (sensor_msgs/LaserScan in laser_frame, at sim.scan_rate_hz),
///   coverage (std_msgs/Float64: ground-truth coverage of the explorable area, 0..1) and
///   path_length (std_msgs/Float64, metres) at coverage_rate_hz,
///   and once, latched: tf_static map -> odom (identity) and base_link -> laser_frame, and
///   ground_truth_map (nav_msgs/OccupancyGrid of the map as loaded: 100 solid, 0 free, -1 unknown).
/// Subscribes cmd_vel (geometry_msgs/Twist: linear.x, angular.z; clamped to the robot's limits).
/// The first step waits (up to 10 wall seconds) for a subscriber of `scan`, so a mission started by
/// one launch file begins when the explorer listens, as the CLI's does at once.
/// With lockstep it runs hilbert-explore's loop through ROS: after publishing step k it publishes
/// sim_step (std_msgs/Header: seq k, the step's stamp, frame_id = laser_frame if the step took a
/// scan, else empty) and steps again only under the answer to that step: sim_step_answer
/// (geometry_msgs/TwistStamped stamped with the step's stamp; explorer_node with ~lockstep).
/// cmd_vel is then not used. An answer that has not come within kLockstepResendS wall seconds
/// has its step published again (a lost message costs that, not a step under the wrong command);
/// after lockstep_timeout_s it warns and steps under the previous command. The summary counts both.
/// With summary_path set it keeps a JSON summary there (coverage, path length, path and time to
/// 90 / 95 / 99 % coverage, collisions), rewritten at every coverage update.

#include <memory>
#include <optional>

#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <std_msgs/Header.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mission/coverage_milestones.h"
#include "hilbert_explorer/sim/simulation.h"
#include "hilbert_explorer_ros/params.h"

namespace hilbert_explorer_ros {

class SimNode {
 public:
  /// Reads the parameters and the map (throws ParamError / std::runtime_error naming them).
  SimNode(ros::NodeHandle nh, ros::NodeHandle pnh);

 private:
  void onCmd(const geometry_msgs::Twist::ConstPtr& msg);
  void onAnswer(const geometry_msgs::TwistStamped::ConstPtr& msg);
  void onTimer(const ros::WallTimerEvent&);
  void publishState(bool with_scan_of_step, const std::optional<hilbert_explorer::LaserScan>& scan);
  void publishCoverage(const ros::Time& stamp);
  void writeSummary() const;
  ros::Time stampOf(double sim_time_s) const;

  SimNodeConfig config_;
  ros::NodeHandle nh_, pnh_;
  hilbert_explorer::LoadedMap loaded_;
  std::shared_ptr<const hilbert_explorer::GroundTruthGrid> world_;
  hilbert_explorer::Simulation sim_;
  ros::Subscriber cmd_sub_, answer_sub_;
  ros::Publisher scan_pub_, odom_pub_, map_pub_, coverage_pub_, path_pub_, clock_pub_, step_pub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::WallTimer timer_;
  ros::WallTime created_;
  bool started_ = false;
  hilbert_explorer::VelocityCommand cmd_;
  double cmd_time_s_ = -1e300;  ///< simulated time of the newest cmd_vel
  double next_coverage_s_ = 0.0;
  // lockstep: the step waiting for its answer
  std::size_t steps_published_ = 0;
  std_msgs::Header step_;
  bool answered_ = true;
  ros::WallTime step_published_at_, step_resent_at_;
  std::size_t lockstep_resends_ = 0, lockstep_timeouts_ = 0, lockstep_stray_answers_ = 0;
  hilbert_explorer::CoverageMilestones milestones_;  ///< as a mission records them (coverage_milestones.h)
};

}  // namespace hilbert_explorer_ros
