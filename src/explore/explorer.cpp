#include "hilbert_explorer/explore/explorer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "explorer_ties.h"
#include "hilbert_explorer/config_check.h"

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


// An approach or recovery move is followed on while it advanced this much along its path since
// the previous cycle.
constexpr double kMinMoveProgressM = 0.01;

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

// The parts' settings, from the explorer's (one flat table of keys: mission/config_keys.h).
ObstacleMemory::Config obstacleMemoryConfig(const Explorer::Config& c) {
  ObstacleMemory::Config o;
  o.cell_m = c.map.map.resolution_m;
  o.new_obstacle_range_m = c.new_obstacle_range_m;
  o.new_obstacle_memory_s = c.new_obstacle_memory_s;
  o.hit_mark_memory_s = c.hit_mark_memory_s;
  return o;
}
SafetyGovernor::Config safetyConfig(const Explorer::Config& c) {
  SafetyGovernor::Config o;
  o.robot_radius_m = c.view.robot_radius_m;
  o.lookahead_s = c.safety_lookahead_s;
  o.hit_range_m = c.hit_safety_range_m;
  o.hit_margin_m = c.hit_safety_margin_m;
  o.max_angular_speed_radps = c.limits.max_angular_speed_radps;
  o.contact_check = c.hit_contact_check;
  o.contact_margin_m = c.hit_contact_margin_m;
  o.max_deflection_radps = c.hit_max_deflection_radps;
  return o;
}
GoalMonitor::Config goalConfig(const Explorer::Config& c) {
  GoalMonitor::Config o;
  o.progress_timeout_s = c.progress_timeout_s;
  o.progress_min_m = c.progress_min_m;
  o.blacklist_radius_m = c.blacklist_radius_m;
  return o;
}
RecoveryPlanner::Config recoveryConfig(const Explorer::Config& c) {
  RecoveryPlanner::Config o;
  o.recovery_radius_m = c.recovery_radius_m;
  o.approach_min_gain_m = c.approach_min_gain_m;
  o.max_recoveries = c.max_recoveries;
  // Two cells, and beyond the follower's goal tolerance: a shorter move would end at once.
  o.min_move_m = std::max(2.0 * c.map.map.resolution_m, c.follower.goal_tolerance_m + c.map.map.resolution_m);
  return o;
}
StallWatch::Config stallConfig(const Explorer::Config& c) {
  StallWatch::Config o;
  o.timeout_s = c.stall_timeout_s;
  o.min_speed_mps = c.stall_min_speed_mps;
  o.max_motion_m = c.stall_max_motion_m;
  return o;
}
SpinWatch::Config spinConfig(const Explorer::Config& c) {
  SpinWatch::Config o;
  o.timeout_s = c.spin_timeout_s;
  o.max_motion_m = c.spin_max_motion_m;
  o.back_out_m = c.back_out_m;
  o.trail_length_m = std::max(o.trail_length_m, c.back_out_m);
  return o;
}
Explorer::Decision decisionFor(PlanMode mode) {
  switch (mode) {
    case PlanMode::kLocal: return Explorer::Decision::kNewLocal;
    case PlanMode::kFrontier: return Explorer::Decision::kNewFrontier;
    case PlanMode::kApproach: return Explorer::Decision::kApproach;
    case PlanMode::kRecovery: return Explorer::Decision::kRecovery;
  }
  return Explorer::Decision::kNewLocal;
}

}  // namespace

const char* toString(Explorer::Decision decision) {
  switch (decision) {
    case Explorer::Decision::kNewLocal: return "new-local";
    case Explorer::Decision::kNewFrontier: return "new-frontier";
    case Explorer::Decision::kKeep: return "keep";
    case Explorer::Decision::kApproach: return "approach";
    case Explorer::Decision::kRecovery: return "recovery";
    case Explorer::Decision::kRetry: return "retry";
    case Explorer::Decision::kFinished: return "finished";
  }
  return "?";
}

