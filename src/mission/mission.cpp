#include "hilbert_explorer/mission/mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/explore/planners.h"
#include "hilbert_explorer/io/excerpt.h"

namespace hilbert_explorer {
namespace {

constexpr double kTrajectoryPeriodS = 0.25;  // one trajectory row per this much simulated time

// Distance from a disc of `radius_m` at `centre` (map frame) to the nearest solid cell of `world`
// (exact point-square distances), capped at `cap_m`. O(((radius + cap) / resolution)^2).
double discClearance(const GroundTruthGrid& world, const Point2& centre, double radius_m, double cap_m) {
  const Point2 c = world.mapToGrid(centre);
  const GridGeometry& g = world.geometry();
  const double reach = radius_m + cap_m;
  const int x0 = g.cellX(c.x_m - reach), x1 = g.cellX(c.x_m + reach);
  const int y0 = g.cellY(c.y_m - reach), y1 = g.cellY(c.y_m + reach);
  double best = reach;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (g.contains(ix, iy) && !world.isSolid(ix, iy)) continue;  // outside the grid is a wall for the robot
      const double cx = g.origin_x_m + (ix + 0.5) * g.resolution_m, cy = g.origin_y_m + (iy + 0.5) * g.resolution_m;
      const double dx = std::max(0.0, std::abs(c.x_m - cx) - 0.5 * g.resolution_m);
      const double dy = std::max(0.0, std::abs(c.y_m - cy) - 0.5 * g.resolution_m);
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return std::clamp(best - radius_m, 0.0, cap_m);
}

}  // namespace

void MissionConfig::validate() const {
  sim.validate();
  explorer.validate();
  planners.validate();
  requireField(coverage_target > 0.0 && coverage_target <= 1.0, "MissionConfig::coverage_target", "in (0, 1]",
               coverage_target);
  requirePositive("MissionConfig::max_time_s", max_time_s);
  const std::vector<std::string> names = plannerNames();
  if (std::find(names.begin(), names.end(), planner) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("MissionConfig::planner: unknown planner '" + excerpt(planner, 40) + "' (one of: " + known + ")");
  }
  faults.validate();
}

MissionConfig fitExplorerToRobot(MissionConfig c) {
  // One robot, one sensor: the explorer plans for the robot's footprint, limits and range.
  c.explorer.view.robot_radius_m = c.sim.robot.radius_m;
  c.explorer.limits = c.sim.robot.limits;
  c.explorer.map.training.max_range_m = c.sim.scanner.range_max_m;
  c.planners.mcts.problem.information.range_m = c.sim.scanner.range_max_m;
  c.planners.mcts.problem.cruise_speed_mps = c.explorer.follower.cruise_speed_mps;  // the tree drives as the robot will
  c.planners.greedy.scoring.information.range_m = c.sim.scanner.range_max_m;
  c.planners.setSeed(c.seed);
  c.validate();
  return c;
}

MissionConfig Mission::prepared(MissionConfig c) {
  c.sim.scanner.seed = c.seed;
  return fitExplorerToRobot(std::move(c));
}

Mission::Mission(std::shared_ptr<const GroundTruthGrid> world, const MissionConfig& config)
    : config_(prepared(config)),
      world_(world ? std::move(world) : throw std::invalid_argument("Mission: the world must not be null")),
      sim_(world_, resolveStartPose(*world_, config_.start, config_.sim.robot.radius_m), config_.sim),
      explorer_(config_.explorer, makePlanner(config_.planner, config_.planners, config_.explorer.limits)),
      faults_(config_.faults, config_.seed, config_.sim.T_base_sensor),
      next_obstacle_s_(config_.faults.obstacle_first_s) {
  result_.planner = config_.planner;
  result_.seed = config_.seed;
  result_.start = sim_.pose();
}

double Mission::mapEntropyNats() const {
  // Each explorable ground-truth cell reads the fused-map cell that holds its centre (as
  // FusedMap::at would): one lattice-aligned window (block copies) per call, and the cells'
  // indices in it computed once. A ground-truth grid finer than the map's (the warehouse at
  // 0.03 m) would otherwise cost a hash look-up per cell every cycle.
  const ExplorableArea& area = sim_.explorableArea();
  const GridGeometry& g = area.geometry;
  const FusedMap& map = explorer_.map().map();
  if (!entropy_window_) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    std::vector<Point2> centres;
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        if (!area.explorable[g.index(ix, iy)]) continue;
        const Point2 c = world_->gridToMap(g.cellCentre(ix, iy));
        centres.push_back(c);
        x0 = std::min(x0, c.x_m), y0 = std::min(y0, c.y_m), x1 = std::max(x1, c.x_m), y1 = std::max(y1, c.y_m);
      }
    }
    entropy_window_ = centres.empty() ? map.cellWindow(0.0, 0.0, 0.0, 0.0) : map.cellWindow(x0, y0, x1, y1);
    const GridGeometry& w = *entropy_window_;
    const double res = map.config().resolution_m;
    const auto cx0 = static_cast<std::int64_t>(std::llround(w.origin_x_m / res));
    const auto cy0 = static_cast<std::int64_t>(std::llround(w.origin_y_m / res));
    entropy_cells_.reserve(centres.size());
    for (const Point2& c : centres) {
      const auto cx = static_cast<std::int64_t>(std::floor(c.x_m / res)) - cx0;
      const auto cy = static_cast<std::int64_t>(std::floor(c.y_m / res)) - cy0;
      // The window holds every centre's cell (cellWindow covers the cells of its corners).
      entropy_cells_.push_back(std::clamp<std::int64_t>(cy, 0, w.size_y - 1) * w.size_x + std::clamp<std::int64_t>(cx, 0, w.size_x - 1));
    }
  }
  const cv::Mat e = map.window(*entropy_window_).entropy;
  const float* v = e.ptr<float>(0);
  double h = 0.0;
  for (const std::int64_t i : entropy_cells_) h += v[i];
  return h;
}

