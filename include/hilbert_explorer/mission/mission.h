#pragma once
/// \file mission.h
/// A whole simulated exploration mission: the simulator (sim/simulation.h) drives the Explorer
/// with its scans and the robot pose, applies its commands, and measures what the field reports:
/// ground-truth coverage (observed explorable cells / explorable cells) against path length and
/// time, the distance and time to 90 / 95 / 99 % coverage, collisions, and the cost of each
/// planning cycle. Here, in mission/, and not in explore/: the exploration loop knows no simulator.
///
/// Stops (`stop_reason`): "coverage_target" (ground-truth coverage reached `coverage_target`),
/// "no_frontiers" / "stuck" (the explorer's own end), "max_time" (simulated seconds), "max_steps".
/// Deterministic: one `seed` seeds the laser's noise, the faults and the planner; the same config
/// and seed give the same trajectory and coverage (cycle timings are wall-clock measurements and
/// vary; so do runs of a tree planner whose plans hit their wall-clock cap, mcts.max_plan_s).
///
/// Faults (faults.h, `MissionConfig::faults`) sit between the simulator and the explorer: the
/// scans and the pose the explorer gets go through a FaultInjector, and appearing obstacles are
/// added to the simulated world (Simulation::addObstacle) on the path the explorer follows, where
/// placeObstacleOnPath finds a spot at least kObstacleMinGapM clear of the robot that leaves a way
/// round it as the explorer sees the world (a disc of the robot radius + the clearance margin + the
/// view's wall band: 0.5 m by default, so not in a 1.5 m corridor), unless
/// `faults.obstacle_may_block` (tried again every kObstacleRetryS until one is found). The result reports what was injected (`faults`) and what the explorer saw
/// (`scan_health`, `paths_blocked`, safety stops, recoveries, blacklisted goals).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hilbert_explorer/explore/explorer.h"
#include "hilbert_explorer/explore/planners.h"
#include "hilbert_explorer/mission/coverage_milestones.h"
#include "hilbert_explorer/mission/faults.h"
#include "hilbert_explorer/sim/simulation.h"

