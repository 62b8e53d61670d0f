#pragma once
/// \file ground_truth_grid.h
/// The simulator's world: a binary grid of solid cells (what beams hit and the robot collides with)
/// plus the ground-truth free cells (what counts as explorable), built from a LoadedMap; and the
/// rules for the robot's start pose.
///
/// Frames: everything public is in the `map` frame (metres, radians). Internally the grid may be
/// rotated by the map origin's yaw (map_server `origin[2]`); `mapToGrid` converts. Cells are
/// indexed as in geometry/grid_geometry.h (iy = 0 the bottom row). The geometry itself (footprints,
/// ray casting, reachability) is geometry/grid_mask.h on the solid mask: the same code the
/// explorer runs on its estimated map.
///
/// Semantics of the cells of a LoadedMap:
/// - 100 (occupied): solid;
/// - 0 (free): free, not solid;
/// - -1 (unknown) and 1..99 (scale mode): solid when Config::unknown_is_solid (default: a map's
///   unknown border, the dungeon maps' walls), else transparent and traversable but never counted
///   as explorable.
/// Outside the image: beams leave the world (no return); the robot's footprint must stay inside the
/// map rectangle (the border acts as a wall for the robot, never for beams).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/geometry/grid_mask.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class GroundTruthGrid {
 public:
  struct Config {
    bool unknown_is_solid = true;  ///< see the file comment
    void validate() const {}
  };

  /// From a loaded map (keeps its start pose, if any, as mapStart()). O(cells).
  explicit GroundTruthGrid(const LoadedMap& map);
  GroundTruthGrid(const LoadedMap& map, const Config& config);
  /// From a raw mask (tests, generated worlds): `solid[geometry.index(ix, iy)] != 0` is solid,
  /// every other cell free. Throws std::invalid_argument on a size mismatch or a bad geometry.
  GroundTruthGrid(const GridGeometry& geometry, std::vector<std::uint8_t> solid, double origin_yaw_rad = 0.0);

  /// Extent and resolution, in the grid frame (== map frame when originYawRad() == 0).
  const GridGeometry& geometry() const { return geometry_; }
  double originYawRad() const { return origin_yaw_rad_; }
  /// 1 = solid, row-major as geometry().index(); the fast path for ray casting.
  const std::vector<std::uint8_t>& solidMask() const { return solid_; }
  /// The solid mask as a GridMask view (grid frame), valid while this object lives.
  GridMask solidView() const { return {geometry_, solid_.data()}; }
  /// 1 = ground-truth free cell (map value 0).
  const std::vector<std::uint8_t>& freeMask() const { return free_; }
  bool isSolid(int ix, int iy) const { return geometry_.contains(ix, iy) && solid_[geometry_.index(ix, iy)] != 0; }
  bool isFree(int ix, int iy) const { return geometry_.contains(ix, iy) && free_[geometry_.index(ix, iy)] != 0; }
  /// Start pose named by the map (YAML `start`, marker), if any.
  const std::optional<Pose2>& mapStart() const { return map_start_; }
  const std::string& mapStartSource() const { return map_start_source_; }

  /// Map frame <-> grid frame (identity when originYawRad() == 0).
  Point2 mapToGrid(const Point2& p_map) const;
  Point2 gridToMap(const Point2& p_grid) const;
  Pose2 mapToGrid(const Pose2& T_map) const;
  Pose2 gridToMap(const Pose2& T_grid) const;

  /// Distance from `origin` (map frame) along heading `angle_rad` to the entry of the first solid
  /// cell, by exact grid traversal; nullopt if there is none within `max_range_m` (a beam that
  /// leaves the map returns nothing). 0 if the origin's cell is solid. O(cells crossed).
  std::optional<double> castRay(const Point2& origin_map, double angle_rad, double max_range_m) const;

  /// Whether a disk of `radius_m` centred at `centre_map` overlaps a solid cell (exact
  /// disk-square test; touching is not overlapping) or is not entirely inside the map rectangle.
  /// O((2 radius / resolution + 2)^2). Throws std::invalid_argument unless radius_m is finite and > 0.
  bool diskCollides(const Point2& centre_map, double radius_m) const;

  /// footprintOffsets (grid_mask.h) at this grid's resolution.
  std::vector<std::pair<int, int>> footprintOffsets(double radius_m) const;

  /// Makes solid the cells whose centres lie in the square of side `size_m` centred at
  /// `centre_map` (sides along the grid axes): an obstacle the map does not show (the simulator's
  /// appearing obstacles, Simulation::addObstacle). The free mask, what counts as explorable, is left
  /// as the map says. Returns how many cells became solid (0 if the square misses the grid or every
  /// cell was solid already). Throws std::invalid_argument unless size_m is finite and > 0 and the
  /// centre finite. O(cells of the square).
  std::size_t addSolidSquare(const Point2& centre_map, double size_m);

 private:
  GridGeometry geometry_;
  double origin_yaw_rad_ = 0.0;
  double cos_yaw_ = 1.0, sin_yaw_ = 0.0;
  std::vector<std::uint8_t> solid_;
  std::vector<std::uint8_t> free_;
  std::optional<Pose2> map_start_;
  std::string map_start_source_;
};

/// The documented default start pose for a robot of `robot_radius_m`: among the connected
/// components (4-connected) of cells where the robot fits, the largest one that does not reach the
/// map border (white space outside a floor plan is not the building) and is not a pocket (under 5 %
/// of the largest component: a closed cupboard of a SLAM map), else the largest of all; in it, the cell farthest from any non-free cell (Euclidean
/// distance transform), ties broken by the distance to the component's centroid, then the lowest
/// index; heading 0. Throws std::runtime_error if
/// the robot fits nowhere. O(cells).
Pose2 defaultStartPose(const GroundTruthGrid& world, double robot_radius_m);

/// The start pose rules: `requested` if given, else the map's own start (YAML `start` or marker),
/// else defaultStartPose. Throws std::invalid_argument naming the pose if it is outside the map or
/// the robot's footprint there overlaps a wall (or the map border).
Pose2 resolveStartPose(const GroundTruthGrid& world, const std::optional<Pose2>& requested, double robot_radius_m);

/// Throws std::invalid_argument naming the pose unless a robot of `robot_radius_m` can stand there.
void checkStartPose(const GroundTruthGrid& world, const Pose2& start, double robot_radius_m);

/// "(x=1.50, y=-2.00, theta=0.00)" for messages.
std::string formatPose(const Pose2& pose);

}  // namespace hilbert_explorer