void Mission::deliver(LaserScan scan) {
  for (const LaserScan& s : faults_.deliver(std::move(scan))) explorer_.addScan(s);
}

void Mission::maybeAddObstacle() {
  const FaultConfig& f = config_.faults;
  if (result_.faults.obstacles.size() >= static_cast<std::size_t>(f.obstacle_count) || sim_.timeS() < next_obstacle_s_) {
    return;
  }
  const Plan* plan = explorer_.currentPlan();
  if (plan == nullptr) return;  // nothing to block yet: try at the next step
  const double r = config_.sim.robot.radius_m;
  // Room to pass as the explorer will see it: its safety disc plus the band of in-between cells the
  // continuous map puts around every obstacle (MapViewConfig::wall_band_m).
  const MapViewConfig& v = config_.explorer.view;
  const double way = f.obstacle_may_block ? 0.0 : r + v.clearance_margin_m + v.wall_band_m;
  const std::optional<Point2> spot = placeObstacleOnPath(plan->path, sim_.pose().position(), r, sim_.world(),
                                                         f.obstacle_ahead_m, f.obstacle_size_m, kObstacleMinGapM, way);
  if (!spot) {
    // The way-round check floods the world: after a refusal, wait a little before the next try.
    next_obstacle_s_ = sim_.timeS() + kObstacleRetryS;
    return;
  }
  const std::size_t cells = sim_.addObstacle(*spot, f.obstacle_size_m);  // clear of the robot by construction
  result_.faults.obstacles.push_back({sim_.timeS(), *spot, f.obstacle_size_m, cells});
  next_obstacle_s_ = sim_.timeS() + f.obstacle_every_s;
}