namespace hilbert_explorer {

struct MissionConfig {
  /// 0.05 s steps, 10 Hz scans, 360 beams over 2 pi, 8 m, radius 0.2 m; the laser sees the map's
  /// border as a wall (LaserScanner::Config::border_is_solid): the robot cannot leave the map, so
  /// on an open floor plan (white outside) the explorer must not see free space beyond it.
  Simulation::Config sim;
  Explorer::Config explorer;   ///< the explorer (its robot radius and limits are taken from `sim`)
  PlannerSettings planners;
  std::string planner = "pareto-mcts";
  std::uint64_t seed = 1;
  double coverage_target = 0.99;  ///< in (0, 1]; 1 = run until the explorer stops
  double max_time_s = 1800.0;     ///< simulated, > 0
  std::size_t max_steps = 0;      ///< 0: no limit
  std::optional<Pose2> start;     ///< else the map's own start, else the default start pose
  FaultConfig faults;             ///< none by default
  MissionConfig() { sim.scanner.border_is_solid = true; }
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// The explorer and planner settings fitted to the robot and laser described in `config.sim`
/// (the "robot.*" and "laser.*" settings): the footprint radius and limits, the map's and the
/// planners' sensor range, the tree's cruise speed (the follower's: the tree drives as the robot
/// will), and the planners' seed (`config.seed`); then validated (std::invalid_argument naming the
/// field). Mission applies it for the simulated robot; a driver of a real robot (the ROS node)
/// applies it for its own robot and laser, so that both give the Explorer the same settings.
MissionConfig fitExplorerToRobot(MissionConfig config);

/// One row of the coverage curve.
struct CoverageSample {
  double time_s = 0.0;
  double path_m = 0.0;
  double coverage = 0.0;          ///< ground truth, in [0, 1]
  double map_entropy_nats = 0.0;  ///< sum of H(p) of the map over the explorable cells
};

/// One row of the trajectory.
struct TrajectorySample {
  double time_s = 0.0;
  Pose2 pose;
  VelocityCommand command;
};

struct MissionResult {
  std::string planner;
  std::uint64_t seed = 0;
  Pose2 start;
  std::string stop_reason;
  double explorable_m2 = 0.0;
  double final_coverage = 0.0;
  double path_m = 0.0;
  /// The path driven while following each kind of plan (PlanMode order: local, frontier,
  /// approach, recovery), and with no plan (turning on the spot to look, stopping). For a tree
  /// planner the frontier metres are its fallback's (the tree drove the local ones); for a
  /// frontier planner every plan is a frontier move.
  std::array<double, 4> path_m_by_mode{};
  double path_m_without_plan = 0.0;
  double time_s = 0.0;
  std::size_t collisions = 0;
  /// Where and when each collision event began (simulated s; the robot's pose after the step
  /// that collided), in order: what a user looks at first.
  struct CollisionEvent {
    double time_s = 0.0;
    Pose2 pose;
  };
  std::vector<CollisionEvent> collision_events;
  std::size_t steps = 0;
  std::size_t scans = 0, scans_integrated = 0;
  /// Path length and time when coverage first reached 90 / 95 / 99 % (unset if never).
  CoverageMilestones milestones;
  std::vector<CoverageSample> coverage_curve;
  std::vector<TrajectorySample> trajectory;
  std::vector<Explorer::CycleStats> cycles;
  std::size_t safety_stops = 0, recoveries = 0, blacklisted_goals = 0;
  std::size_t approaches = 0;  ///< of the recoveries, approach moves (Explorer::Counters)
  std::size_t hit_stops = 0;   ///< of the safety interventions, those for a raw laser hit (Explorer::Counters)
  std::size_t stalls = 0;      ///< commands held without motion (Explorer::Counters)
  std::size_t back_outs = 0;   ///< spins backed out of (Explorer::Counters, spin_watch.h)
  std::size_t deflected_steps = 0;  ///< steps steered round a raw hit (Explorer::Counters)
  std::size_t goals_unresolved = 0;  ///< of the blacklisted goals, those reached but not resolved (goal_monitor.h)
  std::size_t paths_blocked = 0;       ///< Explorer::Counters
  std::size_t new_obstacle_scans = 0;  ///< Explorer::Counters
  /// The closest the robot's disc came to a solid cell of the (current) world over the run, after
  /// every step, capped at kClearanceCapM: 0 = touching (a collision), the margin a near miss.
  double min_clearance_m = 0.0;
  FaultCounts faults;                  ///< what was injected
  Explorer::ScanHealth scan_health;    ///< what the explorer saw of its scans
  double wall_time_s = 0.0;  ///< whole run, wall clock
  /// Of it, the simulator's own steps and scans (wall clock, ms), and the explorer's planning
  /// cycles (the map updates they include; Explorer::CycleStats::totalMs summed).
  double sim_ms_total = 0.0;
  double cycle_ms_total = 0.0;
  /// Steps whose motion a contact cut short (UnicycleRobot::blockedSteps) and the simulated time
  /// they add up to: how long the robot pushed against something, over all collision events.
  std::size_t blocked_steps = 0;
  double contact_time_s = 0.0;
  /// The explorable area no beam has seen when the mission ended, m^2 (what a `no_frontiers` stop
  /// left behind).
  double unseen_explorable_m2 = 0.0;
};

class Mission {
 public:
  /// An appearing obstacle's square is at least this far from the robot's disc when it appears.
  static constexpr double kObstacleMinGapM = 0.25;
  /// min_clearance_m is measured up to this far (beyond it the robot is simply clear).
  static constexpr double kClearanceCapM = 1.0;
  /// Simulated time between two tries to place an obstacle when the path has no suitable spot.
  static constexpr double kObstacleRetryS = 0.25;

  /// Builds the simulation (start resolved and checked: a start inside a wall throws
  /// std::invalid_argument naming the pose) and the explorer with the named planner.
  Mission(std::shared_ptr<const GroundTruthGrid> world, const MissionConfig& config);
  /// Runs to a stop. `on_cycle`, if given, is called after every planning cycle.
  MissionResult run(const std::function<void(const Mission&)>& on_cycle = {});

  const Simulation& sim() const { return sim_; }
  const Explorer& explorer() const { return explorer_; }
  const MissionConfig& config() const { return config_; }
  /// The trajectory driven so far.
  const std::vector<TrajectorySample>& trajectory() const { return result_.trajectory; }
  /// Sum of H(p) of the explorer's map over the explorable cells. O(cells).
  double mapEntropyNats() const;

 private:
  static MissionConfig prepared(MissionConfig c);
  void deliver(LaserScan scan);
  void maybeAddObstacle();
  MissionConfig config_;
  std::shared_ptr<const GroundTruthGrid> world_;
  Simulation sim_;
  Explorer explorer_;
  FaultInjector faults_;
  double next_obstacle_s_ = 0.0;
  /// mapEntropyNats: the fused-map window over the explorable cells and each cell's index in it.
  mutable std::optional<GridGeometry> entropy_window_;
  mutable std::vector<std::int64_t> entropy_cells_;
  MissionResult result_;
};

}  // namespace hilbert_explorer
