#pragma once
/// \file faults.h
/// Fault injection between the simulator and the explorer: what a real robot's laser, its driver
/// and its localisation do wrong, so that a mission (mission.h) can check that the explorer keeps
/// going, never collides and says what it saw. Every fault is off by default (in-class defaults);
/// the random draws are seeded from the mission seed, each fault on a stream of its own, so the
/// same seed gives the same faults and switching one fault on does not change another's draws.
///
/// | fault | settings | what the explorer receives |
/// |---|---|---|
/// | invalid ranges | `nan_fraction` | each beam of each scan, with this probability, has range NaN or +inf (half each) and no no-return flag: a driver's garbage value. The map drops them (ScanToTrainingData: "invalid") |
/// | another beam count | `beam_count_change_every` N | every N-th scan keeps every other beam (beams 0, 2, 4, ...: ceil(n / 2) of them, angle_increment doubled): another driver mode |
/// | late, out of order | `late_fraction` | a scan is, with this probability, held back and delivered right after the next one (its stamp older than the scan before it, its own true sensor pose at its own time); the scan after a held one is never held, so every held scan arrives exactly one scan late |
/// | localisation noise | `pose_jitter_m`, `pose_jitter_rad`, `pose_jitter_correlation_s` | the robot pose the explorer is told, and the T_map_sensor of its scans, carry an error: per axis N(0, pose_jitter_m), heading N(0, pose_jitter_rad); one error per simulated time (a scan and the pose of the same time share it); correlation 0 draws it afresh every step, tau > 0 makes it a Gauss-Markov process e <- rho e + sqrt(1 - rho^2) sigma n, rho = exp(-dt / tau) (same spread, drifting over about tau seconds). The simulator keeps the truth |
/// | appearing obstacle | `obstacle_count`, `obstacle_first_s`, `obstacle_every_s`, `obstacle_size_m`, `obstacle_ahead_m`, `obstacle_may_block` | from `obstacle_first_s` on, at the first step the explorer follows a plan whose path has a suitable spot, a square obstacle of side `obstacle_size_m` appears in the world on the path, `obstacle_ahead_m` along it ahead of the robot (placeObstacleOnPath: on free ground, clear of the robot, and leaving a way round unless `obstacle_may_block`); the next one `obstacle_every_s` later. The laser sees it; the map has to learn it |
///
/// Beam dropout and range noise are the laser's own (LaserScanner::Config: `laser.dropout_probability`,
/// `laser.range_noise_stddev_m`); FaultCounts reports them beside the rest.
///
/// Order per scan: another beam count, then invalid ranges, then the pose error, then held back.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "hilbert_explorer/sim/ground_truth_grid.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

struct FaultConfig {
  double nan_fraction = 0.0;               ///< in [0, 1]: per beam, NaN or +inf instead of its range
  int beam_count_change_every = 0;         ///< >= 0: every N-th scan has half the beams (0: never)
  double late_fraction = 0.0;              ///< in [0, 1]: scans delivered one scan late (at most every other)
  double pose_jitter_m = 0.0;              ///< >= 0: position error per axis, standard deviation, m
  double pose_jitter_rad = 0.0;            ///< >= 0: heading error, standard deviation, rad
  double pose_jitter_correlation_s = 0.0;  ///< >= 0: 0 = a fresh error every step, else its time constant
  int obstacle_count = 0;                  ///< >= 0: obstacles that appear (0: none)
  double obstacle_first_s = 10.0;          ///< >= 0: simulated time of the first
  double obstacle_every_s = 30.0;          ///< > 0: time between two
  double obstacle_size_m = 0.4;            ///< > 0: side of the square
  double obstacle_ahead_m = 1.0;           ///< > 0: arc length along the path ahead of the robot
  bool obstacle_may_block = false;         ///< true: an obstacle may cut the only way (placeObstacleOnPath)
  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// Whether any fault of this struct is on (the laser's dropout and noise are not in it).
  bool any() const;
};