MissionResult Mission::run(const std::function<void(const Mission&)>& on_cycle) {
  const auto wall0 = std::chrono::steady_clock::now();
  result_.explorable_m2 = sim_.explorableArea().explorable_area_m2;
  const auto sample = [&]() {
    result_.coverage_curve.push_back({sim_.timeS(), sim_.pathLengthM(), sim_.coverageFraction(), mapEntropyNats()});
  };
  const auto thresholds = [&]() { result_.milestones.observe(sim_.coverageFraction(), sim_.pathLengthM(), sim_.timeS()); };

  using Clock = std::chrono::steady_clock;
  const auto msSince = [](Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); };
  auto t_sim = Clock::now();
  LaserScan first = sim_.scan();
  result_.sim_ms_total += msSince(t_sim);
  deliver(std::move(first));
  thresholds();
  const double radius = config_.sim.robot.radius_m;
  result_.min_clearance_m = discClearance(sim_.world(), sim_.pose().position(), radius, kClearanceCapM);
  sample();
  double next_traj_s = 0.0;
  std::size_t cycles_seen = 0;
  while (true) {
    if (sim_.coverageFraction() >= config_.coverage_target) {
      result_.stop_reason = "coverage_target";
      break;
    }
    if (sim_.timeS() >= config_.max_time_s) {
      result_.stop_reason = "max_time";
      break;
    }
    if (config_.max_steps > 0 && sim_.steps() >= config_.max_steps) {
      result_.stop_reason = "max_steps";
      break;
    }
    const VelocityCommand cmd = explorer_.update(faults_.reportedPose(sim_.pose(), sim_.timeS()), sim_.timeS());
    if (explorer_.cycles().size() != cycles_seen) {
      cycles_seen = explorer_.cycles().size();
      sample();
      if (on_cycle) on_cycle(*this);
    }
    if (explorer_.finished()) {
      result_.stop_reason = explorer_.stopReason();
      break;
    }
    if (sim_.timeS() >= next_traj_s) {
      result_.trajectory.push_back({sim_.timeS(), sim_.pose(), cmd});
      next_traj_s += kTrajectoryPeriodS;
    }
    if (config_.faults.obstacle_count > 0) maybeAddObstacle();
    const std::size_t collisions_before = sim_.collisionCount();
    const double path_before_m = sim_.pathLengthM();
    const Plan* followed = explorer_.currentPlan();  // the plan this step's command came from
    t_sim = Clock::now();
    const Simulation::StepResult r = sim_.step(cmd);
    result_.sim_ms_total += msSince(t_sim);
    (followed ? result_.path_m_by_mode[static_cast<std::size_t>(followed->mode)] : result_.path_m_without_plan) +=
        sim_.pathLengthM() - path_before_m;
    if (sim_.collisionCount() > collisions_before) result_.collision_events.push_back({sim_.timeS(), sim_.pose()});
    if (r.scan) deliver(std::move(*r.scan));
    result_.min_clearance_m =
        std::min(result_.min_clearance_m, discClearance(sim_.world(), sim_.pose().position(), radius, kClearanceCapM));
    thresholds();
  }
  result_.trajectory.push_back({sim_.timeS(), sim_.pose(), {}});
  sample();
  result_.final_coverage = sim_.coverageFraction();
  result_.path_m = sim_.pathLengthM();
  result_.time_s = sim_.timeS();
  result_.collisions = sim_.collisionCount();
  result_.blocked_steps = sim_.robot().blockedSteps();
  result_.contact_time_s = static_cast<double>(result_.blocked_steps) * config_.sim.dt_s;
  result_.unseen_explorable_m2 = std::max(0.0, 1.0 - result_.final_coverage) * result_.explorable_m2;
  result_.steps = sim_.steps();
  result_.scans = explorer_.counters().scans_received;
  result_.scans_integrated = explorer_.counters().scans_integrated;
  result_.cycles = explorer_.cycles();
  for (const Explorer::CycleStats& c : result_.cycles) result_.cycle_ms_total += c.totalMs();
  result_.safety_stops = explorer_.counters().safety_stops;
  result_.recoveries = explorer_.counters().recoveries;
  result_.approaches = explorer_.counters().approaches;
  result_.hit_stops = explorer_.counters().hit_stops;
  result_.stalls = explorer_.counters().stalls;
  result_.back_outs = explorer_.counters().back_outs;
  result_.deflected_steps = explorer_.counters().deflected_steps;
  result_.goals_unresolved = explorer_.counters().goals_unresolved;
  result_.blacklisted_goals = explorer_.blacklist().points.size();
  result_.paths_blocked = explorer_.counters().paths_blocked;
  result_.new_obstacle_scans = explorer_.counters().new_obstacle_scans;
  faults_.finish();
  std::vector<FaultCounts::Obstacle> obstacles = std::move(result_.faults.obstacles);
  result_.faults = faults_.counts();
  result_.faults.obstacles = std::move(obstacles);
  result_.faults.beams_dropped_out = sim_.scanner().beamsDroppedOut();
  result_.scan_health = explorer_.scanHealth();
  result_.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return result_;
}

}  // namespace hilbert_explorer
