#include "hilbert_explorer/explore/explorer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/grid_traversal.h"

#include <opencv2/imgproc.hpp>

namespace hilbert_explorer {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
// CPU time of the calling thread: a cycle's cost on one core, whatever else the machine runs.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double distance(const Point2& a, const Point2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

// Thresholds on travel, turn and elapsed time compare with a tolerance far below anything
// physical: the driver's poses and times carry rounding (a 0.5 m/s robot scanning at 10 Hz meets
// the 0.2 m travel rule exactly every 4th scan; ROS stamps are whole nanoseconds), and which side
// of a tie the rounding falls on must not decide which scans are mapped or when a cycle runs.
constexpr double kTieLengthM = 1e-6;
constexpr double kTieAngleRad = 1e-6;
constexpr double kTieTimeS = 1e-6;

// The grids the explorer puts its inputs on (see "Same measurements, same run" in the header).
constexpr double kPoseGridPerM = 1e9;    // 1 nm
constexpr double kAngleGridPerRad = 1e9;  // 1 nrad
constexpr double kTimeGridPerS = 1e6;    // 1 us
double onGrid(double v, double per_unit) { return std::isfinite(v) ? std::round(v * per_unit) / per_unit : v; }
// float32 and back: what a sensor_msgs/LaserScan carries (non-finite values stay as they are).
double asFloat32(double v) { return std::isfinite(v) ? static_cast<double>(static_cast<float>(v)) : v; }
// An obstacle mark's key: its fused-map cell (of side res_m), x in the high and y in the low 32 bits.
std::int64_t markKey(const Point2& p, double res_m) {
  const auto cx = static_cast<std::int64_t>(std::floor(p.x_m / res_m));
  const auto cy = static_cast<std::int64_t>(std::floor(p.y_m / res_m));
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(cx) << 32) ^ (cy & 0xffffffffLL);
}
Point2 markCentre(std::int64_t key, double res_m) {
  const std::int64_t cx = key >> 32;  // arithmetic shift: the sign of cx comes back
  const auto cy = static_cast<std::int64_t>(static_cast<std::int32_t>(key & 0xffffffffLL));
  return {(static_cast<double>(cx) + 0.5) * res_m, (static_cast<double>(cy) + 0.5) * res_m};
}
// Drops the marks whose stamp is more than memory_s before `now_s`.
void expireMarks(std::unordered_map<std::int64_t, double>& marks, double now_s, double memory_s) {
  for (auto it = marks.begin(); it != marks.end();) it = now_s - it->second > memory_s ? marks.erase(it) : std::next(it);
}

Pose2 onGrid(const Pose2& p) {
  return {onGrid(p.x_m, kPoseGridPerM), onGrid(p.y_m, kPoseGridPerM),
          std::isfinite(p.theta_rad) ? onGrid(wrapAngle(p.theta_rad), kAngleGridPerRad) : p.theta_rad};
}

// Points every `step_m` along a polyline from arc length s0 to s1.
std::vector<Point2> samplePath(const std::vector<Point2>& path, double s0, double s1, double step_m) {
  std::vector<Point2> out;
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const double len = distance(path[i], path[i + 1]);
    if (len <= 0.0) continue;
    for (double t = std::max(s0, s); t <= std::min(s1, s + len); t += step_m) {
      const double u = (t - s) / len;
      out.push_back({path[i].x_m + u * (path[i + 1].x_m - path[i].x_m), path[i].y_m + u * (path[i + 1].y_m - path[i].y_m)});
    }
    s += len;
    if (s > s1) break;
  }
  return out;
}

}  // namespace

Explorer::Config::Config() {
  map.training.max_range_m = 8.0;             // the project's default laser (LaserScanner::Config)
  map.training.free_sample_spacing_m = 0.5;   // 1 m leaves gaps of p ~ 0.45 between a beam's free points
  map.bhm.use_bias = false;                   // unseen space must read unknown (a bias makes it read free)
  // The smoother kernel of the earlier mapping defaults: it smears out the dots people and clutter
  // leave in free space (the sharper library default keeps some), and every exploration figure in
  // docs/benchmarks.md was measured with it.
  map.bhm.hinge_spacing_m = 0.25;
  map.bhm.gamma = 27.0;
  map.bhm.kernel_cutoff = 1e-3;
}

