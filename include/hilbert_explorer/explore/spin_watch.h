#pragma once
/// \file spin_watch.h
/// Notices a robot that stays where it is while the explorer runs: turning on the spot as its
/// plans keep changing, or held by the safety governor in a gap it cannot leave (a robot wedged
/// between shelves turned at +-1.5 rad/s for minutes; the stall watch, stall_watch.h, does not see
/// it, since nothing drives it forwards). Less than `max_motion_m` of motion for `timeout_s` is a
/// spin; the explorer then backs out the way it came: the trail of positions the robot drove
/// through (one every `trail_spacing_m`), followed back for `back_out_m` (explorer.h).
///
/// O(1) per step amortised; the trail holds the last trail_length_m / trail_spacing_m + 1 points
/// (at least trail_length_m of path).
#include <cstddef>
#include <deque>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class SpinWatch {
 public:
  struct Config {
    double timeout_s = 10.0;        ///< >= 0 and finite (0: never a spin)
    double max_motion_m = 0.15;     ///< > 0: less motion than this over the timeout is none
    double trail_spacing_m = 0.1;   ///< > 0: the trail's points are this far apart
    double back_out_m = 1.0;        ///< > 0: how far back along the trail a back-out move goes
    double trail_length_m = 3.0;    ///< >= back_out_m: at least this much of the trail is kept
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  explicit SpinWatch(const Config& config);

  /// The robot is at `pose` at `time_s` (non-decreasing): extends the trail and returns true when
  /// it has moved less than max_motion_m since timeout_s ago (the watch then starts afresh).
  bool spinning(const Pose2& pose, double time_s);
  /// The way back: from `from` through the trail's points, newest first, until back_out_m of
  /// them are behind (fewer when the trail is shorter); empty when the trail has no point
  /// farther than trail_spacing_m from `from`.
  std::vector<Point2> backOutPath(const Point2& from) const;
  /// Starts the watch afresh at `pose` (the trail is kept).
  void restart(const Pose2& pose, double time_s);
  const std::deque<Point2>& trail() const { return trail_; }

 private:
  Config config_;
  std::deque<Point2> trail_;
  bool watching_ = false;
  double since_s_ = 0.0;
  Point2 from_;
};

}  // namespace hilbert_explorer