/// What was injected (the simulator's side; the explorer's side is Explorer::ScanHealth).
struct FaultCounts {
  std::size_t scans_taken = 0;            ///< scans the simulator took and handed to the injector
  std::size_t scans_delivered = 0;        ///< scans handed on to the explorer
  std::size_t scans_late = 0;             ///< delivered after a newer scan
  std::size_t scans_undelivered = 0;      ///< held back when the mission ended
  std::size_t scans_other_beam_count = 0; ///< scans decimated to half the beams
  std::size_t beams_nan = 0, beams_inf = 0;
  std::size_t beams_dropped_out = 0;      ///< the laser's own dropout (LaserScanner::beamsDroppedOut)
  double pose_error_max_m = 0.0;          ///< largest position error told to the explorer
  double pose_error_rms_m = 0.0;          ///< RMS position error over the poses told
  /// One appearing obstacle.
  struct Obstacle {
    double time_s = 0.0;
    Point2 centre;
    double size_m = 0.0;
    std::size_t cells = 0;  ///< cells that became solid
  };
  std::vector<Obstacle> obstacles;
};

/// The scan and pose faults of a FaultConfig, applied to what the simulator hands on (the
/// obstacles are the Mission's: they change the world). Deterministic for a seed.
class FaultInjector {
 public:
  /// `T_base_sensor`: the sensor's mounting (a jittered base pose moves the sensor with it).
  /// Throws std::invalid_argument on an invalid config.
  FaultInjector(const FaultConfig& config, std::uint64_t seed, const Pose2& T_base_sensor);

  /// The robot pose the explorer is told at `time_s` (the true pose plus the error of that time).
  /// Times must not decrease.
  Pose2 reportedPose(const Pose2& T_map_base, double time_s);
  /// One scan the simulator took (true sensor pose, stamp = its time): what the explorer gets
  /// now, in delivery order: nothing (held back), the scan, or the scan then the one held before.
  /// O(beams).
  std::vector<LaserScan> deliver(LaserScan scan);
  /// Drops what is still held (the mission ended); counted as undelivered.
  void finish();

  const FaultConfig& config() const { return config_; }
  const FaultCounts& counts() const { return counts_; }

 private:
  struct Error {
    double x_m = 0.0, y_m = 0.0, theta_rad = 0.0;
  };
  const Error& errorAt(double time_s);
  Pose2 jittered(const Pose2& T_map_base, const Error& e) const;

  FaultConfig config_;
  Pose2 T_base_sensor_;
  std::mt19937_64 beam_rng_, late_rng_, pose_rng_;
  Error error_;
  double error_time_s_ = -1.0;
  bool has_error_ = false;
  std::optional<LaserScan> held_;
  double squared_error_sum_ = 0.0;
  std::size_t poses_told_ = 0;
  FaultCounts counts_;
};

/// Where an appearing obstacle goes on the path the robot follows: the point `ahead_m` of arc
/// length along `path` beyond the point of the path nearest to `robot`, if
/// - the path goes on that far (plus half the obstacle),
/// - the square of side `size_m` there (sides along the grid axes) is clear of the robot's disc
///   (`robot_radius_m`) by at least `min_gap_m`, and lies on free ground (none of its cells solid),
/// - and, when `way_radius_m` > 0, it leaves a way round: a disc of that radius (the planner's:
///   robot radius + clearance margin) still reaches, from the robot, every cell it reached before
///   except those within the square's half diagonal + the radius (+ 1.5 cells) of its centre. So
///   the obstacle blocks the path but never cuts the world in two. With `way_radius_m` = 0 it may.
/// Else nullopt (try again later). O(path points + cells of the world) (two reachability floods).
std::optional<Point2> placeObstacleOnPath(const std::vector<Point2>& path, const Point2& robot, double robot_radius_m,
                                          const GroundTruthGrid& world, double ahead_m, double size_m, double min_gap_m,
                                          double way_radius_m);

}  // namespace hilbert_explorer
