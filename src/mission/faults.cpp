#include "hilbert_explorer/mission/faults.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/grid_mask.h"

namespace hilbert_explorer {
namespace {

// Streams of the mission seed, one per fault (the laser uses the seed itself).
constexpr std::uint64_t kBeamStream = 0x9e3779b97f4a7c15ULL;
constexpr std::uint64_t kLateStream = 0xbf58476d1ce4e5b9ULL;
constexpr std::uint64_t kPoseStream = 0x94d049bb133111ebULL;

// The draws written out (as LaserScanner does), so a seed gives the same faults everywhere.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

double normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}


}  // namespace

void FaultConfig::validate() const {
  requireField(nan_fraction >= 0.0 && nan_fraction <= 1.0, "FaultConfig::nan_fraction", "in [0, 1]", nan_fraction);
  requireField(beam_count_change_every >= 0, "FaultConfig::beam_count_change_every", ">= 0", beam_count_change_every);
  requireField(late_fraction >= 0.0 && late_fraction <= 1.0, "FaultConfig::late_fraction", "in [0, 1]", late_fraction);
  requireNonNegative("FaultConfig::pose_jitter_m", pose_jitter_m);
  requireNonNegative("FaultConfig::pose_jitter_rad", pose_jitter_rad);
  requireNonNegative("FaultConfig::pose_jitter_correlation_s", pose_jitter_correlation_s);
  requireField(obstacle_count >= 0, "FaultConfig::obstacle_count", ">= 0", obstacle_count);
  requireNonNegative("FaultConfig::obstacle_first_s", obstacle_first_s);
  requirePositive("FaultConfig::obstacle_every_s", obstacle_every_s);
  requirePositive("FaultConfig::obstacle_size_m", obstacle_size_m);
  requirePositive("FaultConfig::obstacle_ahead_m", obstacle_ahead_m);
}

bool FaultConfig::any() const {
  return nan_fraction > 0.0 || beam_count_change_every > 0 || late_fraction > 0.0 || pose_jitter_m > 0.0 ||
         pose_jitter_rad > 0.0 || obstacle_count > 0;
}

FaultInjector::FaultInjector(const FaultConfig& config, std::uint64_t seed, const Pose2& T_base_sensor)
    : config_((config.validate(), config)),
      T_base_sensor_(T_base_sensor),
      beam_rng_(seed ^ kBeamStream),
      late_rng_(seed ^ kLateStream),
      pose_rng_(seed ^ kPoseStream) {}

const FaultInjector::Error& FaultInjector::errorAt(double time_s) {
  if (config_.pose_jitter_m <= 0.0 && config_.pose_jitter_rad <= 0.0) return error_;
  if (has_error_ && time_s <= error_time_s_) return error_;  // the same time: the same error
  const double sp = config_.pose_jitter_m, sr = config_.pose_jitter_rad;
  const Error fresh{sp * normal(pose_rng_), sp * normal(pose_rng_), sr * normal(pose_rng_)};
  if (!has_error_ || config_.pose_jitter_correlation_s <= 0.0) {
    error_ = fresh;  // the first error is drawn from the stationary distribution
  } else {
    const double rho = std::exp(-(time_s - error_time_s_) / config_.pose_jitter_correlation_s);
    const double k = std::sqrt(std::max(0.0, 1.0 - rho * rho));
    error_ = {rho * error_.x_m + k * fresh.x_m, rho * error_.y_m + k * fresh.y_m, rho * error_.theta_rad + k * fresh.theta_rad};
  }
  has_error_ = true;
  error_time_s_ = time_s;
  return error_;
}

Pose2 FaultInjector::jittered(const Pose2& T, const Error& e) const {
  return {T.x_m + e.x_m, T.y_m + e.y_m, wrapAngle(T.theta_rad + e.theta_rad)};
}

Pose2 FaultInjector::reportedPose(const Pose2& T_map_base, double time_s) {
  const Error& e = errorAt(time_s);
  const double d2 = e.x_m * e.x_m + e.y_m * e.y_m;
  counts_.pose_error_max_m = std::max(counts_.pose_error_max_m, std::sqrt(d2));
  squared_error_sum_ += d2;
  ++poses_told_;
  counts_.pose_error_rms_m = std::sqrt(squared_error_sum_ / static_cast<double>(poses_told_));
  return jittered(T_map_base, e);
}

std::vector<LaserScan> FaultInjector::deliver(LaserScan scan) {
  ++counts_.scans_taken;
  // Another beam count: every other beam, twice the increment.
  if (config_.beam_count_change_every > 0 &&
      counts_.scans_taken % static_cast<std::size_t>(config_.beam_count_change_every) == 0) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < scan.ranges_m.size(); i += 2, ++kept) {
      scan.ranges_m[kept] = scan.ranges_m[i];
      if (!scan.no_return.empty()) scan.no_return[kept] = scan.no_return[i];
    }
    scan.ranges_m.resize(kept);
    if (!scan.no_return.empty()) scan.no_return.resize(kept);
    scan.angle_increment_rad *= 2.0;
    ++counts_.scans_other_beam_count;
  }
  // Invalid ranges: a driver's NaN or +inf, with no no-return flag (it says nothing).
  if (config_.nan_fraction > 0.0) {
    for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
      if (uniform01(beam_rng_) >= config_.nan_fraction) continue;
      const bool nan = uniform01(beam_rng_) < 0.5;
      scan.ranges_m[i] = nan ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
      if (!scan.no_return.empty()) scan.no_return[i] = 0;
      ++(nan ? counts_.beams_nan : counts_.beams_inf);
    }
  }
  // Localisation error of the scan's time, applied to the base (the sensor moves with it).
  if (config_.pose_jitter_m > 0.0 || config_.pose_jitter_rad > 0.0) {
    const Pose2 T_map_base = scan.T_map_sensor * T_base_sensor_.inverse();
    scan.T_map_sensor = jittered(T_map_base, errorAt(scan.stamp_s)) * T_base_sensor_;
  }
  std::vector<LaserScan> out;
  if (held_) {
    // The held scan goes right after this one (so it arrives older than the scan before it).
    out.push_back(std::move(scan));
    out.push_back(std::move(*held_));
    held_.reset();
    ++counts_.scans_late;
  } else if (config_.late_fraction > 0.0 && uniform01(late_rng_) < config_.late_fraction) {
    held_ = std::move(scan);
  } else {
    out.push_back(std::move(scan));
  }
  counts_.scans_delivered += out.size();
  return out;
}

