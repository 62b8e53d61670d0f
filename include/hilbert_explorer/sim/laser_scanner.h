#pragma once
/// \file laser_scanner.h
/// A simulated planar laser range finder on a GroundTruthGrid: exact ray casting (Amanatides-Woo
/// grid traversal, grid_traversal.h) with optional Gaussian range noise and beam dropout, seeded.
///
/// Beam geometry (as a CARMEN FLASER / ROS LaserScan): beam i points at
///   T_map_sensor.theta_rad + angle_min_rad + i * angle_increment_rad,
///   angle_min_rad = -fov_rad / 2,  angle_increment_rad = fov_rad / num_beams,
/// so 180 beams over pi are 1 degree apart from theta - pi/2 (the Intel log's layout) and 360 beams
/// over 2 pi cover the circle without a duplicate.
///
/// Range of beam i: the distance to the entry of the first solid cell (exact with respect to the
/// grid's squares), plus N(0, range_noise_stddev_m), clamped to [range_min_m, range_max_m]. A beam
/// that hits nothing within range_max_m, whose noisy range reaches range_max_m, or that drops out
/// (probability dropout_probability) is a no-return: reported at range_max_m and flagged in
/// LaserScan::no_return; with Config::border_is_solid a beam that leaves the map hits its border.
/// A sensor inside a solid cell hits at range 0 on every beam: range_min_m
/// plus the noise (clamped to range_min_m from below).
///
/// Randomness: a std::mt19937_64 (bit-exact on every platform) seeded with Config::seed, with the
/// uniform and normal draws implemented here (Box-Muller), so a seed gives the same scans
/// everywhere the maths library agrees. Draw order: per beam, dropout (if > 0) then noise (if > 0
/// and the beam hit).
///
/// Cost: O(sum over beams of cells crossed), about 1.3 range / resolution cells per beam; no
/// allocation when reusing a LaserScan (scanInto).

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "hilbert_explorer/sim/coverage.h"
#include "hilbert_explorer/sim/ground_truth_grid.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class LaserScanner {
 public:
  struct Config {
    int num_beams = 360;                            ///< >= 1
    double fov_rad = 2.0 * kPi;  ///< (0, 2 pi]
    double range_min_m = 0.0;                       ///< >= 0, < range_max_m
    double range_max_m = 8.0;                       ///< > 0
    double range_noise_stddev_m = 0.0;              ///< >= 0
    double dropout_probability = 0.0;               ///< in [0, 1]
    /// A beam that leaves the map within range hits its border (the world ends there) instead of
    /// returning nothing. Off by default (a map's outside is open space for the laser); exploration
    /// missions turn it on (mission/mission.h), so the explorer never sees free space where the robot
    /// cannot go.
    bool border_is_solid = false;
    std::uint64_t seed = 1;
    /// Throws std::invalid_argument naming the field.
    void validate() const;
  };

  LaserScanner();
  explicit LaserScanner(const Config& config);

  /// One scan from `T_map_sensor` (map frame) at time `stamp_s`. If `coverage` is given, every
  /// cell crossed by a non-dropped beam (up to and including its true hit) is marked observed.
  LaserScan scan(const GroundTruthGrid& world, const Pose2& T_map_sensor, double stamp_s = 0.0,
                 CoverageTracker* coverage = nullptr);
  /// Same, reusing `out`'s storage.
  void scanInto(const GroundTruthGrid& world, const Pose2& T_map_sensor, double stamp_s, LaserScan& out,
                CoverageTracker* coverage = nullptr);

  /// Restarts the random sequence.
  void reseed(std::uint64_t seed);
  /// Beams dropped out (Config::dropout_probability) since construction: reported as no-returns,
  /// so only the simulator knows them apart from beams that saw nothing.
  std::size_t beamsDroppedOut() const { return dropped_out_; }
  const Config& config() const { return config_; }
  double angleMinRad() const { return -0.5 * config_.fov_rad; }
  double angleIncrementRad() const { return config_.fov_rad / config_.num_beams; }

 private:
  double uniform01();
  double normal();

  Config config_;
  std::vector<double> cos_, sin_;  // beam directions in the sensor frame
  std::mt19937_64 rng_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
  std::size_t dropped_out_ = 0;
};

}  // namespace hilbert_explorer
