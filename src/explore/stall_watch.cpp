#include "hilbert_explorer/explore/stall_watch.h"

#include <cmath>

#include "explorer_ties.h"
#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

void StallWatch::Config::validate() const {
  requireField(timeout_s >= 0.0 && std::isfinite(timeout_s), "Explorer::Config::stall_timeout_s", ">= 0 and finite", timeout_s);
  requirePositive("Explorer::Config::stall_min_speed_mps", min_speed_mps);
  requirePositive("Explorer::Config::stall_max_motion_m", max_motion_m);
}

StallWatch::StallWatch(const Config& config) : config_((config.validate(), config)) {}

bool StallWatch::stalled(const Pose2& pose, double time_s, const VelocityCommand& cmd) {
  if (config_.timeout_s <= 0.0 || std::abs(cmd.v_mps) < config_.min_speed_mps) {
    watching_ = false;
    return false;
  }
  if (!watching_ || distance(pose.position(), from_.position()) >= config_.max_motion_m) {
    watching_ = true;  // (re)start the watch here: the robot moves, or has just been told to
    since_s_ = time_s;
    from_ = pose;
    return false;
  }
  if (time_s - since_s_ < config_.timeout_s - detail::kTieTimeS) return false;
  watching_ = false;
  return true;
}

}  // namespace hilbert_explorer
