#pragma once
/// \file obstacle_memory.h
/// What the explorer knows is in the way although the map does not hold it yet (explorer.h,
/// "Something new in the way"): the explorer's obstacle layer. Every view is built with its marks
/// as occupied cells (MapView `seen_obstacles`), so planners, the blocked-path check and the
/// safety look-ahead all see them.
///
/// Three kinds of marks, one per cell of side `Config::cell_m` (the fused map's cells):
/// - **new obstacles**: a scan hit within `new_obstacle_range_m` of the sensor in a cell the view
///   holds free, two view cells or more from anything blocked (hits on known walls never land that
///   far inside free space); a later hit in the cell renews it; it expires after
///   `new_obstacle_memory_s` without one.
/// - **contacts**: where a stalled robot's disc would go (stall_watch.h); kept like new obstacles.
/// - **hits**: raw hits the safety look-ahead stopped for (safety_governor.h); kept
///   `hit_mark_memory_s` and never renewed: they make the next cycle plan round the thing, the map
///   and the other marks remember it.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class MapView;

class ObstacleMemory {
 public:
  struct Config {
    double cell_m = 0.1;                  ///< > 0: side of a mark's cell (the fused map's resolution)
    double new_obstacle_range_m = 2.0;    ///< >= 0: hits this close are checked against the view (0: never)
    double new_obstacle_memory_s = 10.0;  ///< > 0: a new-obstacle or contact mark without a hit this long expires
    double hit_mark_memory_s = 3.0;       ///< >= 0: how long a hit mark lives
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  explicit ObstacleMemory(const Config& config);

  /// New-obstacle marks from `scan` (on the explorer's grids) against `view` (file comment); marks
  /// already there that a hit falls in are renewed to the scan's stamp. Returns the marks made.
  /// O(beams).
  std::size_t markNewObstacles(const LaserScan& scan, const MapView& view);
  /// Hit marks at `hits`, stamped `stamp_s` (a cell already hit-marked keeps its stamp).
  void markHits(const std::vector<Point2>& hits, double stamp_s);
  /// A contact mark at `p`, stamped `stamp_s`; false when its cell is already marked so.
  bool markContact(const Point2& p, double stamp_s);
  /// Drops the marks past their memory at `now_s`. O(marks).
  void expire(double now_s);
  /// The centres of the live marks' cells: hit marks first, in no particular order. O(marks).
  std::vector<Point2> centres() const;
  std::size_t size() const { return marks_.size() + hit_marks_.size(); }
  const Config& config() const { return config_; }

 private:
  Config config_;
  std::unordered_map<std::int64_t, double> marks_;      ///< cell key -> stamp of its last hit (new obstacles, contacts)
  std::unordered_map<std::int64_t, double> hit_marks_;  ///< cell key -> stamp of the stop
};

}  // namespace hilbert_explorer
