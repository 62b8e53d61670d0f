#include "hilbert_explorer/explore/obstacle_memory.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/geometry/cell_key.h"

namespace hilbert_explorer {
namespace {

// A mark's key: its cell (of side cell_m), geometry/cell_key.h.
std::int64_t markKey(const Point2& p, double cell_m) {
  // Through int64, as before the shared packing (the low 32 bits are the key's): no undefined
  // double-to-int32 conversion for a point beyond 2^31 cells.
  const auto cx = static_cast<std::int32_t>(static_cast<std::int64_t>(std::floor(p.x_m / cell_m)));
  const auto cy = static_cast<std::int32_t>(static_cast<std::int64_t>(std::floor(p.y_m / cell_m)));
  return static_cast<std::int64_t>(packCellKey(cx, cy));
}
Point2 markCentre(std::int64_t key, double cell_m) {
  const auto k = static_cast<std::uint64_t>(key);
  return {(static_cast<double>(cellKeyX(k)) + 0.5) * cell_m, (static_cast<double>(cellKeyY(k)) + 0.5) * cell_m};
}
void expireMarks(std::unordered_map<std::int64_t, double>& marks, double now_s, double memory_s) {
  for (auto it = marks.begin(); it != marks.end();) it = now_s - it->second > memory_s ? marks.erase(it) : std::next(it);
}

}  // namespace

void ObstacleMemory::Config::validate() const {
  requirePositive("ObstacleMemory::Config::cell_m", cell_m);
  requireNonNegative("Explorer::Config::new_obstacle_range_m", new_obstacle_range_m);
  requirePositive("Explorer::Config::new_obstacle_memory_s", new_obstacle_memory_s);
  requireNonNegative("Explorer::Config::hit_mark_memory_s", hit_mark_memory_s);
}

ObstacleMemory::ObstacleMemory(const Config& config) : config_((config.validate(), config)) {}

std::size_t ObstacleMemory::markNewObstacles(const LaserScan& scan, const MapView& view) {
  if (config_.new_obstacle_range_m <= 0.0) return 0;
  // Two view cells from anything blocked: hits on known walls (noise, the smooth wall band, a
  // pose error of a few centimetres) never land that far inside known-free space.
  const double min_clearance_m = 2.0 * view.geometry().resolution_m;
  const Pose2& T = scan.T_map_sensor;
  std::size_t made = 0;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0 || r > config_.new_obstacle_range_m || scan.isNoReturn(i)) continue;
    const double a = scan.beamAngleInMapRad(i);
    const Point2 hit{T.x_m + r * std::cos(a), T.y_m + r * std::sin(a)};
    const std::int64_t key = markKey(hit, config_.cell_m);
    const auto it = marks_.find(key);
    if (it != marks_.end()) {
      it->second = std::max(it->second, scan.stamp_s);  // seen again: renewed
    } else if (view.classAt(hit) == CellClass::kFree && view.clearanceM(hit) >= min_clearance_m) {
      marks_.emplace(key, scan.stamp_s);
      ++made;
    }
  }
  return made;
}

void ObstacleMemory::markHits(const std::vector<Point2>& hits, double stamp_s) {
  for (const Point2& hit : hits) hit_marks_.emplace(markKey(hit, config_.cell_m), stamp_s);
}

bool ObstacleMemory::markContact(const Point2& p, double stamp_s) {
  return marks_.emplace(markKey(p, config_.cell_m), stamp_s).second;
}

void ObstacleMemory::expire(double now_s) {
  expireMarks(marks_, now_s, config_.new_obstacle_memory_s);
  expireMarks(hit_marks_, now_s, config_.hit_mark_memory_s);
}

std::vector<Point2> ObstacleMemory::centres() const {
  std::vector<Point2> out;
  out.reserve(marks_.size() + hit_marks_.size());
  for (const auto& entry : hit_marks_) out.push_back(markCentre(entry.first, config_.cell_m));
  for (const auto& entry : marks_) out.push_back(markCentre(entry.first, config_.cell_m));
  return out;
}

}  // namespace hilbert_explorer
