#pragma once
/// \file pure_pursuit.h
/// A pure-pursuit path follower for a unicycle robot: the one path follower of the project (the
/// simulator's tours and every exploration planner's paths are driven by it).
///
/// The path is the polyline through the waypoints. Each call projects the robot onto the path
/// (searching forward from the last projection only, so a path that crosses itself is followed in
/// order), takes the target point `lookahead_m` further along it, and steers on the arc through the
/// target: curvature kappa = 2 sin(alpha) / d, where alpha is the target's bearing in the robot
/// frame and d its distance. Speed: cruise_speed_mps, scaled by cos(alpha), reduced so that
/// |omega| <= max_angular_speed_radps and so that the robot slows down within `slow_down_m` of the
/// goal. If |alpha| > rotate_in_place_above_rad the robot turns on the spot first.
/// done() once the robot is within goal_tolerance_m of the last waypoint (after passing the others).
///
/// Cost per call: O(segments searched), amortised O(1) along the path.

#include <cstddef>
#include <string>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class PurePursuit {
 public:
  struct Config {
    double lookahead_m = 0.5;                ///< > 0
    double cruise_speed_mps = 0.5;           ///< > 0
    double max_angular_speed_radps = 1.5;    ///< > 0
    double rotate_in_place_above_rad = 1.0;  ///< in (0, pi]
    double goal_tolerance_m = 0.1;           ///< > 0
    double slow_down_m = 0.5;                ///< >= 0: linear ramp-down distance before the goal
    void validate() const;
  };

  /// Throws std::invalid_argument for an empty path or non-finite waypoints.
  PurePursuit(std::vector<Point2> waypoints, const Config& config);

  /// The command for the robot at `pose`; zero once done().
  VelocityCommand command(const Pose2& pose);
  /// The command towards the point `lookahead_m` along the path from the projection of the last
  /// command() call (the projection is not updated): a shorter look-ahead keeps the robot nearer
  /// its path, e.g. where the usual one would cut a corner into a door jamb. Zero once done() or
  /// for a non-positive look-ahead.
  VelocityCommand commandWithLookahead(const Pose2& pose, double lookahead_m) const;
  bool done() const { return done_; }
  /// Arc length of the path, and how far along it the robot's projection is.
  double pathLengthM() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  double progressM() const { return progress_m_; }
  const std::vector<Point2>& waypoints() const { return path_; }

 private:
  Point2 pointAt(double s_m) const;
  VelocityCommand steerTo(const Pose2& pose, double lookahead_m) const;

  std::vector<Point2> path_;
  std::vector<double> cumulative_;  // arc length at each waypoint
  Config config_;
  std::size_t segment_ = 0;         // segment of the last projection
  double progress_m_ = 0.0;
  bool done_ = false;
};

}  // namespace hilbert_explorer
