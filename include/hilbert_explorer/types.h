#pragma once
/// \file types.h
/// Small value types shared by every part of hilbert_explorer (mapping, sim, planning, explore, io).
///
/// Frames: `map` (also called world) is the fixed 2D frame of the map, x right, y up, metres;
/// angles are in radians, counter-clockwise from +x. A pose named `T_map_sensor` maps points from
/// the sensor frame into the map frame.

#include <cstdint>
#include <vector>

namespace hilbert_explorer {

/// A planar rigid transform / pose: position in metres and heading in radians.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;
};

/// A 2D point in metres.
struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// One planar laser scan, as a ROS sensor_msgs/LaserScan plus the sensor pose.
///
/// Beam i points at `T_map_sensor.theta_rad + angle_min_rad + i * angle_increment_rad` in the map
/// frame. `ranges_m` may hold NaN, inf, negative or out-of-range values (real sensors do); consumers
/// drop them. A beam with no return is reported at `range_max_m` and, when the producer knows it,
/// flagged in `no_return` (same length as `ranges_m`, or empty when unknown: then a range
/// `>= range_max_m` means no return; with `range_max_m <= 0`, "not set", no beam is a no-return).
struct LaserScan {
  Pose2 T_map_sensor;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  std::vector<double> ranges_m;
  std::vector<std::uint8_t> no_return;  ///< 1 = beam saw nothing within range_max_m
  double stamp_s = 0.0;

  /// Whether beam i returned nothing (flag if present, else range >= range_max_m when that is set).
  bool isNoReturn(std::size_t i) const {
    if (!no_return.empty()) return no_return[i] != 0;
    return range_max_m > 0.0 && ranges_m[i] >= range_max_m;
  }
};

}  // namespace hilbert_explorer
