#pragma once
/// \file explorer.h
/// The exploration loop, independent of what drives it: scans (with their sensor pose) and the
/// robot pose go in, velocity commands come out. The simulator (mission/mission.h) is one driver, the ROS
/// node the other; planners see neither.
///
/// ## The parts
/// The explorer is a loop over parts with one job each, as navigation stacks keep their layers
/// apart: ScanIntake and IntegrationGate (scan_intake.h: input grids, scan health, which scans are
/// mapped, the no-return filter), ObstacleMemory (obstacle_memory.h: the marks of what the map does
/// not hold yet), SafetyGovernor (safety_governor.h: the look-ahead on every command), GoalMonitor
/// (goal_monitor.h: progress and the blacklist), RecoveryPlanner (recovery.h: approach and recovery
/// moves, when to stop), StallWatch (stall_watch.h) and SpinWatch (spin_watch.h). This class schedules them, runs the planning
/// cycles and counts what they did (Counters).
///
/// ## Per scan: addScan(scan)
/// The scan is integrated into the real-time Hilbert map (RealTimeHilbertMap::integrate) when the
/// sensor has moved `integrate_min_travel_m` or turned `integrate_min_turn_rad` since the last
/// integrated scan (the first scan always is): the rule of laser SLAM front ends, which keeps the
/// map cost per metre of travel bounded whatever the scan rate. Besides the scan's own points
/// (ScanToTrainingData), the robot's footprint around the sensor is free space (the robot stands
/// there): free points on a disc of `footprint_free_radius_m` (0: none). Without them the BHM has
/// no data within half a free-point spacing of the sensor and the robot would stand in unknown
/// space. Integrated scans also update the frontier-dynamics memory (map_view.h) and the beam
/// coverage (beam_coverage.h: the view's frontiers need a beam to have reached their free side).
/// The free points' random offsets are keyed on the scan's pose and its stamp on the explorer's
/// clock (training_data.h; see below).
///
/// **Beams that did not return** are free space up to the sensor's range (nothing was there), but
/// a beam drops out on a wall too (a dark or glancing surface, the simulator's dropout): taken as
/// free it clears a line through the wall and marks the room behind it free, never seen, so no
/// frontier leads there. A no-return beam whose stretch crosses a cell the current view holds
/// occupied is therefore not used (`no_return_stops_at_known_walls`; counted in
/// noReturnBeamsDropped()); the walls the view does not know yet it cannot stop. O(cells along
/// the no-return beams) per integrated scan.
///
/// **Something new in the way.** The map is slow to unlearn free space it has seen many times (an
/// obstacle that appears there reads p ~ 0.5 for seconds, even with the robot's laser on it from
/// 0.2 m), and between cycles the robot drives on the last cycle's view. So every scan is also
/// checked against the view: a hit within `new_obstacle_range_m` of the sensor in a cell the view
/// holds free, two view cells or more from anything blocked, marks its fused-map cell as an
/// obstacle; a later hit in a marked cell renews it, and marks without a hit for
/// `new_obstacle_memory_s` expire. Every view is built with the live marks as occupied cells
/// (MapView `seen_obstacles`), so planners, the blocked-path check and the safety look-ahead all
/// see them. A scan that makes at least `new_obstacle_min_beams` new marks is integrated whatever
/// the travel rule says and a cycle runs at the next control step (at most once per
/// `new_obstacle_min_interval_s` of scan stamps). O(beams) per scan.
///
/// ## Same measurements, same run, whatever the driver
/// Every input is first put on fixed grids: ranges and beam angles to float32 (what a
/// sensor_msgs/LaserScan carries), poses to 1 nm and 1 nrad (the heading wrapped to (-pi, pi]),
/// times to 1 us on the explorer's clock, which counts from its first input (scan or update).
/// Drivers that carry the same measurements in other representations (the simulator's doubles
/// from time 0; ROS's float32 ranges, tf quaternions and nanosecond stamps from any origin) then
/// hand the explorer bit-identical values, and get the same map, plans and commands: the ROS
/// nodes in lockstep and hilbert-explore drive the same trajectory. Far below any sensor's
/// resolution; the copy costs O(beams) per scan. Times the explorer reports (CycleStats::time_s,
/// ScanHealth::max_lateness_s) are on its clock.
///
/// ## Per control step: update(T_map_base, time)
/// A planning cycle runs when there is no plan, when the plan's committed part is done (receding
/// horizon: Plan::commit_m) or its path ended, when the safety check stopped the robot, and at
/// least every `check_period_s`. A cycle: build the MapView, detect frontiers, check whether the
/// remaining path is still safe, ask the planner (planner.h). Its cost, reported in CycleStats, is
/// the whole of it plus the map updates since the previous cycle.
/// Then the path follower (PurePursuit, the same for every planner) gives the command, and a
/// safety check looks `safety_lookahead_s` ahead along its arc: if the robot's disc (without the
/// planning margin) would leave known-free space (the way the robot came counting as such where its
/// disc overlaps no occupied cell, as for paths: driven_space.h), the same turn is tried at half and a quarter of
/// the speed, then turning on the spot (always safe for a disc); a straight command that is unsafe
/// even slowly stops the robot and the next step replans. A robot whose disc already overlaps
/// blocked view cells may take an arc that ends farther from them (else it could only turn).
/// The same look-ahead also checks the raw laser hits of the last two scans within
/// `hit_safety_range_m` of the sensor that lie in the open (a view cell that is free and not next
/// to a blocked one: walls the view knows are its own check's, with their margin; a door jamb the
/// robot passes close to is not an obstacle to stop for): an arc that brings the disc within
/// `hit_safety_margin_m` of such a hit (nearer than it is now) is unsafe whatever the view says.
/// The continuous map smooths away what is smaller than its kernel (a chair leg, a single-cell
/// speck of a floor plan), and the view would drive the robot into it. A hit that stops the robot
/// so becomes an obstacle mark for `hit_mark_memory_s` (not renewed), so the next cycle plans
/// round it. The other raw hits, next to walls the view holds, are checked for contact only (the
/// disc and `hit_contact_margin_m`, 1 cm, `hit_contact_check`): the map rounds a door jamb's end and the disc would clip it.
/// When the look-ahead stops a forward command, the follower's command towards the path point
/// `tight_lookahead_m` ahead is tried instead: pure pursuit's usual look-ahead cuts the corner
/// into a door approached from the side (the jamb's hits then stop it there for good, with noise
/// at every scan), a shorter one rejoins the path first, which the planner checked for clearance.
/// Counted in Counters::tight_tracking_steps. Still stopped for a hit, the robot steers round it
/// where it can (SafetyGovernor::deflected, `hit_max_deflection_radps`): the hit is not marked and
/// the plan stays. Counted in Counters::deflected_steps. O(hits x 5 arc samples) per step.
///
/// ## Never stuck
/// - No progress towards a frontier goal for `progress_timeout_s` (explore_lite's 30 s): the goal
///   is blacklisted (GoalBlacklist, `blacklist_radius_m`) and the robot replans. A new plan to the
///   same goal (within `blacklist_radius_m` of it) keeps the goal's progress clock: replanning
///   does not count as progress. Progress is `progress_min_m` less path to go (the plan's
///   remaining path length, not the straight-line distance: a path round a wall first leads away
///   from its goal). Switching is not progress either: a goal keeps its clock and the shortest
///   path to go it had while it was current at some time within the last `progress_timeout_s`,
///   so a robot that swings between two goals (each choice undoing the other) blacklists them in
///   turn instead of driving for ever.
/// - A frontier goal reached (its path ended) is looked at: the next scan is integrated where the
///   robot stands; chosen again from the same spot, the goal is given up (goal_monitor.h,
///   Counters::goals_unresolved).
/// - A path is blocked when a point of it ahead of the robot lost its clearance (robot radius plus
///   half the margin) since it was planned; the leading stretch of a path that starts inside that
///   clearance (the robot within the margin of a wall or of a new obstacle: the path search plans
///   the way out, PathSearchConfig::start_search_radius_m) is not counted until the path first
///   reaches clearance.
/// - The robot outside the configuration space (within the margin of a wall after a map update)
///   with nothing planned: a recovery move to the clearest reachable cell within
///   `recovery_radius_m`; after `max_recoveries` in a row the explorer stops ("stuck").
/// - The planner reports nothing reachable left while the view still has frontiers (a doorway the
///   map closed for a moment: noise, a pose error, a new obstacle beside it; a wedge of free space
///   seen through a gap, too narrow near its frontier for the robot): first an approach move, the
///   path to the reachable cell nearest to a frontier cell that is not blacklisted, when that is
///   at least `approach_min_gain_m` nearer than the robot is (the next scans see the frontier
///   from there; one distance transform, O(view cells)); else recovery moves as above. Up to
///   `max_recoveries` of either in a row, each followed by a fresh look; a move under way is
///   followed on while it advances (unless blocked), not replaced by a new one at every cycle.
/// - The robot does not move although it is told to (a bumper, a wheel against something no sensor
///   saw: in the simulator, a collision): a command of at least `stall_min_speed_mps` forwards or
///   backwards held for `stall_timeout_s` while the measured pose moved less than
///   `stall_max_motion_m` is a stall. The point just beyond the disc in the direction of travel
///   becomes an obstacle mark (like a new obstacle's, expiring after `new_obstacle_memory_s`
///   without a hit), the robot stops and the next step replans, so it turns away instead of
///   pushing on until the goal's progress timeout. Counted in stalls(). O(1) per step.
/// - The robot stays in one spot: less than `spin_max_motion_m` of motion for `spin_timeout_s`,
///   turning on the spot while its plans keep changing or held by the look-ahead in a gap it
///   cannot leave (spin_watch.h; the stall watch does not see it: nothing drives it forwards). It
///   backs out the way it came: the trail of positions it drove through, followed back for
///   `back_out_m` without the planner's say (it is what kept the robot there), to its end or for
///   at most twice the time it takes at cruise speed plus 2 s: a replan asked for meanwhile (a
///   safety stop in the clutter it backs out of) waits until then. Counted in Counters::back_outs. A robot about to stop
///   "stuck" backs out so too before it gives up, and a back-out starts a fresh run of recoveries
///   (RecoveryPlanner::kMaxBackOutRuns times without a planner's plan).
/// - A retry (no move to make) turns the robot on the spot until the next cycle: standing still,
///   it would integrate no scan and the next cycle would see the same view.
/// - The planner reports nothing reachable left (and those retries are used up): the explorer
///   stops ("no_frontiers").
///
/// Frames: T_map_base = the robot's pose in the map frame; scans carry T_map_sensor.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hilbert_explorer/control/pure_pursuit.h"
#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/beam_coverage.h"
#include "hilbert_explorer/explore/driven_space.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/goal_monitor.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/obstacle_memory.h"
#include "hilbert_explorer/explore/path_search.h"
#include "hilbert_explorer/explore/planner.h"
#include "hilbert_explorer/explore/recovery.h"
#include "hilbert_explorer/explore/safety_governor.h"
#include "hilbert_explorer/explore/scan_intake.h"
#include "hilbert_explorer/explore/spin_watch.h"
#include "hilbert_explorer/explore/stall_watch.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class Explorer {
 public:
  struct Config {
    RealTimeHilbertMap::Config map;  ///< the real-time Hilbert map (defaults.. set for an 8 m laser)
    MapViewConfig view;              ///< cell classes, robot radius, clearance margin
    FrontierConfig frontiers;
    PathSearchConfig paths;
    PurePursuit::Config follower;
    UnicycleLimits limits;           ///< the robot's limits (the follower's speeds must fit in them)
    double fd_memory_decay_per_scan = 0.8;  ///< in [0, 1], see map_view.h
    double integrate_min_travel_m = 0.2;    ///< >= 0
    double integrate_min_turn_rad = 0.3;    ///< >= 0
    double footprint_free_radius_m = 0.2;   ///< >= 0; the robot radius by default
    double check_period_s = 1.0;            ///< > 0
    double safety_lookahead_s = 0.4;        ///< >= 0 (0: no look-ahead check)
    double hit_safety_range_m = 1.0;        ///< >= 0: scan hits this close to the sensor are checked (0: none)
    double hit_safety_margin_m = 0.03;      ///< >= 0: kept between the robot's disc and a hit
    bool hit_contact_check = true;          ///< hits next to known walls are checked for contact (safety_governor.h)
    double hit_contact_margin_m = 0.01;     ///< >= 0: the contact check's margin (safety_governor.h)
    /// >= 0: when the safety governor stops the follower's command, the command towards the path
    /// point this far ahead is tried instead (the usual look-ahead cuts the corner into a narrow
    /// door's jamb; a shorter one rejoins the path first). 0: never.
    double tight_lookahead_m = 0.2;
    /// >= 0: a command still stopped for a raw hit may turn up to this much more or less, where
    /// that arc is clear (SafetyGovernor::deflected: steer round the hit, do not mark it). 0: never.
    double hit_max_deflection_radps = 1.0;
    double hit_mark_memory_s = 3.0;         ///< >= 0: how long a hit that stopped the robot stays marked
    double progress_timeout_s = 30.0;       ///< > 0
    double progress_min_m = 0.25;           ///< > 0: getting this much closer to the goal is progress
    double blacklist_radius_m = 0.75;       ///< > 0
    double recovery_radius_m = 1.0;         ///< > 0
    int max_recoveries = 10;                ///< >= 1
    double stall_timeout_s = 1.0;           ///< >= 0: a command held this long without motion is a stall (0: never)
    double stall_min_speed_mps = 0.05;      ///< > 0: commands slower than this are not watched
    double stall_max_motion_m = 0.02;       ///< > 0: less motion than this over the timeout is none
    double spin_timeout_s = 10.0;           ///< >= 0: this long in one spot is a spin (spin_watch.h; 0: never)
    double spin_max_motion_m = 0.15;        ///< > 0: less motion than this over the spin timeout is none
    double back_out_m = 1.0;                ///< > 0: a spin backs out this far the way the robot came
    /// An approach move (file comment, "Never stuck") must bring the robot at least this much
    /// nearer to the unreachable frontiers, m; > 0.
    double approach_min_gain_m = 0.3;
    double new_obstacle_range_m = 2.0;      ///< >= 0: hits this close are checked against the view (0: never)
    int new_obstacle_min_beams = 3;         ///< >= 1: hits in free space that make a new obstacle
    double new_obstacle_min_interval_s = 0.25;  ///< >= 0: between two scans integrated for it
    double new_obstacle_memory_s = 10.0;    ///< > 0: a mark without a hit this long expires
    /// A beam that did not return is free space up to the sensor's range, except when that
    /// stretch crosses a wall the view already holds occupied: then the beam is not used (file
    /// comment).
    bool no_return_stops_at_known_walls = true;
    /// The defaults above; the map: 8 m range, free points every 0.5 m (one 8 m scan then reads
    /// free along every beam), no global bias, and kSmoothKernel (not the library's kSharpKernel;
    /// sparse_bhm.h says why).
    Config();
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  /// What one planning cycle decided.
  enum class Decision {
    kNewLocal,     ///< the planner's new short-horizon plan ("new-local")
    kNewFrontier,  ///< the planner's new move to a frontier goal ("new-frontier")
    kKeep,         ///< keep following the current plan
    kApproach,     ///< an approach move (recovery.h)
    kRecovery,     ///< a recovery move (recovery.h)
    kRetry,        ///< nothing to follow; look again next cycle
    kFinished,     ///< the explorer stopped
  };

  /// What one planning cycle did and cost (milliseconds of wall time, steady clock).
  struct CycleStats {
    double time_s = 0.0;         ///< on the explorer's clock: seconds since its first input
    std::size_t scans = 0;       ///< scans integrated since the previous cycle
    double map_ms = 0.0;         ///< their map updates
    double view_ms = 0.0;        ///< map view + frontiers
    double plan_ms = 0.0;        ///< the planner call (with its path searches)
    double totalMs() const { return map_ms + view_ms + plan_ms; }
    /// The same cycle's CPU time on its thread (map updates + view + plan), ms: its cost on one
    /// core, not inflated by other processes sharing the machine as the wall times are.
    double cpu_ms = 0.0;
    Decision decision = Decision::kKeep;
    std::size_t frontiers = 0;   ///< frontier clusters in the view
  };

  /// What the explorer and its parts did so far.
  struct Counters {
    std::size_t scans_received = 0;
    std::size_t scans_integrated = 0;
    std::size_t safety_stops = 0;        ///< steps the safety governor slowed, turned or stopped the robot
    std::size_t hit_stops = 0;           ///< of those, for a raw laser hit (safety_governor.h; steered steps included)
    std::size_t recoveries = 0;          ///< approach and recovery moves (recovery.h)
    std::size_t approaches = 0;          ///< of those, approach moves
    std::size_t stalls = 0;              ///< commands held without motion (stall_watch.h)
    std::size_t paths_blocked = 0;       ///< cycles that found the rest of the plan's path blocked and replanned
    /// Scans integrated out of turn because they showed something new in free space near the
    /// robot (file comment), each followed by a cycle.
    std::size_t new_obstacle_scans = 0;
    std::size_t obstacle_marks_made = 0;  ///< new-obstacle and contact marks made (renewals not counted)
    std::size_t no_return_beams_dropped = 0;  ///< no-return beams not used: they crossed a known wall
    std::size_t goals_blacklisted = 0;   ///< goals given up after the progress timeout
    std::size_t goals_unresolved = 0;    ///< of those, goals reached but not resolved (goal_monitor.h)
    std::size_t back_outs = 0;           ///< spins backed out of (spin_watch.h)
    std::size_t tight_tracking_steps = 0;  ///< steps driven with the tight look-ahead (Config::tight_lookahead_m)
    std::size_t deflected_steps = 0;       ///< steps that steered round a hit (Config::hit_max_deflection_radps)
  };

  /// What the explorer saw of the scans it received (scan_intake.h).
  using ScanHealth = hilbert_explorer::ScanHealth;

  /// Takes ownership of the planner. Throws std::invalid_argument on an invalid config or a null
  /// planner.
  Explorer(const Config& config, std::unique_ptr<Planner> planner);

  /// Integrates the scan when the motion rule says so (see the file comment); returns whether it did.
  /// Any beam count, NaN / inf ranges and scans out of stamp order are fine (each scan carries its
  /// own geometry and sensor pose; invalid ranges are dropped) and counted in scanHealth().
  /// Throws std::invalid_argument for a scan the map refuses (non-finite pose, or `no_return`
  /// flags whose count is not that of the ranges), counting nothing.
  bool addScan(const LaserScan& scan);
  /// The command for the robot at `T_map_base` at `time_s` (non-decreasing); runs a planning cycle
  /// when one is due. Zero once finished().
  VelocityCommand update(const Pose2& T_map_base, double time_s);

  bool finished() const { return stop_ != ExplorerStop::kNone; }
  /// Why it stopped (kNone while it runs).
  ExplorerStop stop() const { return stop_; }
  /// "no_frontiers" or "stuck" once finished(), else "".
  std::string stopReason() const { return toString(stop_); }

  const RealTimeHilbertMap& map() const { return map_; }
  const FrontierDynamicsMemory& frontierMemory() const { return fd_memory_; }
  /// The cells the integrated scans' beams reached (beam_coverage.h).
  const BeamCoverage& beamCoverage() const { return beams_; }
  /// The cells the robot's centre passed through (driven_space.h).
  const DrivenSpace& drivenSpace() const { return driven_; }
  /// The last cycle's view and frontiers (null before the first cycle).
  const MapView* lastView() const { return view_.get(); }
  const FrontierSet* lastFrontiers() const { return frontiers_ ? &*frontiers_ : nullptr; }
  /// The plan being followed (null when none).
  const Plan* currentPlan() const { return plan_ ? &*plan_ : nullptr; }
  /// Every cycle so far, in order.
  const std::vector<CycleStats>& cycles() const { return cycles_; }
  const GoalBlacklist& blacklist() const { return goals_.blacklist(); }
  const Counters& counters() const { return counters_; }
  /// The centres of the live obstacle marks (obstacle_memory.h), in no particular order.
  std::vector<Point2> obstacleMarks() const { return obstacles_.centres(); }
  const ScanHealth& scanHealth() const { return intake_.health(); }
  const Planner& planner() const { return *planner_; }
  const Config& config() const { return config_; }

 private:
  void runCycle(const Pose2& pose, double time_s);
  bool remainingPathBlocked(const Pose2& pose) const;
  void adopt(Plan plan, const Pose2& pose, double time_s);
  /// Free points on the robot's footprint around the sensor at `s` (file comment).
  void addFootprint(TrainingData& td, const Pose2& s) const;
  /// The command to give at `pose` (on the explorer's grids), before the stall watch.
  VelocityCommand steer(const Pose2& pose, double time_s);
  /// The plan and its follower are dropped.
  void dropPlan();
  /// A spin (spin_watch.h): the way the robot came becomes the plan, counted, and the recovery
  /// planner told; false (and nothing done) without a trail.
  bool backOut(const Pose2& pose, double time_s);

  Config config_;
  std::unique_ptr<Planner> planner_;
  RealTimeHilbertMap map_;
  ScanToTrainingData to_points_;
  FrontierDynamicsMemory fd_memory_;
  BeamCoverage beams_;
  DrivenSpace driven_;
  std::optional<Point2> last_position_;  ///< the pose of the last update(), for driven_
  ScanIntake intake_;
  IntegrationGate gate_;
  ObstacleMemory obstacles_;
  SafetyGovernor safety_;
  GoalMonitor goals_;
  RecoveryPlanner recovery_;
  StallWatch stall_watch_;
  SpinWatch spin_watch_;
  double backing_out_until_s_ = -1e300;  ///< a back-out move is followed without cycles until then
  double look_around_until_s_ = -1e300;  ///< after a retry, the robot turns on the spot until then
  Counters counters_;
  std::unique_ptr<MapView> view_;
  std::optional<FrontierSet> frontiers_;
  std::optional<Plan> plan_;
  std::optional<PurePursuit> follower_;
  std::vector<CycleStats> cycles_;
  double map_ms_since_cycle_ = 0.0;
  double map_cpu_ms_since_cycle_ = 0.0;
  std::size_t scans_since_cycle_ = 0;
  double last_cycle_s_ = -1e300;
  bool replan_now_ = false;
  bool scan_now_ = false;  ///< integrate the next scan whatever the travel rule says (an arrival)
  ExplorerStop stop_ = ExplorerStop::kNone;
  double last_new_obstacle_stamp_s_ = -1e300;
  double last_cycle_progress_m_ = 0.0;  ///< how far along its path the plan was at the last cycle
};

/// "new-local", "new-frontier", "keep", "approach", "recovery", "retry", "finished".
const char* toString(Explorer::Decision decision);

}  // namespace hilbert_explorer
