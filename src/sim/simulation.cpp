#include "hilbert_explorer/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hilbert_explorer {

namespace {

const Simulation::Config& validated(const Simulation::Config& c) {
  c.validate();
  return c;
}

}  // namespace

void Simulation::Config::validate() const {
  const auto bad = [](const std::string& field, double got) {
    std::ostringstream os;
    os << "Simulation::Config::" << field << " must be finite and > 0 (got " << got << ")";
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(dt_s) || dt_s <= 0.0) bad("dt_s", dt_s);
  if (!std::isfinite(scan_rate_hz) || scan_rate_hz <= 0.0) bad("scan_rate_hz", scan_rate_hz);
  if (!std::isfinite(T_base_sensor.x_m) || !std::isfinite(T_base_sensor.y_m) || !std::isfinite(T_base_sensor.theta_rad)) {
    throw std::invalid_argument("Simulation::Config::T_base_sensor must be finite");
  }
  robot.validate();
  scanner.validate();
}

Simulation::Simulation(std::shared_ptr<const GroundTruthGrid> world, const Pose2& start, const Config& config)
    : world_(world ? std::move(world) : throw std::invalid_argument("Simulation: the world must not be null")),
      config_(validated(config)),
      robot_(world_, start, config_.robot),
      scanner_(config_.scanner),
      area_(computeExplorableArea(*world_, start, config_.robot.radius_m)),
      coverage_(area_) {}

Pose2 Simulation::sensorPose() const {
  const Pose2& p = robot_.pose();
  const Pose2& m = config_.T_base_sensor;
  const double c = std::cos(p.theta_rad), s = std::sin(p.theta_rad);
  return Pose2{p.x_m + c * m.x_m - s * m.y_m, p.y_m + s * m.x_m + c * m.y_m,
               UnicycleRobot::wrapAngle(p.theta_rad + m.theta_rad)};
}

LaserScan Simulation::scan() {
  ++scans_;
  // An explicit scan takes the current time's slot, so step() does not scan that slot again.
  const double t = timeS();
  next_scan_slot_ = std::max(next_scan_slot_,
                             static_cast<std::size_t>(std::floor(t * config_.scan_rate_hz + kTimeEpsS)) + 1);
  return scanner_.scan(*world_, sensorPose(), t, &coverage_);
}

Simulation::StepResult Simulation::step(const VelocityCommand& cmd) {
  StepResult out;
  out.motion = robot_.step(cmd, config_.dt_s);
  ++steps_;
  const double t = timeS();
  if (t * config_.scan_rate_hz + kTimeEpsS >= static_cast<double>(next_scan_slot_)) out.scan = scan();
  return out;
}

}  // namespace hilbert_explorer