void Explorer::Config::validate() const {
  map.validate();
  view.validate();
  frontiers.validate();
  paths.validate();
  follower.validate();
  limits.validate();
  requireField(follower.cruise_speed_mps <= limits.max_linear_speed_mps, "Explorer::Config::follower.cruise_speed_mps",
               "<= limits.max_linear_speed_mps", follower.cruise_speed_mps);
  requireField(fd_memory_decay_per_scan >= 0.0 && fd_memory_decay_per_scan <= 1.0,
               "Explorer::Config::fd_memory_decay_per_scan", "in [0, 1]", fd_memory_decay_per_scan);
  requireNonNegative("Explorer::Config::integrate_min_travel_m", integrate_min_travel_m);
  requireNonNegative("Explorer::Config::integrate_min_turn_rad", integrate_min_turn_rad);
  requireNonNegative("Explorer::Config::footprint_free_radius_m", footprint_free_radius_m);
  requirePositive("Explorer::Config::check_period_s", check_period_s);
  requireNonNegative("Explorer::Config::safety_lookahead_s", safety_lookahead_s);
  requireNonNegative("Explorer::Config::hit_safety_range_m", hit_safety_range_m);
  requireNonNegative("Explorer::Config::hit_safety_margin_m", hit_safety_margin_m);
  requireNonNegative("Explorer::Config::hit_mark_memory_s", hit_mark_memory_s);
  requirePositive("Explorer::Config::progress_timeout_s", progress_timeout_s);
  requirePositive("Explorer::Config::progress_min_m", progress_min_m);
  requirePositive("Explorer::Config::blacklist_radius_m", blacklist_radius_m);
  requirePositive("Explorer::Config::recovery_radius_m", recovery_radius_m);
  requireField(max_recoveries >= 1, "Explorer::Config::max_recoveries", ">= 1", max_recoveries);
  requirePositive("Explorer::Config::approach_min_gain_m", approach_min_gain_m);
  requireField(stall_timeout_s >= 0.0 && std::isfinite(stall_timeout_s), "Explorer::Config::stall_timeout_s", ">= 0 and finite",
               stall_timeout_s);
  requirePositive("Explorer::Config::stall_min_speed_mps", stall_min_speed_mps);
  requirePositive("Explorer::Config::stall_max_motion_m", stall_max_motion_m);
  requireNonNegative("Explorer::Config::new_obstacle_range_m", new_obstacle_range_m);
  requireField(new_obstacle_min_beams >= 1, "Explorer::Config::new_obstacle_min_beams", ">= 1", new_obstacle_min_beams);
  requireNonNegative("Explorer::Config::new_obstacle_min_interval_s", new_obstacle_min_interval_s);
  requirePositive("Explorer::Config::new_obstacle_memory_s", new_obstacle_memory_s);
}

Explorer::Explorer(const Config& config, std::unique_ptr<Planner> planner)
    : config_(config),
      planner_(planner ? std::move(planner) : throw std::invalid_argument("Explorer: the planner must not be null")),
      map_((config_.validate(), config_.map)),
      to_points_(config_.map.training),
      fd_memory_(config_.map.map, config_.fd_memory_decay_per_scan) {
  blacklist_.radius_m = config_.blacklist_radius_m;
}

double Explorer::onClock(double time_s) {
  if (!clock_origin_s_) clock_origin_s_ = time_s;
  return onGrid(time_s - *clock_origin_s_, kTimeGridPerS);
}

