#pragma once
/// \file stall_watch.h
/// Notices a robot that does not move although it is told to (a bumper, a wheel against something
/// no sensor saw; in the simulator, a collision): a command of at least `min_speed_mps` forwards or
/// backwards held for `timeout_s` while the measured pose moved less than `max_motion_m` is a
/// stall. The explorer then marks the point beyond the disc in the direction of travel
/// (obstacle_memory.h), stops and replans, so the robot turns away instead of pushing on until the
/// goal's progress timeout. O(1) per step.
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class StallWatch {
 public:
  struct Config {
    double timeout_s = 1.0;        ///< >= 0 and finite (0: never a stall)
    double min_speed_mps = 0.05;   ///< > 0: slower commands are not watched
    double max_motion_m = 0.02;    ///< > 0: less motion than this over the timeout is none
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  explicit StallWatch(const Config& config);

  /// Watches `cmd`, given at `pose` at `time_s` (non-decreasing): true when it has been held
  /// since timeout_s ago with less than max_motion_m of motion (the watch then starts afresh).
  bool stalled(const Pose2& pose, double time_s, const VelocityCommand& cmd);
  /// Stops watching (nothing is commanded).
  void reset() { watching_ = false; }

 private:
  Config config_;
  bool watching_ = false;
  double since_s_ = 0.0;
  Pose2 from_;
};

}  // namespace hilbert_explorer
