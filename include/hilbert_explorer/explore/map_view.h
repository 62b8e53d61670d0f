#pragma once
/// \file map_view.h
/// What every exploration planner sees of the Bayesian Hilbert map: one snapshot per planning
/// cycle, on the fused map's own cells (voxblox's "map view built for planners": planners never
/// touch the map's storage).
///
/// ## Cell classes (thresholds in MapViewConfig)
/// With no global bias (mapping/sparse_bhm.h), the BHM predicts p = 0.5 wherever no data reached,
/// and a single 8 m scan drives the space it crossed below 0.3 and its walls above 0.6 (measured on
/// the dungeon maps; the latent variance does not separate one scan's worth of free space from
/// the unseen space just beyond it, so it is not used):
///   - kOccupied: p >= occupied_min_p;
///   - kFree: p <= free_max_p;
///   - kUncertain: in between, within `wall_band_m` of an occupied cell: the smooth band where the
///     map crosses from free to occupied along every wall. Neither free nor unknown: not driven
///     through and not a frontier (with "p in between = unknown", every wall would be lined with
///     false frontiers);
///   - kUnknown: never predicted, or in between and away from walls: no data, or too little.
///
/// ## Frontiers need beams
/// The map's smoothing reads free a little beyond what the beams saw: into a shadow behind a pillar
/// or a shelf end, which then gives no frontier. Given the explorer's beam coverage
/// (beam_coverage.h, `free_needs_a_beam`), frontierClasses() holds every free cell no beam reached
/// as kUnknown, or as kUncertain within `wall_band_m` of an occupied cell (the end face of a wall
/// seen edge-on: nothing behind it to see). Motion keeps classes(): the smoothed free space next to
/// what was seen is as passable as it was (a doorway half hidden by an obstacle stays open).
///
/// ## Motion: unknown space is an obstacle
/// The robot only drives through known-free space: `blocked` marks every cell that is not kFree,
/// and a footprint pose is safe when a disc of radius robot_radius_m + clearance_margin_m around it
/// overlaps no blocked cell (exact disc-square test, accelerated by a distance transform). Paths
/// (path_search.h) may pass where only robot_radius_m + passage_margin_m is free, at a cost: the
/// BHM's walls are smooth over a kernel's length (0.1-0.2 m each side), so a doorway of a metre
/// can leave less than the full margin of free cells and would otherwise never be passed; and
/// through the cells the robot drove through where its own disc overlaps no occupied cell
/// (driven_space.h: the way back through a doorway the uncertain bands closed). Unknown
/// space is transparent for the sensor models (that is where information is) but never for the
/// robot: a 360-degree, 8 m laser sees the next metre long before the robot gets there, so this
/// costs no coverage and it means no plan ever enters space nobody has looked at (move_base's
/// default of planning through unknown space is what drives frontier explorers into walls).
///
/// ## Frontier-dynamics memory
/// The fused map's frontier dynamics are those of its last refresh only. The planners read a
/// decayed maximum over the recently integrated scans (FrontierDynamicsMemory): at each integrated
/// scan every cell's memory is multiplied by `decay_per_scan` and then raised to the cell's new
/// dynamics where the scan re-predicted it. So a cell that changed k scans ago still counts with
/// weight decay^k: the band of recently revealed space behind the sensor's moving edge stays
/// visible to the planner for a few scans instead of a single one.
///
/// Frames and units: map frame, metres, the fused map's cell lattice. Building a view is
/// O(cells of the map's extent) (block copies, one distance transform).

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_index.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/geometry/grid_mask.h"
#include "hilbert_explorer/mapping/fused_map.h"
#include "hilbert_explorer/mapping/hinge_selector.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class BeamCoverage;
class DrivenSpace;

/// Class of one view cell (see the file comment).
enum class CellClass : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2, kUncertain = 3 };

struct MapViewConfig {
  double free_max_p = 0.35;         ///< p <= this is free, in (0, 0.5)
  double occupied_min_p = 0.6;      ///< p >= this is occupied, in (0.5, 1)
  double wall_band_m = 0.2;         ///< in-between cells this close to an occupied one are kUncertain, >= 0
  double robot_radius_m = 0.2;      ///< the robot's disc footprint, > 0
  double clearance_margin_m = 0.1;  ///< kept free around the footprint when planning motion, >= 0
  /// The least margin a path may keep, in a passage too narrow for clearance_margin_m (a doorway
  /// the map's smooth walls make look narrower than it is), in [0, clearance_margin_m].
  double passage_margin_m = 0.02;
  /// With the explorer's beam coverage (beam_coverage.h): for the frontiers a free cell no beam
  /// reached is unknown, or uncertain near a wall, so the space the map's smoothing spreads free
  /// into (behind a pillar, round a shelf end) gives frontiers (file comment).
  bool free_needs_a_beam = true;
  /// With the explorer's driven space (driven_space.h): a cell the robot's centre passed through
  /// is passable for paths (isPassable) where the robot's own disc overlaps no occupied cell, so
  /// a doorway the map's uncertain bands close behind the robot still leads back out.
  bool driven_space_passable = true;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// robot_radius_m + clearance_margin_m: the disc that must stay in free space.
  double safetyRadiusM() const { return robot_radius_m + clearance_margin_m; }
  /// robot_radius_m + passage_margin_m: the disc a path's every point keeps in free space.
  double passageRadiusM() const { return robot_radius_m + passage_margin_m; }
};