bool Explorer::addScan(const LaserScan& measured) {
  const Pose2& pose = measured.T_map_sensor;
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad)) {
    throw std::invalid_argument("Explorer::addScan: sensor pose " + std::to_string(pose.x_m) + ", " + std::to_string(pose.y_m) +
                                ", " + std::to_string(pose.theta_rad) + " is not finite");
  }
  if (!measured.no_return.empty() && measured.no_return.size() != measured.ranges_m.size()) {
    throw std::invalid_argument("Explorer::addScan: LaserScan::no_return has " + std::to_string(measured.no_return.size()) +
                                " flags for " + std::to_string(measured.ranges_m.size()) + " ranges");
  }
  // The scan on the explorer's grids (header: "Same measurements, same run").
  LaserScan scan = measured;
  scan.T_map_sensor = onGrid(pose);
  scan.angle_min_rad = asFloat32(scan.angle_min_rad);
  scan.angle_increment_rad = asFloat32(scan.angle_increment_rad);
  scan.range_min_m = asFloat32(scan.range_min_m);
  scan.range_max_m = asFloat32(scan.range_max_m);
  for (double& r : scan.ranges_m) r = asFloat32(r);
  scan.stamp_s = onClock(scan.stamp_s);
  const Pose2& s = scan.T_map_sensor;
  ++scans_received_;
  // What the scan looks like (faults.h): counted for every scan, integrated or not.
  if (health_.scans == 0) {
    first_beam_count_ = scan.ranges_m.size();
    newest_stamp_s_ = scan.stamp_s;
  }
  ++health_.scans;
  health_.beams += scan.ranges_m.size();
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0) {
      ++health_.beams_invalid;
    } else if (scan.isNoReturn(i)) {
      ++health_.beams_no_return;
    }
  }
  if (scan.ranges_m.size() != first_beam_count_) ++health_.scans_other_beam_count;
  if (scan.stamp_s < newest_stamp_s_) {
    ++health_.scans_out_of_order;
    health_.max_lateness_s = std::max(health_.max_lateness_s, newest_stamp_s_ - scan.stamp_s);
  }
  const bool newest = scan.stamp_s >= newest_stamp_s_;
  newest_stamp_s_ = std::max(newest_stamp_s_, scan.stamp_s);
  if (newest && config_.hit_safety_range_m > 0.0) {
    // The raw hits near the sensor, for the safety check (a late scan's are not the newest).
    previous_safety_hits_.swap(safety_hits_);
    safety_hits_.clear();
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      const double r = scan.ranges_m[i];
      if (!std::isfinite(r) || r <= 0.0 || r > config_.hit_safety_range_m || scan.isNoReturn(i)) continue;
      const double a = scan.beamAngleInMapRad(i);
      const Point2 hit{s.x_m + r * std::cos(a), s.y_m + r * std::sin(a)};
      if (!inTheOpen(hit)) continue;  // a wall the view knows: the view's own check keeps the margin
      safety_hits_.push_back(hit);
    }
  }
  const std::size_t new_marks = markNewObstacles(scan);
  bool out_of_turn = false;
  if (new_marks >= static_cast<std::size_t>(config_.new_obstacle_min_beams) &&
      newest_stamp_s_ - last_new_obstacle_stamp_s_ >= config_.new_obstacle_min_interval_s) {
    // Something new in the way: into the map now, and a cycle with a fresh view at the next step.
    last_new_obstacle_stamp_s_ = newest_stamp_s_;
    ++new_obstacle_scans_;
    replan_now_ = true;
    out_of_turn = true;
  }
  if (last_integrated_ && !out_of_turn) {
    const bool moved = distance(s.position(), last_integrated_->position()) >= config_.integrate_min_travel_m - kTieLengthM;
    const bool turned = std::abs(wrapAngle(s.theta_rad - last_integrated_->theta_rad)) >= config_.integrate_min_turn_rad - kTieAngleRad;
    if (!moved && !turned) return false;
  }
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuMs();
  // No-return beams through known walls are left out (the free points' stream key is the stamp
  // on the explorer's clock, so the driver's clock origin does not change the map).
  const std::vector<std::size_t> through_walls = noReturnBeamsThroughKnownWalls(scan);
  for (const std::size_t i : through_walls) scan.ranges_m[i] = std::numeric_limits<double>::quiet_NaN();
  no_return_through_walls_ += through_walls.size();
  TrainingData td = to_points_(scan);
  if (config_.footprint_free_radius_m > 0.0) {
    // Centre, a ring at half the radius and one at the radius: spaced within a kernel radius.
    const double r = config_.footprint_free_radius_m;
    td.points.push_back({s.x_m, s.y_m, false});
    for (const auto& [radius, n] : {std::pair<double, int>{0.5 * r, 8}, std::pair<double, int>{r, 16}}) {
      for (int k = 0; k < n; ++k) {
        const double a = 2.0 * kPi * k / n;
        td.points.push_back({s.x_m + radius * std::cos(a), s.y_m + radius * std::sin(a), false});
      }
    }
  }
  map_.integrate(td.points, s.position());
  fd_memory_.update(map_.map(), map_.lastSelection().reprediction_region);
  map_ms_since_cycle_ += msSince(t0);  // the whole of it: points, map, frontier-dynamics memory
  map_cpu_ms_since_cycle_ += threadCpuMs() - cpu0;
  ++scans_since_cycle_;
  ++scans_integrated_;
  last_integrated_ = s;
  return true;
}

