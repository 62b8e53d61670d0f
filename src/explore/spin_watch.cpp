#include "hilbert_explorer/explore/spin_watch.h"

#include <cmath>

#include "explorer_ties.h"
#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {
void SpinWatch::Config::validate() const {
  requireField(timeout_s >= 0.0 && std::isfinite(timeout_s), "Explorer::Config::spin_timeout_s", ">= 0 and finite", timeout_s);
  requirePositive("Explorer::Config::spin_max_motion_m", max_motion_m);
  requirePositive("SpinWatch::Config::trail_spacing_m", trail_spacing_m);
  requirePositive("Explorer::Config::back_out_m", back_out_m);
  requireField(trail_length_m >= back_out_m && std::isfinite(trail_length_m), "SpinWatch::Config::trail_length_m",
               ">= back_out_m and finite", trail_length_m);
}

SpinWatch::SpinWatch(const Config& config) : config_((config.validate(), config)) {}

void SpinWatch::restart(const Pose2& pose, double time_s) {
  watching_ = true;
  since_s_ = time_s;
  from_ = pose.position();
}

bool SpinWatch::spinning(const Pose2& pose, double time_s) {
  const Point2 p = pose.position();
  if (trail_.empty() || distance(trail_.back(), p) >= config_.trail_spacing_m) {
    trail_.push_back(p);
    const auto keep = static_cast<std::size_t>(std::ceil(config_.trail_length_m / config_.trail_spacing_m)) + 1;
    while (trail_.size() > keep) trail_.pop_front();
  }
  if (config_.timeout_s <= 0.0) return false;
  if (!watching_ || distance(p, from_) >= config_.max_motion_m) {
    restart(pose, time_s);
    return false;
  }
  if (time_s - since_s_ < config_.timeout_s - detail::kTieTimeS) return false;
  restart(pose, time_s);
  return true;
}

std::vector<Point2> SpinWatch::backOutPath(const Point2& from) const {
  std::vector<Point2> path{from};
  double behind_m = 0.0;
  for (auto it = trail_.rbegin(); it != trail_.rend() && behind_m < config_.back_out_m; ++it) {
    const double step = distance(path.back(), *it);
    if (path.size() == 1 && step < config_.trail_spacing_m) continue;  // where the robot is now
    behind_m += step;
    path.push_back(*it);
  }
  if (path.size() < 2) path.clear();
  return path;
}

}  // namespace hilbert_explorer