Explorer::Config::Config() {
  map.training.max_range_m = 8.0;             // the project's default laser (LaserScanner::Config)
  map.training.free_sample_spacing_m = 0.5;   // 1 m leaves gaps of p ~ 0.45 between a beam's free points
  map.bhm.use_bias = false;                   // unseen space must read unknown (a bias makes it read free)
  map.bhm.setKernel(kSmoothKernel);  // why not the library's kSharpKernel: sparse_bhm.h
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
  requireNonNegative("Explorer::Config::tight_lookahead_m", tight_lookahead_m);
  requirePositive("Explorer::Config::check_period_s", check_period_s);
  requireField(new_obstacle_min_beams >= 1, "Explorer::Config::new_obstacle_min_beams", ">= 1", new_obstacle_min_beams);
  requireNonNegative("Explorer::Config::new_obstacle_min_interval_s", new_obstacle_min_interval_s);
  // The parts' own checks name the explorer's keys.
  obstacleMemoryConfig(*this).validate();
  safetyConfig(*this).validate();
  goalConfig(*this).validate();
  recoveryConfig(*this).validate();
  stallConfig(*this).validate();
  spinConfig(*this).validate();
}

Explorer::Explorer(const Config& config, std::unique_ptr<Planner> planner)
    : config_(config),
      planner_(planner ? std::move(planner) : throw std::invalid_argument("Explorer: the planner must not be null")),
      map_((config_.validate(), config_.map)),
      to_points_(config_.map.training),
      fd_memory_(config_.map.map, config_.fd_memory_decay_per_scan),
      beams_(config_.map.map.resolution_m, config_.map.map.block_size_cells),
      driven_(config_.map.map.resolution_m, config_.map.map.block_size_cells),
      gate_(config_.integrate_min_travel_m, config_.integrate_min_turn_rad),
      obstacles_(obstacleMemoryConfig(config_)),
      safety_(safetyConfig(config_)),
      goals_(goalConfig(config_)),
      recovery_(recoveryConfig(config_)),
      stall_watch_(stallConfig(config_)),
      spin_watch_(spinConfig(config_)) {}