bool Explorer::remainingPathBlocked(const Pose2& pose) const {
  if (!plan_ || !follower_ || !view_) return false;
  // The path was planned with the clearance margin where it fits and the passage margin where it
  // does not; a newly seen obstacle that leaves the passage disc free still lets it pass.
  const double radius = config_.view.passageRadiusM();
  const double s0 = follower_->progressM();
  // A path that starts inside that clearance leads out of it (the path search's way out of a
  // tight spot): its leading stretch near the robot is not held against it.
  bool leaving = true;
  for (const Point2& p : samplePath(plan_->path, s0, follower_->pathLengthM(), 0.1)) {
    if (distance(p, pose.position()) < 0.05) continue;
    const bool safe = view_->isSafe(p, radius);
    if (leaving && !safe && distance(p, pose.position()) <= config_.paths.start_search_radius_m) continue;
    leaving = false;
    if (!safe) return true;
  }
  return false;
}

std::vector<std::size_t> Explorer::noReturnBeamsThroughKnownWalls(const LaserScan& scan) const {
  std::vector<std::size_t> out;
  if (!view_ || !config_.no_return_stops_at_known_walls || !to_points_.config().free_space_from_no_return) return out;
  const double length_m = to_points_.noReturnFreeLengthM(scan);
  const Pose2& T = scan.T_map_sensor;
  const GridGeometry& g = view_->geometry();
  const cv::Mat& classes = view_->classes();
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!scan.isNoReturn(i) || !std::isfinite(scan.ranges_m[i])) continue;
    const double a = scan.beamAngleInMapRad(i);
    const Point2 end{T.x_m + length_m * std::cos(a), T.y_m + length_m * std::sin(a)};
    bool wall = false;
    traverseGrid(g, T.position(), end, [&](int ix, int iy, double, double) {
      wall = classes.at<std::uint8_t>(iy, ix) == static_cast<std::uint8_t>(CellClass::kOccupied);
      return !wall;
    });
    if (wall) out.push_back(i);
  }
  return out;
}

std::size_t Explorer::markNewObstacles(const LaserScan& scan) {
  if (!view_ || config_.new_obstacle_range_m <= 0.0) return 0;
  // Two view cells from anything blocked: hits on known walls (noise, the smooth wall band, a
  // pose error of a few centimetres) never land that far inside known-free space.
  const double res = config_.map.map.resolution_m;
  const double min_clearance_m = 2.0 * view_->geometry().resolution_m;
  const Pose2& T = scan.T_map_sensor;
  std::size_t made = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0 || r > config_.new_obstacle_range_m || scan.isNoReturn(i)) continue;
    const double a = scan.beamAngleInMapRad(i);
    const Point2 hit{T.x_m + r * std::cos(a), T.y_m + r * std::sin(a)};
    const std::int64_t key = markKey(hit, res);
    const auto it = marks_.find(key);
    if (it != marks_.end()) {
      it->second = std::max(it->second, scan.stamp_s);  // seen again: renewed
    } else if (view_->classAt(hit) == CellClass::kFree && view_->clearanceM(hit) >= min_clearance_m) {
      marks_.emplace(key, scan.stamp_s);
      ++made;
    }
  }
  marks_made_ += made;
  return made;
}

