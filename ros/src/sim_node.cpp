#include "hilbert_explorer_ros/sim_node.h"

#include <cmath>

#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Float64.h>
#include <std_msgs/Header.h>

#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/mission/report.h"
#include "hilbert_explorer_ros/conversions.h"

namespace hilbert_explorer_ros {
namespace {

namespace he = hilbert_explorer;

constexpr double kClockStartS = 1.0;       // simulated time 0 is ROS time 1 s (a zero stamp means "latest" in tf)
constexpr double kWaitForListenerS = 10.0;  // wall seconds the first step waits for a scan subscriber
constexpr double kLockstepResendS = 0.5;    // lockstep: wall seconds before an unanswered step is published again

he::LoadedMap loadOrThrow(const SimNodeConfig& c) {
  he::MapImageOptions options;
  options.resolution_m = c.image_resolution_m;
  try {
    return he::loadMap(c.map_path, options);
  } catch (const std::exception& e) {
    throw ParamError(std::string("sim_node: cannot load ~map: ") + e.what());
  }
}

geometry_msgs::TransformStamped stamped(const he::Pose2& pose, const std::string& parent, const std::string& child,
                                        const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform = transformFromPose(pose);
  return t;
}

}  // namespace

SimNode::SimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(readSimNodeConfig(pnh)),
      nh_(nh),
      pnh_(pnh),
      loaded_(loadOrThrow(config_)),
      world_(std::make_shared<const he::GroundTruthGrid>(loaded_)),
      sim_(world_, [&] {
        try {
          return he::resolveStartPose(*world_, config_.start, config_.mission.sim.robot.radius_m);
        } catch (const std::exception& e) {
          throw ParamError(std::string("sim_node: bad ~start: ") + e.what());
        }
      }(),
           config_.mission.sim) {
  scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 5);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 5);
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("ground_truth_map", 1, true);
  coverage_pub_ = nh_.advertise<std_msgs::Float64>("coverage", 1, true);
  path_pub_ = nh_.advertise<std_msgs::Float64>("path_length", 1, true);
  if (config_.publish_clock) clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 1);
  if (config_.lockstep) step_pub_ = nh_.advertise<std_msgs::Header>("sim_step", 10);
  cmd_sub_ = nh_.subscribe("cmd_vel", 1, &SimNode::onCmd, this, ros::TransportHints().tcpNoDelay());
  if (config_.lockstep) {
    answer_sub_ = nh_.subscribe("sim_step_answer", 10, &SimNode::onAnswer, this, ros::TransportHints().tcpNoDelay());
  }

  const ros::Time t0 = stampOf(0.0);
  nav_msgs::OccupancyGrid gt = toOccupancyGridMsg(loaded_, config_.frames.map_frame, t0);
  gt.info.origin.orientation.z = std::sin(0.5 * loaded_.origin_yaw_rad);
  gt.info.origin.orientation.w = std::cos(0.5 * loaded_.origin_yaw_rad);
  map_pub_.publish(gt);
  static_tf_.sendTransform(std::vector<geometry_msgs::TransformStamped>{
      stamped({}, config_.frames.map_frame, config_.frames.odom_frame, t0),
      stamped(config_.mission.sim.T_base_sensor, config_.frames.base_frame, config_.laser_frame, t0)});
  created_ = ros::WallTime::now();
  timer_ = nh_.createWallTimer(ros::WallDuration(config_.mission.sim.dt_s / config_.realtime_factor), &SimNode::onTimer, this);
  const he::Pose2 s = sim_.pose();
  ROS_INFO("sim_node: %s, %d x %d cells of %.3f m, start (%.2f, %.2f, %.2f), explorable %.1f m^2, %g x real time%s",
           config_.map_path.c_str(), loaded_.geometry.size_x, loaded_.geometry.size_y, loaded_.geometry.resolution_m, s.x_m,
           s.y_m, s.theta_rad, sim_.explorableArea().explorable_area_m2, config_.realtime_factor,
           config_.publish_clock ? ", driving /clock" : "");
  for (const std::string& w : sim_.explorableArea().warnings) ROS_WARN("sim_node: %s", w.c_str());
}

ros::Time SimNode::stampOf(double sim_time_s) const {
  if (!config_.publish_clock) return ros::Time::now();
  return ros::Time(kClockStartS + sim_time_s);
}

void SimNode::onCmd(const geometry_msgs::Twist::ConstPtr& msg) {
  const he::VelocityCommand c = fromTwist(*msg);
  if (!std::isfinite(c.v_mps) || !std::isfinite(c.omega_radps)) {
    ROS_WARN_THROTTLE(5.0, "sim_node: non-finite cmd_vel ignored");
    return;
  }
  if (config_.lockstep) return;  // lockstep steps under sim_step_answer only
  cmd_ = c;
  cmd_time_s_ = sim_.timeS();
}

