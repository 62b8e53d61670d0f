#pragma once
/// \file goal_monitor.h
/// The explorer's progress checker (explorer.h, "Never stuck"): no progress towards a frontier
/// goal for `progress_timeout_s` (explore_lite's 30 s) blacklists the goal.
///
/// Progress is `progress_min_m` less path to go (the plan's remaining path length, not the
/// straight-line distance: a path round a wall first leads away from its goal). A new plan to the
/// same goal (within `blacklist_radius_m` of it) keeps the goal's progress clock: replanning is not
/// progress. Switching is not progress either: a goal keeps its clock and the least path to go it
/// had while it was current at some time within the last `progress_timeout_s`, so a robot that
/// swings between two goals (each choice undoing the other) blacklists them in turn instead of
/// driving for ever. O(goals in the record) per call.
///
/// A goal reached but not resolved: the robot's path to it ended, a scan was integrated where it
/// stands (the explorer takes the next one whatever the travel rule says), and the planner sends
/// it to the same goal again from within `same_spot_m` of where it arrived, `min_dwell_s` or more
/// after it first arrived (a driver whose poses and scans arrive out of step must not make a
/// goal reached twice within a moment). Its scans do not
/// resolve that frontier from here, and waiting would only repeat the same plan at every control
/// step until the progress timeout (on the depot with noise, 9 of 10 planning cycles were such
/// repeats): the goal is blacklisted at once.
#include <optional>
#include <vector>

#include "hilbert_explorer/explore/planner.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class GoalMonitor {
 public:
  struct Config {
    double progress_timeout_s = 30.0;  ///< > 0
    double progress_min_m = 0.25;      ///< > 0: this much less path to go is progress
    double blacklist_radius_m = 0.75;  ///< > 0: goals this close are the same goal
    double same_spot_m = 0.2;          ///< > 0: arrivals this close are from the same spot
    double min_dwell_s = 1.0;          ///< >= 0: reached again only this long after the first arrival
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  explicit GoalMonitor(const Config& config);

  /// A plan to `goal` with `path_m` to go was adopted at `time_s`.
  void adopted(const Point2& goal, double path_m, double time_s) { touch(goal, path_m, time_s); }
  /// The robot follows a plan to `goal` with `remaining_m` to go at `time_s`: false while it makes
  /// progress; true once it has made none for the timeout, and then the goal is blacklisted and its
  /// record (and those within blacklist_radius_m of it) dropped.
  bool timedOut(const Point2& goal, double remaining_m, double time_s);
  /// The robot's path to `goal` ended with the robot at `robot`, after `scans` integrated scans
  /// at `time_s` (file comment): true when that goal was reached before from within same_spot_m
  /// of here, min_dwell_s or more ago, with fewer scans integrated; the goal is then blacklisted (and its records dropped). Else the
  /// arrival is recorded and false returned.
  bool reachedUnresolved(const Point2& goal, const Point2& robot, std::size_t scans, double time_s);
  /// Blacklists `goal` and drops its records (and those within blacklist_radius_m of it).
  void giveUp(const Point2& goal);
  const GoalBlacklist& blacklist() const { return blacklist_; }
  const Config& config() const { return config_; }

 private:
  struct Record {
    Point2 goal;
    double best_distance_m = 0.0;  ///< least path to go since the record began
    double progress_s = 0.0;       ///< when that last shrank by progress_min_m
    double current_s = 0.0;        ///< when the goal was last the current plan's
  };
  /// The record of `goal` (within blacklist_radius_m), fresh or new, updated to `time_s`.
  Record& touch(const Point2& goal, double distance_m, double time_s);

  Config config_;
  GoalBlacklist blacklist_;
  std::vector<Record> records_;
  struct Arrival {
    Point2 goal, robot;
    std::size_t scans = 0;
    double time_s = 0.0;
  };
  std::optional<Arrival> arrival_;  ///< the last one (none before the first, or after giving up)
};

}  // namespace hilbert_explorer