std::vector<Point2> Explorer::obstacleMarks() const {
  const double res = config_.map.map.resolution_m;
  std::vector<Point2> out;
  out.reserve(marks_.size() + hit_marks_.size());
  for (const auto& entry : hit_marks_) out.push_back(markCentre(entry.first, res));
  for (const auto& entry : marks_) out.push_back(markCentre(entry.first, res));
  return out;
}

std::vector<Point2> Explorer::hitsInTheWay(const Pose2& pose, double v_mps, double omega_radps) const {
  std::vector<Point2> out;
  if (config_.safety_lookahead_s <= 0.0) return out;
  const double reach = config_.view.robot_radius_m + config_.hit_safety_margin_m;
  constexpr int kSamples = 5;  // along the look-ahead arc: 0.08 s apart at the default 0.4 s
  Point2 arc[kSamples];
  for (int k = 1; k <= kSamples; ++k) {
    arc[k - 1] = integrateUnicycle(pose, v_mps, omega_radps, config_.safety_lookahead_s * k / kSamples).position();
  }
  for (const std::vector<Point2>* hits : {&safety_hits_, &previous_safety_hits_}) {
    for (const Point2& h : *hits) {
      const double now = distance(pose.position(), h);
      for (const Point2& q : arc) {
        const double d = distance(q, h);
        if (d < reach && d < now) {
          out.push_back(h);
          break;
        }
      }
    }
  }
  return out;
}

bool Explorer::inTheOpen(const Point2& p) const {
  return !view_ || (view_->classAt(p) == CellClass::kFree && view_->clearanceM(p) >= view_->geometry().resolution_m);
}

void Explorer::markHits(const std::vector<Point2>& hits) {
  // Short-lived and never renewed: they are there to make the next cycle plan round the thing,
  // not to remember it (the map and the new-obstacle marks do that). The hits are in the open
  // (inTheOpen): one on a wall the view knows, a door jamb's corner, would close the doorway.
  for (const Point2& hit : hits) hit_marks_.emplace(markKey(hit, config_.map.map.resolution_m), newest_stamp_s_);
}

std::optional<Plan> Explorer::recoveryPlan(const PlanningContext& context) const {
  // The clearest configuration-space cell within the recovery radius, straight to it.
  const MapView& v = context.view();
  const GridGeometry& g = v.geometry();
  const cv::Mat cspace = fitMask(v.blockedMask(), v.config().safetyRadiusM());
  const Point2 p = context.robot().position();
  const int k = static_cast<int>(std::ceil(config_.recovery_radius_m / g.resolution_m));
  const int cx = g.cellX(p.x_m), cy = g.cellY(p.y_m);
  double best = -1.0;
  Point2 target;
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (!g.contains(x, y) || !cspace.at<std::uint8_t>(y, x)) continue;
      const Point2 c = g.cellCentre(x, y);
      if (distance(c, p) > config_.recovery_radius_m) continue;
      const double clear = v.distanceField().at<float>(y, x) - 0.1 * distance(c, p);
      if (clear > best) {
        best = clear;
        target = c;
      }
    }
  }
  if (best < 0.0) return std::nullopt;
  Plan plan;
  plan.path = {p, target};
  plan.mode = "recovery";
  return plan;
}

