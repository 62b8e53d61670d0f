#include "hilbert_explorer_ros/explorer_node.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nav_msgs/OccupancyGrid.h>
#include <std_msgs/String.h>
#include <tf2/exceptions.h>

#include "hilbert_explorer/explore/planners.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/mapping/occupancy_octree.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer_ros/conversions.h"

namespace hilbert_explorer_ros {
namespace {

constexpr double kLn2 = 0.69314718055994530942;  // entropy of an unknown cell, nats: the grid's 100
constexpr double kTfRetryS = 0.005;              // wall seconds between tf look-ups of a waiting scan
constexpr double kWarnPeriodS = 5.0;             // throttled warnings, at most one per this many seconds

double msBetween(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

std::chrono::steady_clock::duration periodOf(double hz) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(1.0 / hz));
}

// The library's quantile (stats.h: interpolated, as summary.json's), 0 when nothing was timed
// (the report stays valid JSON).
double quantile(const std::vector<double>& v, double q) { return hilbert_explorer::quantileOr(v, q, 0.0); }

// Why a scan message cannot be used, or "" when it can.
std::string invalidReason(const sensor_msgs::LaserScan& m) {
  if (m.header.frame_id.empty()) return "no header.frame_id";
  if (m.ranges.empty()) return "no ranges";
  if (!std::isfinite(m.angle_min) || !std::isfinite(m.angle_increment) || m.angle_increment == 0.0f) {
    return "angle_min / angle_increment not finite or zero";
  }
  if (m.header.stamp.isZero()) return "zero stamp";
  return "";
}

}  // namespace

ExplorerNode::ExplorerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(readExplorerNodeConfig(pnh)),
      nh_(nh),
      pnh_(pnh),
      tf_listener_(tf_buffer_),
      explorer_(config_.mission.explorer,
                hilbert_explorer::makePlanner(config_.mission.planner, config_.mission.planners,
                                              config_.mission.explorer.limits)) {
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  entropy_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map_entropy", 1, true);
  fd_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map_frontier_dynamics", 1, true);
  if (config_.explore) cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  if (config_.lockstep) answer_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("sim_step_answer", 10);
  path_pub_ = pnh_.advertise<nav_msgs::Path>("plan", 1, true);
  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  voxels_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("octomap_voxels", 1, true);
  cloud_pub_ = pnh_.advertise<sensor_msgs::PointCloud2>("octomap_cloud", 1, true);
  status_pub_ = pnh_.advertise<std_msgs::String>("status", 1, true);
  ros::AdvertiseServiceOptions save = ros::AdvertiseServiceOptions::create<std_srvs::Trigger>(
      "save_octomap",
      [this](std_srvs::Trigger::Request& req, std_srvs::Trigger::Response& res) { return onSaveOctomap(req, res); },
      ros::VoidConstPtr(), &service_queue_);
  save_srv_ = pnh_.advertiseService(save);
  service_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &service_queue_);
  service_spinner_->start();
  // Scans are small and the worker keeps only the newest: a short queue is enough.
  scan_sub_ = nh_.subscribe("scan", 5, &ExplorerNode::onScan, this, ros::TransportHints().tcpNoDelay());
  if (config_.lockstep) step_sub_ = nh_.subscribe("sim_step", 100, &ExplorerNode::onStep, this, ros::TransportHints().tcpNoDelay());
  setStatus("waiting");
  next_octomap_ = SteadyClock::now();
  worker_ = std::thread([this] { config_.lockstep ? lockstepLoop() : workerLoop(); });
  publisher_ = std::thread([this] { publisherLoop(); });
  ROS_INFO("explorer_node: planner %s, %s, frames %s <- %s, laser range %.1f m, robot radius %.2f m",
           config_.mission.planner.c_str(), config_.explore ? "exploring" : "mapping only",
           config_.frames.map_frame.c_str(), config_.frames.base_frame.c_str(),
           config_.mission.explorer.map.training.max_range_m, config_.mission.explorer.view.robot_radius_m);
}