void SimNode::onAnswer(const geometry_msgs::TwistStamped::ConstPtr& msg) {
  const he::VelocityCommand c = fromTwist(msg->twist);
  // Only the answer to the step waiting now; a repeated or late answer to an earlier step is stray.
  if (answered_ || msg->header.stamp != step_.stamp || !std::isfinite(c.v_mps) || !std::isfinite(c.omega_radps)) {
    ++lockstep_stray_answers_;
    return;
  }
  cmd_ = c;
  cmd_time_s_ = sim_.timeS();
  answered_ = true;
}

void SimNode::onTimer(const ros::WallTimerEvent&) {
  if (!started_) {
    if (config_.publish_clock) {
      rosgraph_msgs::Clock clock;
      clock.clock = stampOf(0.0);
      clock_pub_.publish(clock);
    }
    const bool listener = scan_pub_.getNumSubscribers() > 0 && (!config_.lockstep || step_pub_.getNumSubscribers() > 0);
    if (!listener && (ros::WallTime::now() - created_).toSec() < kWaitForListenerS) return;
    started_ = true;
    publishState(true, sim_.scan());
    return;
  }
  if (config_.lockstep && !answered_) {
    const ros::WallTime now = ros::WallTime::now();
    if ((now - step_published_at_).toSec() < config_.lockstep_timeout_s) {
      if ((now - step_resent_at_).toSec() >= kLockstepResendS) {
        step_pub_.publish(step_);  // the step or its answer was lost: ask again
        step_resent_at_ = now;
        ++lockstep_resends_;
      }
      return;
    }
    ++lockstep_timeouts_;
    ROS_WARN_THROTTLE(10.0, "sim_node: lockstep: no answer for the step at %.2f s within %.1f s; going on",
                      sim_.timeS(), config_.lockstep_timeout_s);
    answered_ = true;
  }
  const bool fresh = config_.lockstep || sim_.timeS() - cmd_time_s_ <= config_.cmd_timeout_s;
  const he::Simulation::StepResult r = sim_.step(fresh ? cmd_ : he::VelocityCommand{});
  publishState(r.scan.has_value(), r.scan);
}

void SimNode::publishState(bool with_scan, const std::optional<he::LaserScan>& scan) {
  const ros::Time stamp = stampOf(sim_.timeS());
  if (config_.publish_clock) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  tf_.sendTransform(stamped(sim_.pose(), config_.frames.odom_frame, config_.frames.base_frame, stamp));
  nav_msgs::Odometry odom;
  odom.header.stamp = stamp;
  odom.header.frame_id = config_.frames.odom_frame;
  odom.child_frame_id = config_.frames.base_frame;
  const geometry_msgs::Transform t = transformFromPose(sim_.pose());
  odom.pose.pose.position.x = t.translation.x;
  odom.pose.pose.position.y = t.translation.y;
  odom.pose.pose.orientation = t.rotation;
  const bool fresh = config_.lockstep || sim_.timeS() - cmd_time_s_ <= config_.cmd_timeout_s;
  odom.twist.twist = toTwist(sim_.robot().clamp(fresh ? cmd_ : he::VelocityCommand{}));
  odom_pub_.publish(odom);
  if (with_scan && scan) scan_pub_.publish(toLaserScanMsg(*scan, config_.laser_frame, stampOf(scan->stamp_s)));
  if (config_.lockstep) {
    step_.seq = static_cast<std::uint32_t>(steps_published_);
    step_.stamp = stamp;
    step_.frame_id = with_scan && scan ? config_.laser_frame : "";
    answered_ = false;
    step_pub_.publish(step_);
    ++steps_published_;
    step_published_at_ = step_resent_at_ = ros::WallTime::now();
  }

  milestones_.observe(sim_.coverageFraction(), sim_.pathLengthM(), sim_.timeS());
  if (sim_.timeS() >= next_coverage_s_) {
    publishCoverage(stamp);
    next_coverage_s_ = sim_.timeS() + 1.0 / config_.coverage_rate_hz;
  }
}

void SimNode::publishCoverage(const ros::Time&) {
  std_msgs::Float64 m;
  m.data = sim_.coverageFraction();
  coverage_pub_.publish(m);
  m.data = sim_.pathLengthM();
  path_pub_.publish(m);
  if (config_.summary_path.empty()) return;
  try {
    writeSummary();
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(10.0, "sim_node: %s", e.what());
  }
}

void SimNode::writeSummary() const {
  nlohmann::json j;
  j["map"] = config_.map_path;
  j["seed"] = config_.mission.seed;
  j["time_s"] = sim_.timeS();
  j["coverage"] = sim_.coverageFraction();
  j["path_m"] = sim_.pathLengthM();
  j["collisions"] = sim_.collisionCount();
  j["scans"] = sim_.scanCount();
  j["explorable_m2"] = sim_.explorableArea().explorable_area_m2;
  he::addMilestones(milestones_, j);
  j["steps"] = sim_.steps();
  j["lockstep_resends"] = lockstep_resends_;
  j["lockstep_timeouts"] = lockstep_timeouts_;
  j["lockstep_stray_answers"] = lockstep_stray_answers_;
  j["wall_time_s"] = (ros::WallTime::now() - created_).toSec();
  he::writeFileAtomic(config_.summary_path, j.dump(2) + "\n");
}

}  // namespace hilbert_explorer_ros