/// Decayed maximum of the fused map's frontier dynamics over the integrated scans (file comment).
/// Sparse on the fused map's lattice (its resolution and block size); O(cells of a scan's region)
/// per update, no work for the rest of the map (the decay is applied lazily by scan stamps).
class FrontierDynamicsMemory {
 public:
  /// `decay_per_scan` in [0, 1]: 0 = the last scan only (the fused map's own layer), 1 = no decay.
  FrontierDynamicsMemory(const FusedMap::Config& map_config, double decay_per_scan);
  /// One integrated scan: decay, then max with the map's dynamics inside `region` (the scan's
  /// re-prediction region, HingeSelection::reprediction_region).
  void update(const FusedMap& map, const ConvexRegion& region);
  /// The memory on a window of the map's lattice (0 outside what was ever updated), CV_32F.
  cv::Mat window(const GridGeometry& grid) const;
  double decayPerScan() const { return decay_; }

 private:
  double resolution_m_;
  double decay_;
  std::uint32_t scan_ = 0;
  BlockIndex blocks_;
  std::vector<float> value_;          ///< per cell slot: the value at stamp_
  std::vector<std::uint32_t> stamp_;  ///< per cell slot: the scan of value_
};

/// One planning cycle's snapshot of the map (see the file comment). Cheap to move, not to copy.
class MapView {
 public:
  /// Builds the view over the map's extent grown by `pad_m` (so that frontiers at the edge of the
  /// allocated blocks have unknown neighbours inside the view). `fd_memory` may be null (zeros).
  /// The cells holding a point of `seen_obstacles` (map frame; points outside the view are ignored)
  /// are kOccupied whatever the map predicts: laser hits on something the map has not learned yet
  /// (an obstacle that appeared where the map is confident of free space: the Explorer's obstacle
  /// marks, explorer.h). O(points) on top of the rest.
  /// `beam_coverage` (may be null: every cell counts as covered) says which cells a beam reached
  /// (MapViewConfig::free_needs_a_beam). `driven` (may be null: none) is where the robot has been
  /// (MapViewConfig::driven_space_passable); O(driven cells x footprint cells) on top.
  MapView(const FusedMap& map, const FrontierDynamicsMemory* fd_memory, const MapViewConfig& config, double pad_m = 1.0,
          const std::vector<Point2>& seen_obstacles = {}, const BeamCoverage* beam_coverage = nullptr,
          const DrivenSpace* driven = nullptr);

  const GridGeometry& geometry() const { return geometry_; }
  const MapViewConfig& config() const { return config_; }
  /// Per cell (Mat row = grid row iy): CV_8U CellClass, CV_32F p, variance, entropy (nats),
  /// frontier-dynamics memory; CV_8U blocked (1 = not free).
  const cv::Mat& classes() const { return class_; }
  /// The classes frontiers are found on (frontiers.h): classes() but for the free cells no beam
  /// reached (file comment, `free_needs_a_beam`), which are unknown there, or uncertain near a wall.
  const cv::Mat& frontierClasses() const { return frontier_class_; }
  const cv::Mat& p() const { return p_; }
  const cv::Mat& variance() const { return variance_; }
  const cv::Mat& entropy() const { return entropy_; }
  const cv::Mat& frontierMemory() const { return fd_; }
  const cv::Mat& blocked() const { return blocked_; }
  GridMask blockedMask() const { return {geometry_, blocked_.ptr<std::uint8_t>(0)}; }

  /// Class of the cell holding a point (kUnknown outside the view).
  CellClass classAt(const Point2& p) const;
  /// Distance from `origin` (map frame) along heading `angle_rad` to the entry of the first
  /// kOccupied cell, by exact grid traversal (geometry/grid_traversal.h, as the simulator's laser
  /// casts on the ground truth); nullopt if there is none within `max_range_m` or the ray leaves
  /// the view first. 0 if the origin's cell is occupied. Unknown cells let the ray through.
  /// O(cells crossed). Throws std::invalid_argument for a non-finite angle or a negative or
  /// non-finite range.
  std::optional<double> castRay(const Point2& origin, double angle_rad, double max_range_m) const;
  /// Whether a disc of config().safetyRadiusM() centred at `c` overlaps no blocked cell and lies
  /// inside the view (exact disc-square test; O(1) away from obstacles through the distance field).
  bool isSafe(const Point2& c) const { return isSafe(c, config_.safetyRadiusM()); }
  /// The same for any radius <= config().safetyRadiusM() + one cell (other radii: exact slow path).
  bool isSafe(const Point2& c, double radius_m) const;
  /// CV_8U 255 / 0: the driven cells whose robot disc (robot_radius_m) overlaps no kOccupied cell
  /// (file comment of driven_space.h); all 0 without driven space.
  const cv::Mat& drivenPassable() const { return driven_; }
  /// Whether the cell holding `c` is drivenPassable (false outside the view).
  bool isDrivenPassable(const Point2& c) const;
  /// Whether a path may pass through `c`: the passage disc (passageRadiusM) is safe there, or its
  /// cell is drivenPassable. What the path search's configuration space holds (path_search.h).
  bool isPassable(const Point2& c) const;
  /// Distance from the cell holding `c` to the nearest blocked cell's centre, metres (0 if blocked
  /// or outside). An estimate within one cell diagonal of the true clearance.
  double clearanceM(const Point2& c) const;
  /// The distance field behind isSafe / clearanceM, CV_32F metres (cell centre to nearest blocked
  /// cell centre, the view border counting as blocked).
  const cv::Mat& distanceField() const { return distance_; }
  /// Cells per class.
  std::size_t countOf(CellClass c) const { return counts_[static_cast<int>(c)]; }

 private:
  GridGeometry geometry_;
  MapViewConfig config_;
  cv::Mat class_, frontier_class_, p_, variance_, entropy_, fd_, blocked_, distance_, driven_;
  std::size_t counts_[4] = {0, 0, 0, 0};
};

}  // namespace hilbert_explorer
