#pragma once
/// \file scan_intake.h
/// The explorer's first part for every input (explorer.h): puts what a driver hands over on fixed
/// grids, counts what the scans look like, and decides which scans are worth mapping.
///
/// - **Input grids** (ScanIntake): ranges and beam angles to float32 (what a sensor_msgs/LaserScan
///   carries), poses to 1 nm and 1 nrad (heading wrapped to (-pi, pi]), times to 1 us on the
///   explorer's clock, which counts from its first input (scan or pose). Drivers that carry the
///   same measurements in other representations then give bit-identical inputs. O(beams) per scan.
/// - **Scan health** (ScanHealth): NaN / inf / negative ranges, no-return beams, beam-count changes,
///   scans out of stamp order; counted for every scan, integrated or not. O(beams) per scan.
/// - **Integration gate** (IntegrationGate): a scan is mapped when the sensor moved or turned enough
///   since the last mapped one (the first always is). O(1).
/// - **No-return filter** (noReturnBeamsThroughWalls): a no-return beam whose free stretch crosses
///   a wall the view holds is not used (it would clear a line through the wall). O(cells crossed).
#include <cstddef>
#include <optional>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class MapView;

/// What the explorer saw of the scans it received (all of them, integrated or not): what a
/// driver's faults look like from here (mission/faults.h injects them in the simulator).
struct ScanHealth {
  std::size_t scans = 0;                   ///< received
  std::size_t beams = 0;                   ///< received, over all scans
  std::size_t beams_invalid = 0;           ///< NaN, inf or negative ranges: never trained on
  std::size_t beams_no_return = 0;         ///< valid ranges flagged as no-return (or at range_max_m)
  std::size_t scans_other_beam_count = 0;  ///< scans whose beam count is not the first scan's
  std::size_t scans_out_of_order = 0;      ///< stamped before a scan received earlier
  double max_lateness_s = 0.0;             ///< the most such a scan was older than the newest one
};

/// Input grids and scan health (file comment).
class ScanIntake {
 public:
  /// A driver's time on the explorer's clock: seconds since the first input, on a 1 us grid.
  double onClock(double time_s);
  /// `p` on the 1 nm / 1 nrad grid, heading wrapped (non-finite values stay as they are).
  static Pose2 onGrid(const Pose2& p);
  /// The scan on the grids, its stamp on the explorer's clock, counted in health(). Throws
  /// std::invalid_argument for a non-finite sensor pose or `no_return` flags whose count is not
  /// that of the ranges, counting nothing.
  LaserScan take(const LaserScan& measured);
  /// Whether the scan last taken is the newest so far by stamp (a late scan is not).
  bool lastWasNewest() const { return last_newest_; }
  /// The newest stamp taken so far, on the explorer's clock (0 before the first scan).
  double newestStampS() const { return newest_stamp_s_; }
  const ScanHealth& health() const { return health_; }

 private:
  std::optional<double> clock_origin_s_;  ///< the first input's time: the origin of the clock
  ScanHealth health_;
  std::size_t first_beam_count_ = 0;
  double newest_stamp_s_ = 0.0;
  bool last_newest_ = false;
};

/// Which scans are mapped: the first, then each one whose sensor moved `min_travel_m` or turned
/// `min_turn_rad` since the last one mapped (the rule of laser SLAM front ends: the map's cost per
/// metre of travel stays bounded whatever the scan rate). Ties within 1e-6 m / rad count as met.
class IntegrationGate {
 public:
  IntegrationGate(double min_travel_m, double min_turn_rad) : min_travel_m_(min_travel_m), min_turn_rad_(min_turn_rad) {}
  /// Whether a scan from `T_map_sensor` is due.
  bool due(const Pose2& T_map_sensor) const;
  /// A scan from `T_map_sensor` was mapped.
  void integrated(const Pose2& T_map_sensor) { last_ = T_map_sensor; }

 private:
  double min_travel_m_, min_turn_rad_;
  std::optional<Pose2> last_;
};

/// The no-return beams of `scan` whose free stretch of `length_m` from the sensor crosses a cell
/// that `view` holds occupied, in beam order. O(cells along those beams).
std::vector<std::size_t> noReturnBeamsThroughWalls(const LaserScan& scan, const MapView& view, double length_m);

}  // namespace hilbert_explorer