void Explorer::addFootprint(TrainingData& td, const Pose2& s) const {
  if (config_.footprint_free_radius_m <= 0.0) return;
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

bool Explorer::addScan(const LaserScan& measured) {
  LaserScan scan = intake_.take(measured);  // on the explorer's grids, counted (scan_intake.h)
  const Pose2& s = scan.T_map_sensor;
  ++counters_.scans_received;
  // The raw hits near the sensor, for the safety check (a late scan's are not the newest).
  if (intake_.lastWasNewest()) safety_.takeHits(scan, view_.get());
  const std::size_t new_marks = view_ ? obstacles_.markNewObstacles(scan, *view_) : 0;
  counters_.obstacle_marks_made += new_marks;
  bool out_of_turn = false;
  if (new_marks >= static_cast<std::size_t>(config_.new_obstacle_min_beams) &&
      intake_.newestStampS() - last_new_obstacle_stamp_s_ >= config_.new_obstacle_min_interval_s) {
    // Something new in the way: into the map now, and a cycle with a fresh view at the next step.
    last_new_obstacle_stamp_s_ = intake_.newestStampS();
    ++counters_.new_obstacle_scans;
    replan_now_ = true;
    out_of_turn = true;
  }
  if (!out_of_turn && !scan_now_ && !gate_.due(s)) return false;
  scan_now_ = false;
  const auto t0 = Clock::now();
  const double cpu0 = threadCpuMs();
  // No-return beams through known walls are left out (the free points' stream key is the stamp
  // on the explorer's clock, so the driver's clock origin does not change the map).
  if (view_ && config_.no_return_stops_at_known_walls && to_points_.config().free_space_from_no_return) {
    const std::vector<std::size_t> through_walls = noReturnBeamsThroughWalls(scan, *view_, to_points_.noReturnFreeLengthM(scan));
    for (const std::size_t i : through_walls) scan.ranges_m[i] = std::numeric_limits<double>::quiet_NaN();
    counters_.no_return_beams_dropped += through_walls.size();
  }
  TrainingData td = to_points_(scan);
  addFootprint(td, s);
  // The same beams, as the cells they reached (the map view's frontiers need them).
  beams_.addScan(scan, config_.map.training.max_range_m,
                 to_points_.config().free_space_from_no_return ? to_points_.noReturnFreeLengthM(scan) : 0.0,
                 config_.footprint_free_radius_m);
  map_.integrate(td.points, s.position());
  fd_memory_.update(map_.map(), map_.lastSelection().reprediction_region);
  map_ms_since_cycle_ += msSince(t0);  // the whole of it: points, map, frontier-dynamics memory
  map_cpu_ms_since_cycle_ += threadCpuMs() - cpu0;
  ++scans_since_cycle_;
  ++counters_.scans_integrated;
  gate_.integrated(s);
  return true;
}

bool Explorer::remainingPathBlocked(const Pose2& pose) const {
  if (!plan_ || !follower_ || !view_) return false;
  // The path was planned with the clearance margin where it fits and the passage margin (or the
  // way the robot came, driven_space.h) where it does not; a newly seen obstacle that leaves the
  // passage disc free still lets it pass.
  const double s0 = follower_->progressM();
  // A path that starts inside that clearance leads out of it (the path search's way out of a
  // tight spot): its leading stretch near the robot is not held against it.
  bool leaving = true;
  for (const Point2& p : samplePath(plan_->path, s0, follower_->pathLengthM(), 0.1)) {
    if (distance(p, pose.position()) < 0.05) continue;
    const bool safe = view_->isPassable(p);
    if (leaving && !safe && distance(p, pose.position()) <= config_.paths.start_search_radius_m) continue;
    leaving = false;
    if (!safe) return true;
  }
  return false;
}

void Explorer::dropPlan() {
  plan_.reset();
  follower_.reset();
}

void Explorer::adopt(Plan plan, const Pose2& pose, double time_s) {
  if (plan.path.size() < 2) {
    dropPlan();
    return;
  }
  plan.path.front() = pose.position();  // the follower starts where the robot is
  follower_.emplace(plan.path, config_.follower);
  // Replanning to the same goal, or back to a goal of the last progress_timeout_s, is not
  // progress (goal_monitor.h). The distance to a goal is along the path.
  if (plan.goal) goals_.adopted(*plan.goal, follower_->pathLengthM(), time_s);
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
  obstacles_.expire(intake_.newestStampS());  // the marks no hit renewed
  view_ = std::make_unique<MapView>(map_.map(), &fd_memory_, config_.view, 1.0, obstacles_.centres(), &beams_, &driven_);
  frontiers_ = detectFrontiers(*view_, config_.frontiers);
  const bool path_blocked = remainingPathBlocked(pose);
  if (path_blocked) ++counters_.paths_blocked;
  const bool blocked = replan_now_ || path_blocked;
  st.view_ms = msSince(t0);
  st.frontiers = frontiers_->frontiers.size();

  t0 = Clock::now();
  const double progress = follower_ ? follower_->progressM() : 0.0;
  const PlanningContext context(*view_, *frontiers_, pose, time_s, config_.paths, goals_.blacklist(),
                                plan_ ? &*plan_ : nullptr, progress, blocked);
  PlanOutcome out = planner_->plan(context);
  if (out.kind == PlanOutcome::Kind::kKeepCurrent && (blocked || !plan_)) out = PlanOutcome::finished();
  switch (out.kind) {
    case PlanOutcome::Kind::kNewPlan:
      st.decision = decisionFor(out.plan.mode);
      recovery_.plannerSucceeded();
      adopt(std::move(out.plan), pose, time_s);
      break;
    case PlanOutcome::Kind::kKeepCurrent:
      st.decision = Decision::kKeep;
      break;
    case PlanOutcome::Kind::kStopped:
      dropPlan();
      stop_ = ExplorerStop::kNoFrontiers;
      st.decision = Decision::kFinished;
      break;
    case PlanOutcome::Kind::kFinished: {
      // The planner has nothing. An approach or recovery move under way is followed to its end
      // (unless blocked): asking again every check period and counting each answer as a new
      // recovery would stop the robot half way to the frontiers it is approaching.
      // Only while it moves along: one that the safety governor holds (a contact it may not
      // touch) falls through to the next recovery, which counts towards the stop.
      if (plan_ && follower_ && !follower_->done() && !blocked &&
          (plan_->mode == PlanMode::kApproach || plan_->mode == PlanMode::kRecovery) &&
          follower_->progressM() > last_cycle_progress_m_ + kMinMoveProgressM) {
        st.decision = Decision::kKeep;
        break;
      }
      // Nothing planned: move, look again, or stop (recovery.h).
      dropPlan();
      RecoveryPlanner::Decision d = recovery_.decide(context, blocked);
      switch (d.action) {
        case RecoveryPlanner::Action::kApproach:
        case RecoveryPlanner::Action::kRecovery:
          ++counters_.recoveries;
          if (d.action == RecoveryPlanner::Action::kApproach) ++counters_.approaches;
          st.decision = d.action == RecoveryPlanner::Action::kApproach ? Decision::kApproach : Decision::kRecovery;
          adopt(std::move(*d.plan), pose, time_s);
          break;
        case RecoveryPlanner::Action::kRetry:
          st.decision = Decision::kRetry;
          look_around_until_s_ = time_s + config_.check_period_s;  // turn on the spot until the next cycle
          break;
        case RecoveryPlanner::Action::kStop:
          // Stuck: before giving up, back out the way the robot came (the trail is free: the
          // robot drove it), and look again from there (at most RecoveryPlanner::kMaxBackOutRuns
          // times without a planner's plan).
          if (d.stop == ExplorerStop::kStuck && recovery_.backOutsLeft() && backOut(pose, time_s)) {
            st.decision = Decision::kRecovery;
            break;
          }
          stop_ = d.stop;
          st.decision = Decision::kFinished;
          break;
      }
      break;
    }
  }
  st.plan_ms = msSince(t0);
  last_cycle_progress_m_ = follower_ ? follower_->progressM() : 0.0;
  st.cpu_ms = map_cpu_ms + (threadCpuMs() - cpu0);
  replan_now_ = false;
  last_cycle_s_ = time_s;
  cycles_.push_back(st);
}

VelocityCommand Explorer::update(const Pose2& measured_pose, double measured_time_s) {
  if (finished()) return {};
  // On the explorer's grids (scan_intake.h).
  const Pose2 pose = ScanIntake::onGrid(measured_pose);
  const double time_s = intake_.onClock(measured_time_s);
  driven_.add(last_position_.value_or(pose.position()), pose.position());
  last_position_ = pose.position();
  if (spin_watch_.spinning(pose, time_s)) backOut(pose, time_s);
  const VelocityCommand cmd = steer(pose, time_s);
  if (finished()) {
    stall_watch_.reset();
    return cmd;
  }
  if (!stall_watch_.stalled(pose, time_s, cmd)) return cmd;
  // Held without motion: something the map does not hold is in the way. Mark it where the disc
  // would go, stop, and plan again.
  ++counters_.stalls;
  const double ahead_m = std::copysign(config_.view.robot_radius_m + 0.5 * config_.map.map.resolution_m, cmd.v_mps);
  const Point2 contact{pose.x_m + ahead_m * std::cos(pose.theta_rad), pose.y_m + ahead_m * std::sin(pose.theta_rad)};
  if (obstacles_.markContact(contact, intake_.newestStampS())) ++counters_.obstacle_marks_made;
  replan_now_ = true;
  return {};
}

bool Explorer::backOut(const Pose2& pose, double time_s) {
  Plan plan;
  plan.path = spin_watch_.backOutPath(pose.position());
  if (plan.path.size() < 2) return false;
  plan.mode = PlanMode::kRecovery;
  dropPlan();
  adopt(std::move(plan), pose, time_s);
  // Followed to its end without the planner's say (it is what kept the robot here), whatever asks
  // for a replan meanwhile (a safety stop, a new obstacle, the stall watch: they wait until it
  // ends; the governor still checks every command); at most twice the time it takes at cruise
  // speed, plus a turn.
  backing_out_until_s_ = time_s + 2.0 * follower_->pathLengthM() / config_.follower.cruise_speed_mps + 2.0;
  ++counters_.back_outs;
  recovery_.backedOut();  // it stands elsewhere now: a fresh run of recoveries (recovery.h)
  return true;
}

VelocityCommand Explorer::steer(const Pose2& pose, double time_s) {
  bool due = !plan_ || replan_now_ || time_s - last_cycle_s_ >= config_.check_period_s - detail::kTieTimeS;
  if (plan_ && follower_) {
    if (follower_->done()) due = true;
    if (plan_->commit_m > 0.0 && follower_->progressM() >= plan_->commit_m) due = true;
    // A back-out is followed to its end or its time: a safety stop on the way (the raw hits of the
    // clutter it backs out of) slows or turns it, and does not start the next back-out at once.
    if (time_s < backing_out_until_s_ && !follower_->done()) due = false;
  }
  // A retry (recovery.h): a fresh look needs fresh scans, and a robot that stands still
  // integrates none; it turns on the spot until the next cycle.
  const VelocityCommand look_around{0.0, config_.limits.max_angular_speed_radps};
  if (!plan_ && !replan_now_ && time_s < look_around_until_s_ - detail::kTieTimeS) return look_around;
  if (due) {
    if (plan_ && follower_ && follower_->done()) {
      // At a frontier goal: the next scan is taken where the robot stands; a goal that scan does
      // not resolve, chosen again from here, is given up (goal_monitor.h).
      if (plan_->mode == PlanMode::kFrontier && plan_->goal) {
        if (goals_.reachedUnresolved(*plan_->goal, pose.position(), counters_.scans_integrated, time_s)) {
          ++counters_.goals_blacklisted;
          ++counters_.goals_unresolved;
        } else {
          scan_now_ = true;
        }
      }
      dropPlan();
    }
    runCycle(pose, time_s);
    if (finished()) return {};
    if (!plan_) return time_s < look_around_until_s_ ? look_around : VelocityCommand{};
  }
  // Progress towards a frontier goal; blacklist it after the timeout (goal_monitor.h).
  if (plan_->goal) {
    const double remaining_m = follower_ ? follower_->pathLengthM() - follower_->progressM() : distance(pose.position(), *plan_->goal);
    if (goals_.timedOut(*plan_->goal, remaining_m, time_s)) {
      ++counters_.goals_blacklisted;
      dropPlan();
      replan_now_ = true;
      return {};
    }
  }
  const VelocityCommand cmd = config_.limits.clamp(follower_->command(pose));
  if (!view_) return cmd;
  // Look ahead along the command's arc (safety_governor.h).
  SafetyGovernor::Verdict v = safety_.govern(pose, cmd, *view_);
  if (v.command.v_mps == 0.0 && cmd.v_mps != 0.0 && config_.tight_lookahead_m > 0.0 &&
      config_.tight_lookahead_m < config_.follower.lookahead_m) {
    // Stopped: the follower's arc cuts a corner the governor will not let it cut. Rejoin the
    // path nearer by (its leading stretch is where the planner checked the clearance).
    const VelocityCommand tight = config_.limits.clamp(follower_->commandWithLookahead(pose, config_.tight_lookahead_m));
    SafetyGovernor::Verdict t = safety_.govern(pose, tight, *view_);
    if (t.command.v_mps != 0.0 || tight.v_mps == 0.0) {
      ++counters_.tight_tracking_steps;
      v = std::move(t);
    }
  }
  if (v.for_hit && v.command.v_mps == 0.0 && cmd.v_mps != 0.0) {
    // Still stopped for a hit: steer round it where an arc is clear, keeping the plan (a mark
    // would close a narrow passage for its memory, and the robot would turn back).
    if (const std::optional<VelocityCommand> d = safety_.deflected(pose, cmd, *view_)) {
      ++counters_.deflected_steps;
      v.command = *d;
      v.replan = false;
      v.hits_to_mark.clear();
    }
  }
  if (v.intervened) ++counters_.safety_stops;
  if (v.for_hit) ++counters_.hit_stops;
  if (!v.hits_to_mark.empty()) obstacles_.markHits(v.hits_to_mark, intake_.newestStampS());
  if (v.replan) replan_now_ = true;
  return v.command;
}

}  // namespace hilbert_explorer