ExplorerNode::~ExplorerNode() {
  service_spinner_->stop();
  {
    std::lock_guard<std::mutex> lk(scan_mutex_);
    running_ = false;
  }
  scan_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  {
    std::lock_guard<std::mutex> lk(pub_mutex_);
    pub_running_ = false;
  }
  pub_cv_.notify_all();
  if (publisher_.joinable()) publisher_.join();
  const ScanCounts& c = counts_;
  ROS_INFO("explorer_node: %zu scans received, %zu integrated, %zu skipped by the motion rule; dropped: %zu superseded, "
           "%zu out of order, %zu invalid, %zu without tf, %zu stale, %zu refused by the map",
           c.received, c.integrated, c.skipped_by_motion_rule, c.superseded, c.out_of_order, c.invalid, c.no_tf, c.stale,
           c.refused_by_map);
  ROS_INFO("explorer_node: scan latency (callback -> %s) median %.2f ms, p99 %.2f ms, max %.2f ms over %zu scans; "
           "%zu planning cycles",
           config_.explore ? "cmd_vel" : "integrated", quantile(latency_ms_, 0.5), quantile(latency_ms_, 0.99),
           quantile(latency_ms_, 1.0), latency_ms_.size(), explorer_.cycles().size());
  if (!config_.stats_path.empty()) {
    try {
      writeStats();
    } catch (const std::exception& e) {
      ROS_ERROR("explorer_node: %s", e.what());
    }
  }
}

void ExplorerNode::onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
  const auto received = SteadyClock::now();
  std::lock_guard<std::mutex> lk(scan_mutex_);
  ++counts_.received;
  const std::string why = invalidReason(*msg);
  if (!why.empty()) {
    ++counts_.invalid;
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: scan dropped: %s", why.c_str());
    return;
  }
  if (!last_stamp_.isZero() && msg->header.stamp <= last_stamp_) {
    ++counts_.out_of_order;
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: scan at %.3f s dropped: not after the previous one (%.3f s)",
                      msg->header.stamp.toSec(), last_stamp_.toSec());
    return;
  }
  const int beams = static_cast<int>(msg->ranges.size());
  if (last_beams_ >= 0 && beams != last_beams_) {
    ++counts_.beam_count_changes;
    ROS_WARN("explorer_node: the scan's beam count changed from %d to %d (used as it is)", last_beams_, beams);
  }
  last_beams_ = beams;
  last_stamp_ = msg->header.stamp;
  if (pending_) ++counts_.superseded;
  pending_ = PendingScan{msg, received};
  scan_cv_.notify_one();
}

ExplorerNode::ScanOutcome ExplorerNode::processScan(const PendingScan& scan) {
  const sensor_msgs::LaserScan& m = *scan.msg;
  geometry_msgs::TransformStamped T;
  try {
    T = tf_buffer_.lookupTransform(config_.frames.map_frame, m.header.frame_id, m.header.stamp);
  } catch (const tf2::TransformException& e) {
    if (msBetween(scan.received, SteadyClock::now()) < 1e3 * config_.tf_timeout_s) return ScanOutcome::kRetry;
    std::lock_guard<std::mutex> lk(scan_mutex_);
    ++counts_.no_tf;
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: no transform %s <- %s at the scan's stamp %.3f s (scan dropped): %s",
                      config_.frames.map_frame.c_str(), m.header.frame_id.c_str(), m.header.stamp.toSec(), e.what());
    return ScanOutcome::kDropped;
  }
  const double age_s = (ros::Time::now() - m.header.stamp).toSec();
  if (age_s > config_.max_scan_age_s) {
    std::lock_guard<std::mutex> lk(scan_mutex_);
    ++counts_.stale;
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: scan %.2f s old dropped as stale (max_scan_age_s %.2f)", age_s,
                      config_.max_scan_age_s);
    return ScanOutcome::kDropped;
  }
  try {
    const bool integrated = explorer_.addScan(fromLaserScanMsg(m, poseFromTransform(T.transform)));
    std::lock_guard<std::mutex> lk(scan_mutex_);
    ++(integrated ? counts_.integrated : counts_.skipped_by_motion_rule);
    return integrated ? ScanOutcome::kIntegrated : ScanOutcome::kSkipped;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lk(scan_mutex_);
    ++counts_.refused_by_map;
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: scan refused by the map: %s", e.what());
    return ScanOutcome::kDropped;
  }
}

