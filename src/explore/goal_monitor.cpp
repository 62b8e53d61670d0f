#include "hilbert_explorer/explore/goal_monitor.h"

#include <algorithm>
#include <cmath>

#include "explorer_ties.h"
#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {
void GoalMonitor::Config::validate() const {
  requirePositive("Explorer::Config::progress_timeout_s", progress_timeout_s);
  requirePositive("Explorer::Config::progress_min_m", progress_min_m);
  requirePositive("Explorer::Config::blacklist_radius_m", blacklist_radius_m);
  requirePositive("GoalMonitor::Config::same_spot_m", same_spot_m);
  requireNonNegative("GoalMonitor::Config::min_dwell_s", min_dwell_s);
}

GoalMonitor::GoalMonitor(const Config& config) : config_((config.validate(), config)) { blacklist_.radius_m = config_.blacklist_radius_m; }

GoalMonitor::Record& GoalMonitor::touch(const Point2& goal, double distance_m, double time_s) {
  // Forget the goals not current within the timeout (a goal chosen again later starts afresh).
  records_.erase(std::remove_if(records_.begin(), records_.end(),
                                [&](const Record& g) { return time_s - g.current_s > config_.progress_timeout_s + detail::kTieTimeS; }),
                 records_.end());
  auto it = std::find_if(records_.begin(), records_.end(),
                         [&](const Record& g) { return distance(g.goal, goal) <= config_.blacklist_radius_m; });
  if (it == records_.end()) {
    records_.push_back({goal, distance_m, time_s, time_s});
    return records_.back();
  }
  if (distance_m < it->best_distance_m - config_.progress_min_m) {
    it->best_distance_m = distance_m;
    it->progress_s = time_s;
  }
  it->current_s = time_s;
  return *it;
}

bool GoalMonitor::timedOut(const Point2& goal, double remaining_m, double time_s) {
  const Record& g = touch(goal, remaining_m, time_s);
  if (time_s - g.progress_s <= config_.progress_timeout_s + detail::kTieTimeS) return false;
  giveUp(goal);
  return true;
}

void GoalMonitor::giveUp(const Point2& goal) {
  blacklist_.points.push_back(goal);
  records_.erase(std::remove_if(records_.begin(), records_.end(),
                                [&](const Record& r) { return distance(r.goal, goal) <= config_.blacklist_radius_m; }),
                 records_.end());
  arrival_.reset();
}

bool GoalMonitor::reachedUnresolved(const Point2& goal, const Point2& robot, std::size_t scans, double time_s) {
  if (arrival_) {
    const Arrival& a = *arrival_;
    if (distance(a.goal, goal) <= config_.blacklist_radius_m && distance(a.robot, robot) <= config_.same_spot_m) {
      if (scans > a.scans && time_s - a.time_s >= config_.min_dwell_s - detail::kTieTimeS) {
        giveUp(goal);
        return true;
      }
      return false;  // no fresh scan yet: the first arrival stands
    }
  }
  arrival_ = Arrival{goal, robot, scans, time_s};
  return false;
}

}  // namespace hilbert_explorer
