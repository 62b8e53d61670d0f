#include "hilbert_explorer/control/pure_pursuit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

namespace {

// Extra arc length searched beyond the lookahead when re-projecting onto the path.
constexpr double kSearchMarginM = 0.5;
// Lowest speed factor of the ramp-down before the goal (so the robot does arrive).
constexpr double kMinSlowFactor = 0.2;

}  // namespace

void PurePursuit::Config::validate() const {
  requirePositive("PurePursuit::Config::lookahead_m", lookahead_m);
  requirePositive("PurePursuit::Config::cruise_speed_mps", cruise_speed_mps);
  requirePositive("PurePursuit::Config::max_angular_speed_radps", max_angular_speed_radps);
  requireField(rotate_in_place_above_rad > 0.0 && rotate_in_place_above_rad <= kPi,
               "PurePursuit::Config::rotate_in_place_above_rad", "in (0, pi]", rotate_in_place_above_rad);
  requirePositive("PurePursuit::Config::goal_tolerance_m", goal_tolerance_m);
  requireNonNegative("PurePursuit::Config::slow_down_m", slow_down_m);
}

PurePursuit::PurePursuit(std::vector<Point2> waypoints, const Config& config) : path_(std::move(waypoints)), config_(config) {
  config_.validate();
  if (path_.empty()) throw std::invalid_argument("PurePursuit: the path has no waypoints");
  cumulative_.reserve(path_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < path_.size(); ++i) {
    if (!std::isfinite(path_[i].x_m) || !std::isfinite(path_[i].y_m)) {
      throw std::invalid_argument("PurePursuit: waypoint " + std::to_string(i) + " is not finite");
    }
    if (i > 0) s += distance(path_[i], path_[i - 1]);
    cumulative_.push_back(s);
  }
}

Point2 PurePursuit::pointAt(double s) const {
  if (s <= 0.0 || path_.size() == 1) return path_.front();
  if (s >= cumulative_.back()) return path_.back();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t j = static_cast<std::size_t>(it - cumulative_.begin());  // s in [cum[j-1], cum[j])
  const double len = cumulative_[j] - cumulative_[j - 1];
  const double u = len > 0.0 ? (s - cumulative_[j - 1]) / len : 0.0;
  return {path_[j - 1].x_m + u * (path_[j].x_m - path_[j - 1].x_m), path_[j - 1].y_m + u * (path_[j].y_m - path_[j - 1].y_m)};
}

VelocityCommand PurePursuit::command(const Pose2& pose) {
  if (done_) return {};
  const double total = pathLengthM();
  // Re-project onto the path, forward from the last projection, within a window.
  if (path_.size() > 1) {
    double best_d2 = std::numeric_limits<double>::infinity();
    double best_s = progress_m_;
    std::size_t best_j = segment_;
    for (std::size_t j = segment_; j + 1 < path_.size(); ++j) {
      if (cumulative_[j] > progress_m_ + config_.lookahead_m + kSearchMarginM) break;
      const Point2& a = path_[j];
      const Point2& b = path_[j + 1];
      const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
      const double len2 = ex * ex + ey * ey;
      double u = len2 > 0.0 ? ((pose.x_m - a.x_m) * ex + (pose.y_m - a.y_m) * ey) / len2 : 0.0;
      u = std::clamp(u, 0.0, 1.0);
      const double px = a.x_m + u * ex - pose.x_m, py = a.y_m + u * ey - pose.y_m;
      const double d2 = px * px + py * py;
      const double s = cumulative_[j] + u * (cumulative_[j + 1] - cumulative_[j]);
      if (d2 < best_d2 && s >= progress_m_) {
        best_d2 = d2;
        best_s = s;
        best_j = j;
      }
    }
    progress_m_ = std::max(progress_m_, best_s);
    segment_ = best_j;
  }
  const Point2& goal = path_.back();
  const double to_goal = distance(goal, pose.position());
  if (total - progress_m_ <= config_.lookahead_m && to_goal <= config_.goal_tolerance_m) {
    done_ = true;
    return {};
  }
  return steerTo(pose, config_.lookahead_m);
}

VelocityCommand PurePursuit::commandWithLookahead(const Pose2& pose, double lookahead_m) const {
  if (done_ || !(lookahead_m > 0.0)) return {};
  return steerTo(pose, lookahead_m);
}

VelocityCommand PurePursuit::steerTo(const Pose2& pose, double lookahead_m) const {
  const double total = pathLengthM();
  const Point2& goal = path_.back();
  const double to_goal = distance(goal, pose.position());
  const Point2 target = pointAt(std::min(progress_m_ + lookahead_m, total));
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  const double dx = target.x_m - pose.x_m, dy = target.y_m - pose.y_m;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double d = std::hypot(lx, ly);
  VelocityCommand cmd;
  if (d < 1e-9) {
    cmd.v_mps = config_.cruise_speed_mps * kMinSlowFactor;
    return cmd;
  }
  const double alpha = std::atan2(ly, lx);
  if (std::abs(alpha) > config_.rotate_in_place_above_rad) {
    cmd.omega_radps = std::copysign(config_.max_angular_speed_radps, alpha);
    return cmd;
  }
  const double kappa = 2.0 * std::sin(alpha) / d;
  double v = config_.cruise_speed_mps * std::cos(alpha);
  if (config_.slow_down_m > 0.0) {
    const double remaining = std::max(total - progress_m_, to_goal);
    v *= std::clamp(remaining / config_.slow_down_m, kMinSlowFactor, 1.0);
  }
  if (std::abs(v * kappa) > config_.max_angular_speed_radps) v = config_.max_angular_speed_radps / std::abs(kappa);
  cmd.v_mps = v;
  cmd.omega_radps = v * kappa;
  return cmd;
}

}  // namespace hilbert_explorer
