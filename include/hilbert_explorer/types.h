#pragma once
/// \file types.h
/// Small value types shared by every part of hilbert_explorer (mapping, sim, planning, explore, io).
///
/// Namespace rule: everything public is in `hilbert_explorer`; implementation details of a header
/// live in `hilbert_explorer::detail`, those of a .cpp file in an anonymous namespace.
///
/// Frames: `map` (also called world) is the fixed 2D frame of the map, x right, y up, metres;
/// angles are in radians, counter-clockwise from +x. A pose named `T_map_sensor` maps points from
/// the sensor frame into the map frame: p_map = T_map_sensor * p_sensor, and
/// T_map_sensor = T_map_base * T_base_sensor.

#include <cmath>
#include <cstdint>
#include <vector>

namespace hilbert_explorer {

/// pi, the one spelling of it in the project.
inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi]. Non-finite input stays non-finite.
inline double wrapAngle(double angle_rad) {
  double a = std::remainder(angle_rad, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// A 2D point in metres.
struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

/// Point algebra (a point is also the vector from the origin to it). O(1).
inline Point2 operator+(const Point2& a, const Point2& b) { return {a.x_m + b.x_m, a.y_m + b.y_m}; }
inline Point2 operator-(const Point2& a, const Point2& b) { return {a.x_m - b.x_m, a.y_m - b.y_m}; }
inline Point2 operator*(double s, const Point2& p) { return {s * p.x_m, s * p.y_m}; }
/// Length of the vector `p`, metres (std::hypot: no overflow for large coordinates).
inline double norm(const Point2& p) { return std::hypot(p.x_m, p.y_m); }
/// Euclidean distance between two points, metres; the same as norm(a - b), to the bit.
inline double distance(const Point2& a, const Point2& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m); }

/// A planar rigid transform / pose: position in metres and heading in radians.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double theta_rad = 0.0;

  /// This transform applied to a point: R(theta) p + t.
  Point2 transform(const Point2& p) const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {x_m + c * p.x_m - s * p.y_m, y_m + s * p.x_m + c * p.y_m};
  }
  /// Composition: (*this * b) maps b's child frame into this pose's parent frame
  /// (T_map_sensor = T_map_base * T_base_sensor). The heading is wrapped to (-pi, pi].
  Pose2 operator*(const Pose2& b) const {
    const Point2 t = transform({b.x_m, b.y_m});
    return {t.x_m, t.y_m, wrapAngle(theta_rad + b.theta_rad)};
  }
  /// The inverse transform: inverse() * (*this) is the identity.
  Pose2 inverse() const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {-(c * x_m + s * y_m), s * x_m - c * y_m, wrapAngle(-theta_rad)};
  }
  Point2 position() const { return {x_m, y_m}; }
};

/// A velocity command in the robot's frame (a ROS geometry_msgs/Twist restricted to the plane).
struct VelocityCommand {
  double v_mps = 0.0;        ///< forward speed, m/s
  double omega_radps = 0.0;  ///< yaw rate, rad/s (counter-clockwise positive)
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
  /// Direction of beam i in the map frame, rad (not wrapped).
  double beamAngleInMapRad(std::size_t i) const {
    return T_map_sensor.theta_rad + angle_min_rad + static_cast<double>(i) * angle_increment_rad;
  }
};

}  // namespace hilbert_explorer