void FaultInjector::finish() {
  if (held_) ++counts_.scans_undelivered;
  held_.reset();
}

std::optional<Point2> placeObstacleOnPath(const std::vector<Point2>& path, const Point2& robot, double robot_radius_m,
                                          const GroundTruthGrid& world, double ahead_m, double size_m, double min_gap_m,
                                          double way_radius_m) {
  if (path.size() < 2) return std::nullopt;
  // The robot's projection onto the path: segment and arc length.
  double best = std::numeric_limits<double>::infinity(), s_robot = 0.0, s = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Point2& a = path[i];
    const Point2& b = path[i + 1];
    const double len = distance(a, b);
    double u = 0.0;
    if (len > 0.0) {
      u = ((robot.x_m - a.x_m) * (b.x_m - a.x_m) + (robot.y_m - a.y_m) * (b.y_m - a.y_m)) / (len * len);
      u = std::clamp(u, 0.0, 1.0);
    }
    const Point2 p{a.x_m + u * (b.x_m - a.x_m), a.y_m + u * (b.y_m - a.y_m)};
    const double d = distance(p, robot);
    if (d < best) {
      best = d;
      s_robot = s + u * len;
    }
    s += len;
  }
  const double total = s;
  const double target = s_robot + ahead_m;
  if (target + 0.5 * size_m > total) return std::nullopt;
  // Walk to the target arc length.
  std::optional<Point2> spot;
  s = 0.0;
  for (std::size_t i = 0; i + 1 < path.size() && !spot; ++i) {
    const double len = distance(path[i], path[i + 1]);
    if (len > 0.0 && s + len >= target) {
      const double u = (target - s) / len;
      spot = Point2{path[i].x_m + u * (path[i + 1].x_m - path[i].x_m), path[i].y_m + u * (path[i + 1].y_m - path[i].y_m)};
    }
    s += len;
  }
  if (!spot) return std::nullopt;
  // Clear of the robot: the square's nearest point to the robot's centre (sides along the grid axes).
  const Point2 r = world.mapToGrid(robot), c = world.mapToGrid(*spot);
  const double h = 0.5 * size_m;
  const double dx = std::max(0.0, std::abs(r.x_m - c.x_m) - h), dy = std::max(0.0, std::abs(r.y_m - c.y_m) - h);
  if (std::hypot(dx, dy) < robot_radius_m + min_gap_m) return std::nullopt;
  // On free ground: none of the square's cells solid already (nor off the grid).
  GroundTruthGrid with = world;
  const GridGeometry& g = world.geometry();
  const auto cellsIn = [&](const Point2& centre) {
    const int x0 = static_cast<int>(std::ceil((centre.x_m - h - g.origin_x_m) / g.resolution_m - 0.5));
    const int x1 = static_cast<int>(std::floor((centre.x_m + h - g.origin_x_m) / g.resolution_m - 0.5));
    const int y0 = static_cast<int>(std::ceil((centre.y_m - h - g.origin_y_m) / g.resolution_m - 0.5));
    const int y1 = static_cast<int>(std::floor((centre.y_m + h - g.origin_y_m) / g.resolution_m - 0.5));
    return static_cast<std::size_t>(std::max(0, x1 - x0 + 1)) * static_cast<std::size_t>(std::max(0, y1 - y0 + 1));
  };
  const std::size_t added = with.addSolidSquare(*spot, size_m);
  if (added == 0 || added != cellsIn(c)) return std::nullopt;
  if (way_radius_m <= 0.0) return spot;
  // A way round: a disc of way_radius_m reaches from the robot everything it reached before,
  // except where the obstacle itself now stands (its square grown by the disc).
  const int rx = g.cellX(r.x_m), ry = g.cellY(r.y_m);
  const cv::Mat fit0 = fitMask(world.solidView(), way_radius_m);
  if (!g.contains(rx, ry) || fit0.at<std::uint8_t>(ry, rx) == 0) return std::nullopt;
  const cv::Mat before = reachableFrom(fit0, rx, ry);
  const cv::Mat after = reachableFrom(fitMask(with.solidView(), way_radius_m), rx, ry);
  const double lost_within = std::sqrt(2.0) * h + way_radius_m + 1.5 * g.resolution_m;
  for (int iy = 0; iy < g.size_y; ++iy) {
    const std::uint8_t* b = before.ptr<std::uint8_t>(iy);
    const std::uint8_t* a = after.ptr<std::uint8_t>(iy);
    for (int ix = 0; ix < g.size_x; ++ix) {
      if (b[ix] && !a[ix] && distance(g.cellCentre(ix, iy), c) > lost_within) return std::nullopt;
    }
  }
  return spot;
}

}  // namespace hilbert_explorer
