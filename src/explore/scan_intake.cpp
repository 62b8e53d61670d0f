#include "hilbert_explorer/explore/scan_intake.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "explorer_ties.h"
#include "hilbert_explorer/explore/map_view.h"

namespace hilbert_explorer {
namespace {

constexpr double kPoseGridPerM = 1e9;    // 1 nm
constexpr double kAngleGridPerRad = 1e9;  // 1 nrad
constexpr double kTimeGridPerS = 1e6;    // 1 us
double snap(double v, double per_unit) { return std::isfinite(v) ? std::round(v * per_unit) / per_unit : v; }
// float32 and back: what a sensor_msgs/LaserScan carries (non-finite values stay as they are).
double asFloat32(double v) { return std::isfinite(v) ? static_cast<double>(static_cast<float>(v)) : v; }

}  // namespace

double ScanIntake::onClock(double time_s) {
  if (!clock_origin_s_) clock_origin_s_ = time_s;
  return snap(time_s - *clock_origin_s_, kTimeGridPerS);
}

Pose2 ScanIntake::onGrid(const Pose2& p) {
  return {snap(p.x_m, kPoseGridPerM), snap(p.y_m, kPoseGridPerM),
          std::isfinite(p.theta_rad) ? snap(wrapAngle(p.theta_rad), kAngleGridPerRad) : p.theta_rad};
}

LaserScan ScanIntake::take(const LaserScan& measured) {
  const Pose2& pose = measured.T_map_sensor;
  if (!std::isfinite(pose.x_m) || !std::isfinite(pose.y_m) || !std::isfinite(pose.theta_rad)) {
    throw std::invalid_argument("Explorer::addScan: sensor pose " + std::to_string(pose.x_m) + ", " + std::to_string(pose.y_m) +
                                ", " + std::to_string(pose.theta_rad) + " is not finite");
  }
  if (!measured.no_return.empty() && measured.no_return.size() != measured.ranges_m.size()) {
    throw std::invalid_argument("Explorer::addScan: LaserScan::no_return has " + std::to_string(measured.no_return.size()) +
                                " flags for " + std::to_string(measured.ranges_m.size()) + " ranges");
  }
  LaserScan scan = measured;
  scan.T_map_sensor = onGrid(pose);
  scan.angle_min_rad = asFloat32(scan.angle_min_rad);
  scan.angle_increment_rad = asFloat32(scan.angle_increment_rad);
  scan.range_min_m = asFloat32(scan.range_min_m);
  scan.range_max_m = asFloat32(scan.range_max_m);
  for (double& r : scan.ranges_m) r = asFloat32(r);
  scan.stamp_s = onClock(scan.stamp_s);
  if (health_.scans == 0) {
    first_beam_count_ = scan.ranges_m.size();
    newest_stamp_s_ = scan.stamp_s;
  }
  ++health_.scans;
  health_.beams += scan.ranges_m.size();
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0) {
      ++health_.beams_invalid;
    } else if (scan.isNoReturn(i)) {
      ++health_.beams_no_return;
    }
  }
  if (scan.ranges_m.size() != first_beam_count_) ++health_.scans_other_beam_count;
  if (scan.stamp_s < newest_stamp_s_) {
    ++health_.scans_out_of_order;
    health_.max_lateness_s = std::max(health_.max_lateness_s, newest_stamp_s_ - scan.stamp_s);
  }
  last_newest_ = scan.stamp_s >= newest_stamp_s_;
  newest_stamp_s_ = std::max(newest_stamp_s_, scan.stamp_s);
  return scan;
}

bool IntegrationGate::due(const Pose2& s) const {
  if (!last_) return true;
  const bool moved = distance(s.position(), last_->position()) >= min_travel_m_ - detail::kTieLengthM;
  const bool turned = std::abs(wrapAngle(s.theta_rad - last_->theta_rad)) >= min_turn_rad_ - detail::kTieAngleRad;
  return moved || turned;
}

std::vector<std::size_t> noReturnBeamsThroughWalls(const LaserScan& scan, const MapView& view, double length_m) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!scan.isNoReturn(i) || !std::isfinite(scan.ranges_m[i])) continue;
    if (view.castRay(scan.T_map_sensor.position(), scan.beamAngleInMapRad(i), length_m)) out.push_back(i);
  }
  return out;
}

}  // namespace hilbert_explorer
