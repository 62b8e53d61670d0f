#include "hilbert_explorer/sim/unicycle_robot.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hilbert_explorer {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Collision samples per step beyond which a step is refused (a dt far too large for the map).
constexpr double kMaxChecksPerStep = 1e7;
// Below this |x| sinc(x) = sin(x)/x is evaluated by its series (relative error < 1e-17).
constexpr double kSincSeriesBelow = 1e-4;

[[noreturn]] void bad(const std::string& field, const std::string& req, double got) {
  std::ostringstream os;
  os << "UnicycleRobot::Config::" << field << " must be " << req << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

double sinc(double x) {
  if (std::abs(x) < kSincSeriesBelow) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

void UnicycleRobot::Config::validate() const {
  const auto finite_ge0 = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!std::isfinite(radius_m) || radius_m <= 0.0) bad("radius_m", "finite and > 0", radius_m);
  if (!finite_ge0(max_linear_speed_mps)) bad("max_linear_speed_mps", "finite and >= 0", max_linear_speed_mps);
  if (!finite_ge0(max_reverse_speed_mps)) bad("max_reverse_speed_mps", "finite and >= 0", max_reverse_speed_mps);
  if (!finite_ge0(max_angular_speed_radps)) bad("max_angular_speed_radps", "finite and >= 0", max_angular_speed_radps);
  if (!std::isfinite(collision_check_step_m) || collision_check_step_m <= 0.0) {
    bad("collision_check_step_m", "finite and > 0", collision_check_step_m);
  }
  if (!std::isfinite(contact_tolerance_m) || contact_tolerance_m <= 0.0) {
    bad("contact_tolerance_m", "finite and > 0", contact_tolerance_m);
  }
}

UnicycleRobot::UnicycleRobot(std::shared_ptr<const GroundTruthGrid> world, const Pose2& start)
    : UnicycleRobot(std::move(world), start, Config()) {}

UnicycleRobot::UnicycleRobot(std::shared_ptr<const GroundTruthGrid> world, const Pose2& start, const Config& config)
    : world_(std::move(world)), config_(config) {
  config_.validate();
  check_step_m_ = std::min(config_.collision_check_step_m, config_.radius_m);
  if (world_) check_step_m_ = std::min(check_step_m_, 0.5 * world_->geometry().resolution_m);
  setPose(start);
}

double UnicycleRobot::wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

void UnicycleRobot::setPose(const Pose2& pose) {
  if (world_) {
    checkStartPose(*world_, pose, config_.radius_m);
  } else if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad)) {
    throw std::invalid_argument("robot pose " + formatPose(pose) + " is not finite");
  }
  pose_ = pose;
  pose_.theta_rad = wrapAngle(pose.theta_rad);
}

VelocityCommand UnicycleRobot::clamp(const VelocityCommand& cmd) const {
  VelocityCommand out;
  out.v_mps = std::clamp(cmd.v_mps, -config_.max_reverse_speed_mps, config_.max_linear_speed_mps);
  out.omega_radps = std::clamp(cmd.omega_radps, -config_.max_angular_speed_radps, config_.max_angular_speed_radps);
  return out;
}

Pose2 UnicycleRobot::integrate(const Pose2& p, double v, double omega, double dt) {
  const double half = 0.5 * omega * dt;
  const double chord = v * dt * sinc(half);
  const double heading = p.theta_rad + half;
  return Pose2{p.x_m + chord * std::cos(heading), p.y_m + chord * std::sin(heading), wrapAngle(p.theta_rad + omega * dt)};
}

bool UnicycleRobot::collides(const Pose2& pose) const {
  return world_ && world_->diskCollides(Point2{pose.x_m, pose.y_m}, config_.radius_m);
}

UnicycleRobot::StepResult UnicycleRobot::step(const VelocityCommand& cmd, double dt_s) {
  if (!std::isfinite(cmd.v_mps) || !std::isfinite(cmd.omega_radps)) {
    throw std::invalid_argument("UnicycleRobot::step: command (v, omega) must be finite");
  }
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw std::invalid_argument("UnicycleRobot::step: dt_s must be finite and > 0 (got " + std::to_string(dt_s) + ")");
  }
  StepResult result;
  result.applied = clamp(cmd);
  const double v = result.applied.v_mps, w = result.applied.omega_radps;
  const double path = std::abs(v) * dt_s;
  time_s_ += dt_s;

  double s_free = 1.0;  // fraction of the step that is collision-free
  if (world_ && path > 0.0) {
    // Only part of a long step needs checking: an arc repeats after one full circle, and a straight
    // drive longer than the map's diagonal must have hit its border (a wall for the robot).
    const GridGeometry& g = world_->geometry();
    const double extent_m = std::hypot(g.widthM(), g.heightM()) + 2.0 * config_.radius_m + check_step_m_;
    const double circle_m = w != 0.0 ? std::abs(v) * 2.0 * kPi / std::abs(w) : extent_m;
    const double check_m = std::min(path, std::min(circle_m, extent_m));
    const double n_d = std::max(1.0, std::ceil(check_m / check_step_m_));
    if (n_d > kMaxChecksPerStep) {
      throw std::invalid_argument("UnicycleRobot::step: dt_s " + std::to_string(dt_s) +
                                  " sweeps too far to check for collisions (" + std::to_string(check_m) +
                                  " m); use smaller steps");
    }
    const auto n = static_cast<int>(n_d);
    const double fraction = check_m / path;  // of the step covered by the checks
    for (int k = 1; k <= n; ++k) {
      const double s = fraction * static_cast<double>(k) / n;
      if (!collides(integrate(pose_, v, w, s * dt_s))) continue;
      double lo = fraction * static_cast<double>(k - 1) / n, hi = s;  // lo free, hi colliding
      // Bisect to the contact tolerance, or until lo and hi are adjacent doubles.
      for (int it = 0; it < 200 && (hi - lo) * path > config_.contact_tolerance_m; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        if (collides(integrate(pose_, v, w, mid * dt_s))) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      s_free = lo;
      result.blocked = true;
      break;
    }
  }
  pose_ = integrate(pose_, v, w, s_free * dt_s);
  result.distance_m = s_free * path;
  path_length_m_ += result.distance_m;
  ++steps_;
  if (result.blocked) {
    ++blocked_steps_;
    if (!last_blocked_) ++collision_events_;
  }
  last_blocked_ = result.blocked;
  return result;
}

}  // namespace hilbert_explorer
