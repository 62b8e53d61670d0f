#include "hilbert_explorer/mapping/training_data.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/splitmix64.h"

namespace hilbert_explorer {

void ScanToTrainingData::Config::validate() const {
  requireNonNegative("ScanToTrainingData::Config::min_range_m", min_range_m);
  requirePositive("ScanToTrainingData::Config::max_range_m", max_range_m);
  requireField(max_range_m > min_range_m, "ScanToTrainingData::Config::max_range_m", "> min_range_m",
               max_range_m);
  // At least 1 mm: far below any kernel width, and it keeps the points per beam countable.
  requireField(std::isfinite(free_sample_spacing_m) && free_sample_spacing_m >= 1e-3,
               "ScanToTrainingData::Config::free_sample_spacing_m", "finite and >= 0.001", free_sample_spacing_m);
  requireField(max_range_m / free_sample_spacing_m <= 1e7, "ScanToTrainingData::Config::free_sample_spacing_m",
               "at least max_range_m / 1e7 (at most 1e7 free points per beam)", free_sample_spacing_m);
  requireField(near_hit_free_points >= 0 && near_hit_free_points <= 1000,
               "ScanToTrainingData::Config::near_hit_free_points", "in [0, 1000]", near_hit_free_points);
  requirePositive("ScanToTrainingData::Config::near_hit_free_min_m", near_hit_free_min_m);
  requireField(std::isfinite(near_hit_free_max_m) && near_hit_free_max_m >= near_hit_free_min_m,
               "ScanToTrainingData::Config::near_hit_free_max_m", "finite and >= near_hit_free_min_m",
               near_hit_free_max_m);
}

ScanToTrainingData::ScanToTrainingData(const Config& config) : config_(config) { config_.validate(); }

double ScanToTrainingData::noReturnFreeLengthM(const LaserScan& scan) const {
  // Nothing was seen up to the sensor's own range either: free space ends there.
  return scan.range_max_m > 0.0 ? std::min(config_.max_range_m, scan.range_max_m) : config_.max_range_m;
}

std::vector<UsableBeam> ScanToTrainingData::usableBeams(const LaserScan& scan, TrainingData* counts) const {
  if (!scan.no_return.empty() && scan.no_return.size() != scan.ranges_m.size()) {
    throw std::invalid_argument("LaserScan::no_return has " + std::to_string(scan.no_return.size()) +
                                " flags for " + std::to_string(scan.ranges_m.size()) + " ranges");
  }
  TrainingData local;
  TrainingData& c = counts ? *counts : local;
  std::vector<UsableBeam> beams;
  beams.reserve(scan.ranges_m.size());
  const double min_range_m = std::max(config_.min_range_m, scan.range_min_m);
  const Pose2& T = scan.T_map_sensor;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < 0.0) {
      ++c.dropped_invalid;
      continue;
    }
    const bool no_return = scan.isNoReturn(i) || r >= config_.max_range_m;
    if (no_return && !config_.free_space_from_no_return) {
      ++c.dropped_no_return;
      continue;
    }
    if (!no_return && (r < min_range_m || r == 0.0)) {  // a zero-length beam carries no information
      ++c.dropped_below_min;
      continue;
    }
    const double length_m = no_return ? noReturnFreeLengthM(scan) : r;
    const double angle = scan.beamAngleInMapRad(i);
    beams.push_back({{T.x_m, T.y_m},
                     {T.x_m + length_m * std::cos(angle), T.y_m + length_m * std::sin(angle)},
                     length_m,
                     !no_return});
  }
  c.beams_used = beams.size();
  return beams;
}

namespace {

std::uint64_t bitsOf(double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, sizeof(u));
  return u;
}

// A stream key from a value in whole units of 1 / per_unit (microseconds, micrometres,
// microradians): drivers that carry the same scan differently (a ROS stamp in whole nanoseconds, a
// pose through a tf quaternion) differ far below that and get the same stream. Values too large
// for an integer (or not finite) key by their bits.
std::uint64_t keyOf(double v, double per_unit) {
  const double q = std::round(v * per_unit);
  if (!std::isfinite(q) || std::abs(q) > 9.0e15) return bitsOf(v);
  return static_cast<std::uint64_t>(static_cast<std::int64_t>(q));
}

}  // namespace

std::string toString(ScanToTrainingData::FreePointPlacement placement) {
  return placement == ScanToTrainingData::FreePointPlacement::kShifted ? "shifted" : "stratified";
}

ScanToTrainingData::FreePointPlacement parseFreePointPlacement(const std::string& name) {
  if (name == "shifted") return ScanToTrainingData::FreePointPlacement::kShifted;
  if (name == "stratified") return ScanToTrainingData::FreePointPlacement::kStratified;
  throw std::invalid_argument("free point placement must be 'shifted' or 'stratified' (got '" + name + "')");
}

TrainingData ScanToTrainingData::operator()(const LaserScan& scan) const {
  TrainingData out;
  const std::vector<UsableBeam> beams = usableBeams(scan, &out);
  out.points.reserve(beams.size() * 4);
  const bool shift = config_.free_point_placement == FreePointPlacement::kShifted;
  // The scan's own stream, from the scan itself: the same scan always gets the same offsets.
  std::uint64_t key = keyOf(scan.stamp_s, 1e6);
  for (const double v : {scan.T_map_sensor.x_m, scan.T_map_sensor.y_m, scan.T_map_sensor.theta_rad}) {
    key = streamState(key, keyOf(v, 1e6));
  }
  std::uint64_t state = streamState(config_.seed, key);
  // The near-hit points' own stream (a different key), so that the comb does not depend on them.
  std::uint64_t near_state = streamState(config_.seed, streamState(key, 0x6e6561722d686974ull));
  const double near_span_m = config_.near_hit_free_max_m - config_.near_hit_free_min_m;
  for (const UsableBeam& b : beams) {
    if (b.hit) out.points.push_back({b.end.x_m, b.end.y_m, true});
    const int n_free = std::max(1, static_cast<int>(std::floor(b.length_m / config_.free_sample_spacing_m)));
    const double ux = (b.end.x_m - b.origin.x_m) / b.length_m, uy = (b.end.y_m - b.origin.y_m) / b.length_m;
    const double off = shift ? uniformOpen01(state) : 0.5;
    for (int k = 0; k < n_free; ++k) {
      const double t = b.length_m * (k + off) / n_free;
      out.points.push_back({b.origin.x_m + t * ux, b.origin.y_m + t * uy, false});
    }
    if (!b.hit) continue;
    for (int k = 0; k < config_.near_hit_free_points; ++k) {
      const double back_m = config_.near_hit_free_min_m + near_span_m * uniformOpen01(near_state);
      if (back_m >= b.length_m) continue;
      const double t = b.length_m - back_m;
      out.points.push_back({b.origin.x_m + t * ux, b.origin.y_m + t * uy, false});
    }
  }
  return out;
}

}  // namespace hilbert_explorer