bool ExplorerNode::controlStep(const ros::Time& pose_stamp, double time_s, geometry_msgs::Twist* cmd_out) {
  if (explorer_.counters().scans_integrated == 0) return false;  // nothing mapped yet: nothing to plan on
  geometry_msgs::TransformStamped T;
  try {
    // Wait for the pose at `pose_stamp` in wall time: tf2's own timeout sleeps in ROS time, which
    // under a lockstep simulator's /clock stands still until this step is answered (the lookup
    // then hung until the simulator gave up on the step and stepped under the old command).
    if (!pose_stamp.isZero()) {
      const auto give_up = SteadyClock::now() + periodOf(1.0 / config_.tf_timeout_s);
      while (!tf_buffer_.canTransform(config_.frames.map_frame, config_.frames.base_frame, pose_stamp) &&
             SteadyClock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    T = tf_buffer_.lookupTransform(config_.frames.map_frame, config_.frames.base_frame, pose_stamp);
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: no transform %s <- %s yet (no command sent): %s",
                      config_.frames.map_frame.c_str(), config_.frames.base_frame.c_str(), e.what());
    return false;
  }
  // The explorer's clock must not run backwards (a restarted /clock or a jump): hold it.
  const double t = std::max(last_update_s_, time_s);
  last_update_s_ = t;
  const hilbert_explorer::Pose2 pose = poseFromTransform(T.transform);
  const hilbert_explorer::VelocityCommand cmd = explorer_.update(pose, t);
  cmd_pub_.publish(toTwist(cmd));
  if (cmd_out != nullptr) *cmd_out = toTwist(cmd);
  if (explorer_.cycles().size() != cycles_published_) {
    cycles_published_ = explorer_.cycles().size();
    cycle_poses_.push_back(pose);
    plan_ms_.push_back(explorer_.cycles().back().plan_ms + explorer_.cycles().back().view_ms);
    PlanSnapshot snap;
    snap.stamp = ros::Time::now();
    if (const hilbert_explorer::Plan* p = explorer_.currentPlan()) snap.plan = *p;
    if (explorer_.lastFrontiers() != nullptr && explorer_.lastView() != nullptr) {
      snap.frontiers = frontierCells(*explorer_.lastFrontiers(), explorer_.lastView()->geometry());
    }
    {
      std::lock_guard<std::mutex> lk(pub_mutex_);
      plan_job_ = std::move(snap);
    }
    pub_cv_.notify_one();
  }
  if (explorer_.finished() && !finished_reported_) {
    finished_reported_ = true;
    ROS_INFO("explorer_node: exploration finished (%s) after %zu planning cycles; mapping goes on",
             explorer_.stopReason().c_str(), explorer_.cycles().size());
    setStatus("finished: " + explorer_.stopReason());
  } else if (!finished_reported_ && status_ != "exploring") {
    setStatus("exploring");
  }
  return true;
}

void ExplorerNode::postMapSnapshot() {
  if (explorer_.counters().scans_integrated == 0) return;
  MapSnapshot snap;
  snap.stamp = ros::Time::now();
  const hilbert_explorer::FusedMap& map = explorer_.map().map();
  snap.extent = map.extent();
  snap.map = std::make_shared<const hilbert_explorer::FusedMap>(map);
  snap.fd_memory = explorer_.frontierMemory().window(snap.extent);
  {
    std::lock_guard<std::mutex> lk(latest_mutex_);
    latest_map_ = snap.map;
  }
  {
    std::lock_guard<std::mutex> lk(pub_mutex_);
    map_job_ = std::move(snap);
  }
  pub_cv_.notify_one();
}

void ExplorerNode::workerLoop() {
  const auto control_period = periodOf(config_.control_rate_hz);
  const auto map_period = periodOf(config_.map_publish_rate_hz);
  auto next_control = SteadyClock::now();
  auto next_map = SteadyClock::now();
  std::optional<PendingScan> waiting;  // a scan whose tf has not arrived yet
  if (!config_.explore) setStatus("mapping");
  while (true) {
    std::optional<PendingScan> scan;
    {
      std::unique_lock<std::mutex> lk(scan_mutex_);
      auto wake = next_control;
      if (waiting) wake = std::min(wake, SteadyClock::now() + periodOf(1.0 / kTfRetryS));
      scan_cv_.wait_until(lk, wake, [&] { return !running_ || pending_.has_value(); });
      if (!running_) break;
      if (pending_) {
        if (waiting) ++counts_.superseded;  // a newer scan replaces the one waiting for its tf
        scan = std::move(pending_);
        pending_.reset();
        waiting.reset();
      } else if (waiting) {
        scan = std::move(waiting);
        waiting.reset();
      }
    }
    bool handled = false;
    if (scan) {
      const ScanOutcome out = processScan(*scan);
      if (out == ScanOutcome::kRetry) {
        waiting = std::move(scan);
        scan.reset();
      } else {
        handled = out != ScanOutcome::kDropped;
      }
    }
    const auto now = SteadyClock::now();
    if (config_.explore && (handled || now >= next_control)) {
      controlStep(ros::Time(0), ros::Time::now().toSec());
      next_control = SteadyClock::now() + control_period;
    } else if (now >= next_control) {
      next_control = now + control_period;
    }
    afterStep(handled ? &*scan : nullptr, map_period, next_map);
  }
}

void ExplorerNode::onStep(const std_msgs::Header::ConstPtr& step) {
  std::lock_guard<std::mutex> lk(scan_mutex_);
  ++steps_received_;
  steps_.push_back(*step);
  scan_cv_.notify_one();
}

void ExplorerNode::afterStep(const PendingScan* handled, SteadyClock::duration map_period,
                             SteadyClock::time_point& next_map) {
  if (handled) {
    const double ms = msBetween(handled->received, SteadyClock::now());
    std::lock_guard<std::mutex> lk(scan_mutex_);
    latency_ms_.push_back(ms);
  }
  if (SteadyClock::now() >= next_map) {
    postMapSnapshot();
    next_map = SteadyClock::now() + map_period;
  }
}

void ExplorerNode::lockstepLoop() {
  const auto map_period = periodOf(config_.map_publish_rate_hz);
  const auto tf_wait = periodOf(1.0 / config_.tf_timeout_s);
  auto next_map = SteadyClock::now();
  std::optional<geometry_msgs::TwistStamped> answer;  // the answer to the newest step answered
  while (true) {
    std_msgs::Header step;
    std::optional<PendingScan> scan;
    {
      std::unique_lock<std::mutex> lk(scan_mutex_);
      scan_cv_.wait(lk, [&] { return !running_ || !steps_.empty(); });
      if (!running_) break;
      step = steps_.front();
      steps_.pop_front();
      if (answer && step.stamp <= answer->header.stamp) {
        // A step published again: its answer was lost (or is late). The same answer again; the
        // explorer does not run twice for one step.
        ++steps_repeated_;
        if (step.stamp == answer->header.stamp) answer_pub_.publish(*answer);
        continue;
      }
      if (!step.frame_id.empty()) {
        // This step took a scan: it may arrive after the step message (another connection).
        const auto has_scan = [&] { return !running_ || (pending_ && pending_->msg->header.stamp >= step.stamp); };
        if (!scan_cv_.wait_until(lk, SteadyClock::now() + tf_wait, has_scan)) {
          ROS_WARN_THROTTLE(kWarnPeriodS, "explorer_node: lockstep: no scan for the step at %.3f s", step.stamp.toSec());
        }
        if (!running_) break;
        if (pending_ && pending_->msg->header.stamp >= step.stamp) {
          scan = std::move(pending_);
          pending_.reset();
        }
      }
    }
    if (scan) {
      const auto give_up = scan->received + tf_wait;
      while (processScan(*scan) == ScanOutcome::kRetry && SteadyClock::now() < give_up) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    }
    // Every step gets exactly one answer (the simulator steps under it).
    geometry_msgs::TwistStamped a;
    a.header.stamp = step.stamp;
    if (!controlStep(step.stamp, step.stamp.toSec(), &a.twist)) {
      a.twist = geometry_msgs::Twist();
      cmd_pub_.publish(a.twist);
    }
    answer_pub_.publish(a);
    answer = a;
    afterStep(scan ? &*scan : nullptr, map_period, next_map);
  }
}

void ExplorerNode::publisherLoop() {
  while (true) {
    std::optional<MapSnapshot> map_job;
    std::optional<PlanSnapshot> plan_job;
    {
      std::unique_lock<std::mutex> lk(pub_mutex_);
      pub_cv_.wait(lk, [&] { return !pub_running_ || map_job_ || plan_job_; });
      if (!pub_running_) break;
      map_job.swap(map_job_);
      plan_job.swap(plan_job_);
    }
    try {
      if (plan_job) {
        const hilbert_explorer::Plan* plan = plan_job->plan ? &*plan_job->plan : nullptr;
        path_pub_.publish(toPathMsg(plan ? plan->path : std::vector<hilbert_explorer::Point2>{}, config_.frames.map_frame,
                                    plan_job->stamp));
        markers_pub_.publish(planMarkers(plan, plan_job->frontiers, config_.frames.map_frame, plan_job->stamp));
      }
      if (map_job) {
        publishMaps(*map_job);
        if (config_.octomap_publish_rate_hz > 0.0 && SteadyClock::now() >= next_octomap_) {
          publishOctomap(*map_job);
          next_octomap_ = SteadyClock::now() + periodOf(config_.octomap_publish_rate_hz);
        }
      }
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(kWarnPeriodS, "explorer_node: publishing failed: %s", e.what());
    }
  }
}

void ExplorerNode::publishMaps(const MapSnapshot& snap) {
  const std::string& frame = config_.frames.map_frame;
  map_pub_.publish(toOccupancyGridMsg(snap.map->toOccupancyGrid(snap.extent, config_.grid), frame, snap.stamp));
  if (entropy_pub_.getNumSubscribers() == 0 && fd_pub_.getNumSubscribers() == 0) return;
  const hilbert_explorer::FusedMapWindow w = snap.map->window(snap.extent);
  entropy_pub_.publish(toOccupancyGridMsg(scaledLayerGrid(w.entropy, w.predicted, snap.extent, kLn2), frame, snap.stamp));
  fd_pub_.publish(toOccupancyGridMsg(scaledLayerGrid(snap.fd_memory, w.predicted, snap.extent, config_.fd_display_max),
                                     frame, snap.stamp));
}

void ExplorerNode::publishOctomap(const MapSnapshot& snap) {
  if (voxels_pub_.getNumSubscribers() == 0 && cloud_pub_.getNumSubscribers() == 0) return;
  const auto octree = hilbert_explorer::OccupancyOctree::fromFusedMap(*snap.map, snap.extent, config_.octomap);
  const auto voxels = octree.occupiedVoxels();
  const double z0 = config_.octomap.z_min_m;
  voxels_pub_.publish(octreeMarkers(voxels, config_.frames.map_frame, snap.stamp, z0, z0 + config_.octomap.wall_height_m));
  cloud_pub_.publish(octreeCloud(voxels, config_.frames.map_frame, snap.stamp));
}

bool ExplorerNode::onSaveOctomap(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::shared_ptr<const hilbert_explorer::FusedMap> map;
  {
    std::lock_guard<std::mutex> lk(latest_mutex_);
    map = latest_map_;
  }
  if (!map) {
    res.success = false;
    res.message = "no map yet (no scan integrated)";
    return true;
  }
  try {
    const auto octree = hilbert_explorer::OccupancyOctree::fromFusedMap(*map, map->extent(), config_.octomap);
    const std::string path = std::filesystem::absolute(config_.octomap_path).string();
    octree.writeBinary(path);
    res.success = true;
    res.message = path;
    ROS_INFO("explorer_node: wrote the OctoMap (%zu occupied voxels) to %s", octree.occupiedVoxels().size(), path.c_str());
  } catch (const std::exception& e) {
    res.success = false;
    res.message = e.what();
  }
  return true;
}

void ExplorerNode::setStatus(const std::string& status) {
  status_ = status;
  std_msgs::String msg;
  msg.data = status;
  status_pub_.publish(msg);
}

void ExplorerNode::writeStats() const {
  const ScanCounts& c = counts_;
  nlohmann::json j;
  j["planner"] = config_.mission.planner;
  j["explore"] = config_.explore;
  j["scans_received"] = c.received;
  j["scans_integrated"] = c.integrated;
  j["scans_skipped_by_motion_rule"] = c.skipped_by_motion_rule;
  j["scans_superseded"] = c.superseded;
  j["scans_out_of_order"] = c.out_of_order;
  j["scans_invalid"] = c.invalid;
  j["scans_without_tf"] = c.no_tf;
  j["scans_stale"] = c.stale;
  j["lockstep_steps"] = steps_received_;
  j["lockstep_steps_repeated"] = steps_repeated_;
  j["latency_ms"] = {{"count", latency_ms_.size()},
                     {"median", quantile(latency_ms_, 0.5)},
                     {"p90", quantile(latency_ms_, 0.9)},
                     {"p99", quantile(latency_ms_, 0.99)},
                     {"max", quantile(latency_ms_, 1.0)}};
  j["cycles"] = explorer_.cycles().size();
  j["cycle_ms"] = {{"median", quantile(plan_ms_, 0.5)}, {"p99", quantile(plan_ms_, 0.99)}, {"max", quantile(plan_ms_, 1.0)}};
  j["finished"] = explorer_.finished();
  j["stop_reason"] = explorer_.stopReason();
  // One entry per planning cycle: the explorer's time, the pose it planned from, what it decided.
  const auto& cycles = explorer_.cycles();
  nlohmann::json log = nlohmann::json::array();
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const hilbert_explorer::Pose2 p = i < cycle_poses_.size() ? cycle_poses_[i] : hilbert_explorer::Pose2{};
    log.push_back({{"time_s", cycles[i].time_s}, {"x_m", p.x_m}, {"y_m", p.y_m}, {"theta_rad", p.theta_rad},
                   {"scans", cycles[i].scans}, {"decision", he::toString(cycles[i].decision)}, {"frontiers", cycles[i].frontiers}});
  }
  j["cycle_log"] = log;
  hilbert_explorer::writeFileAtomic(config_.stats_path, j.dump(2) + "\n");
}

}  // namespace hilbert_explorer_ros