std::optional<Plan> Explorer::approachPlan(const PlanningContext& context) const {
  // The reachable cell nearest to a frontier cell (not blacklisted), when it is nearer than the
  // robot by at least approach_min_gain_m: one distance transform from the frontier cells.
  const PathSearch& paths = context.paths();
  if (!paths.hasStart() || !frontiers_) return std::nullopt;
  const GridGeometry& g = context.view().geometry();
  cv::Mat not_frontier(g.size_y, g.size_x, CV_8U, cv::Scalar(255));
  bool any = false;
  for (const Frontier& f : frontiers_->frontiers) {
    for (const std::int32_t c : f.cells) {
      const int ix = c % g.size_x, iy = c / g.size_x;
      if (context.blacklist().contains(g.cellCentre(ix, iy))) continue;
      not_frontier.at<std::uint8_t>(iy, ix) = 0;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  cv::Mat cells_to_frontier;
  cv::distanceTransform(not_frontier, cells_to_frontier, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const std::int32_t robot_cell = paths.cellOf(context.robot().position());
  if (robot_cell < 0) return std::nullopt;
  const float* d = cells_to_frontier.ptr<float>(0);
  std::int32_t best = -1;
  for (std::int32_t c = 0; c < static_cast<std::int32_t>(g.numCells()); ++c) {
    if (!paths.reachable(c)) continue;
    if (best < 0 || d[c] < d[best] || (d[c] == d[best] && paths.lengthTo(c) < paths.lengthTo(best))) best = c;
  }
  if (best < 0) return std::nullopt;
  const double gain_m = (d[robot_cell] - d[best]) * g.resolution_m;
  if (gain_m < config_.approach_min_gain_m) return std::nullopt;
  Plan plan;
  plan.path = paths.pathTo(best);
  if (plan.path.size() < 2) return std::nullopt;
  plan.mode = "approach";
  return plan;
}

Explorer::GoalProgress& Explorer::progressOf(const Point2& goal, double distance_m, double time_s) {
  // Forget the goals not current within the timeout (a goal chosen again later starts afresh).
  goal_progress_.erase(std::remove_if(goal_progress_.begin(), goal_progress_.end(),
                                      [&](const GoalProgress& g) {
                                        return time_s - g.current_s > config_.progress_timeout_s + kTieTimeS;
                                      }),
                       goal_progress_.end());
  auto it = std::find_if(goal_progress_.begin(), goal_progress_.end(), [&](const GoalProgress& g) {
    return distance(g.goal, goal) <= config_.blacklist_radius_m;
  });
  if (it == goal_progress_.end()) {
    goal_progress_.push_back({goal, distance_m, time_s, time_s});
    return goal_progress_.back();
  }
  if (distance_m < it->best_distance_m - config_.progress_min_m) {
    it->best_distance_m = distance_m;
    it->progress_s = time_s;
  }
  it->current_s = time_s;
  return *it;
}

void Explorer::adopt(Plan plan, const Pose2& pose, double time_s) {
  if (plan.path.size() < 2) {
    plan_.reset();
    follower_.reset();
    return;
  }
  plan.path.front() = pose.position();  // the follower starts where the robot is
  follower_.emplace(plan.path, config_.follower);
  // Replanning to the same goal, or back to a goal of the last progress_timeout_s, is not
  // progress: its clock runs on (else a robot that replans every cycle, e.g. because its path is
  // blocked each time, or that swings between two goals, would never blacklist them).
  // The distance to a goal is along the path: a path that leads round a wall first takes the
  // robot away from the goal in a straight line, and that is progress too.
  if (plan.goal) progressOf(*plan.goal, follower_->pathLengthM(), time_s);
  plan_ = std::move(plan);
}

void Explorer::runCycle(const Pose2& pose, double time_s) {
  CycleStats st;
  st.time_s = time_s;
  st.scans = scans_since_cycle_;
  st.map_ms = map_ms_since_cycle_;
  const double map_cpu_ms = map_cpu_ms_since_cycle_;
  scans_since_cycle_ = 0;
  map_ms_since_cycle_ = 0.0;
  map_cpu_ms_since_cycle_ = 0.0;
  const double cpu0 = threadCpuMs();
  auto t0 = Clock::now();
  expireMarks(marks_, newest_stamp_s_, config_.new_obstacle_memory_s);  // the marks no hit renewed
  expireMarks(hit_marks_, newest_stamp_s_, config_.hit_mark_memory_s);
  view_ = std::make_unique<MapView>(map_.map(), &fd_memory_, config_.view, 1.0, obstacleMarks());
  frontiers_ = detectFrontiers(*view_, config_.frontiers);
  const bool path_blocked = remainingPathBlocked(pose);
  if (path_blocked) ++paths_blocked_;
  const bool blocked = replan_now_ || path_blocked;
  st.view_ms = msSince(t0);
  st.frontiers = frontiers_->frontiers.size();

  t0 = Clock::now();
  const double progress = follower_ ? follower_->progressM() : 0.0;
  const PlanningContext context(*view_, *frontiers_, pose, time_s, config_.paths, blacklist_,
                                plan_ ? &*plan_ : nullptr, progress, blocked);
  PlanOutcome out = planner_->plan(context);
  if (out.kind == PlanOutcome::Kind::kKeepCurrent && (blocked || !plan_)) out = PlanOutcome::finished();
  switch (out.kind) {
    case PlanOutcome::Kind::kNewPlan:
      st.decision = "new-" + out.plan.mode;
      recoveries_in_a_row_ = 0;
      adopt(std::move(out.plan), pose, time_s);
      break;
    case PlanOutcome::Kind::kKeepCurrent:
      st.decision = "keep";
      break;
    case PlanOutcome::Kind::kFinished: {
      plan_.reset();
      follower_.reset();
      // Nothing planned. If the robot is merely outside the configuration space (a map update put
      // it within the margin of a wall, or it got blocked), move it somewhere clear and try again.
      // Frontiers in the view that no path reaches are often a doorway the map closed for a moment
      // (noise, a pose error, a new obstacle's marks beside it): move and look again a few times
      // before calling the exploration done.
      const bool unreachable_frontiers = !frontiers_->frontiers.empty();
      if (unreachable_frontiers && !blocked && recoveries_in_a_row_ < config_.max_recoveries) {
        // First, as close to them as the view lets the robot go: the next scans see them from
        // nearer (a doorway a pose error narrowed, a wedge of free space seen through a gap).
        if (std::optional<Plan> near = approachPlan(context)) {
          ++recoveries_in_a_row_;
          ++total_recoveries_;
          ++approaches_;
          st.decision = "approach";
          adopt(std::move(*near), pose, time_s);
          break;
        }
      }
      if (!context.paths().hasStart() || blocked || unreachable_frontiers) {
        std::optional<Plan> rec = recoveryPlan(context);
        if (rec && recoveries_in_a_row_ < config_.max_recoveries) {
          ++recoveries_in_a_row_;
          ++total_recoveries_;
          st.decision = "recovery";
          adopt(std::move(*rec), pose, time_s);
          break;
        }
        if ((blocked || unreachable_frontiers) && context.paths().hasStart() && recoveries_in_a_row_ < config_.max_recoveries) {
          ++recoveries_in_a_row_;
          st.decision = "retry";
          break;
        }
        finished_ = true;
        stop_reason_ = context.paths().hasStart() && !blocked ? "no_frontiers" : "stuck";
      } else {
        finished_ = true;
        stop_reason_ = "no_frontiers";
      }
      st.decision = finished_ ? "finished" : st.decision;
      break;
    }
  }
  st.plan_ms = msSince(t0);
  st.cpu_ms = map_cpu_ms + (threadCpuMs() - cpu0);
  replan_now_ = false;
  last_cycle_s_ = time_s;
  cycles_.push_back(st);
}

VelocityCommand Explorer::update(const Pose2& measured_pose, double measured_time_s) {
  if (finished_) return {};
  // On the explorer's grids (header: "Same measurements, same run").
  const Pose2 pose = onGrid(measured_pose);
  const double time_s = onClock(measured_time_s);
  return watchForStall(pose, time_s, steer(pose, time_s));
}

VelocityCommand Explorer::watchForStall(const Pose2& pose, double time_s, const VelocityCommand& cmd) {
  if (config_.stall_timeout_s <= 0.0 || finished_ || std::abs(cmd.v_mps) < config_.stall_min_speed_mps) {
    stall_watch_ = false;
    return cmd;
  }
  if (!stall_watch_ || distance(pose.position(), stall_watch_pose_.position()) >= config_.stall_max_motion_m) {
    stall_watch_ = true;  // (re)start the watch here: the robot moves, or has just been told to
    stall_watch_s_ = time_s;
    stall_watch_pose_ = pose;
    return cmd;
  }
  if (time_s - stall_watch_s_ < config_.stall_timeout_s - kTieTimeS) return cmd;
  // Held without motion: something the map does not hold is in the way. Mark it where the disc
  // would go, stop, and plan again.
  ++stalls_;
  stall_watch_ = false;
  const double ahead_m = std::copysign(config_.view.robot_radius_m + 0.5 * config_.map.map.resolution_m, cmd.v_mps);
  const Point2 contact{pose.x_m + ahead_m * std::cos(pose.theta_rad), pose.y_m + ahead_m * std::sin(pose.theta_rad)};
  if (marks_.emplace(markKey(contact, config_.map.map.resolution_m), newest_stamp_s_).second) ++marks_made_;
  replan_now_ = true;
  return {};
}

VelocityCommand Explorer::steer(const Pose2& pose, double time_s) {
  bool due = !plan_ || replan_now_ || time_s - last_cycle_s_ >= config_.check_period_s - kTieTimeS;
  if (plan_ && follower_) {
    if (follower_->done()) due = true;
    if (plan_->commit_m > 0.0 && follower_->progressM() >= plan_->commit_m) due = true;
  }
  if (due) {
    if (plan_ && follower_ && follower_->done()) {
      plan_.reset();
      follower_.reset();
    }
    runCycle(pose, time_s);
    if (finished_ || !plan_) return {};
  }
  // Progress towards a frontier goal; blacklist it after the timeout.
  if (plan_->goal) {
    const double remaining_m = follower_ ? follower_->pathLengthM() - follower_->progressM() : distance(pose.position(), *plan_->goal);
    const GoalProgress& g = progressOf(*plan_->goal, remaining_m, time_s);
    if (time_s - g.progress_s > config_.progress_timeout_s + kTieTimeS) {
      blacklist_.points.push_back(*plan_->goal);
      const Point2 goal = *plan_->goal;
      goal_progress_.erase(std::remove_if(goal_progress_.begin(), goal_progress_.end(),
                                          [&](const GoalProgress& r) { return distance(r.goal, goal) <= config_.blacklist_radius_m; }),
                           goal_progress_.end());
      plan_.reset();
      follower_.reset();
      replan_now_ = true;
      return {};
    }
  }
  const VelocityCommand cmd = config_.limits.clamp(follower_->command(pose));
  if (config_.safety_lookahead_s <= 0.0 || !view_ || cmd.v_mps == 0.0) return cmd;
  // Look ahead along the command's arc; if the robot's disc would leave known-free space, try the
  // same turn slower, then turning on the spot towards the path (always safe for a disc: the
  // follower's arc can swing wide when the robot faces away from its path); if even the slowest
  // arc is unsafe, stop and replan.
  std::vector<Point2> in_the_way;
  // A robot already within its radius of blocked view cells (a map update moved a wall band onto
  // it, or it squeezed past something the map does not hold) may still move away from them.
  const double clear_now_m = view_->clearanceM(pose.position());
  const bool inside = !view_->isSafe(pose.position(), config_.view.robot_radius_m);
  for (const double scale : {1.0, 0.5, 0.25}) {
    const Pose2 ahead = integrateUnicycle(pose, scale * cmd.v_mps, cmd.omega_radps, config_.safety_lookahead_s);
    const bool away = inside && view_->clearanceM(ahead.position()) > clear_now_m;
    if (!away && !view_->isSafe(ahead.position(), config_.view.robot_radius_m)) continue;
    std::vector<Point2> hits = hitsInTheWay(pose, scale * cmd.v_mps, cmd.omega_radps);
    if (!hits.empty()) {
      if (in_the_way.empty()) in_the_way = std::move(hits);
      continue;
    }
    if (scale < 1.0) ++safety_stops_;
    if (!in_the_way.empty()) ++hit_stops_;
    return {scale * cmd.v_mps, cmd.omega_radps};
  }
  ++safety_stops_;
  if (!in_the_way.empty()) {
    // Something the map does not hold is in the way: into the view, and plan round it.
    ++hit_stops_;
    markHits(in_the_way);
    replan_now_ = true;
  }
  if (cmd.omega_radps != 0.0) return {0.0, std::copysign(config_.limits.max_angular_speed_radps, cmd.omega_radps)};
  replan_now_ = true;
  return {};
}

}  // namespace hilbert_explorer
