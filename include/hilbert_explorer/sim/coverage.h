#pragma once
/// \file coverage.h
/// Ground-truth coverage: which part of the world a robot can explore, and how much of it the
/// simulated laser has observed.
///
/// Explorable area, for a circular robot of radius r starting at pose s:
///   reachable  = the 4-connected component containing s of the cells where the robot fits
///                (the non-solid space eroded by the footprint, GroundTruthGrid::footprintOffsets;
///                the map border counts as a wall for the robot);
///   explorable = the ground-truth free cells the robot's footprint can cover from a reachable
///                cell (reachable dilated by the same footprint, intersected with the free cells).
/// If the explorable area touches the image border, the world is open (free space runs off the
/// image, as in floor plans whose outside is white): `open_world` is set and a warning recorded.
///
/// Observed: a cell is observed once any non-dropped beam has crossed it (up to and including the
/// true hit, or up to max range). Coverage = observed explorable cells / explorable cells.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hilbert_explorer/sim/ground_truth_grid.h"

namespace hilbert_explorer {

struct ExplorableArea {
  GridGeometry geometry;                ///< the world's grid (grid frame)
  std::vector<std::uint8_t> reachable;  ///< 1 = the robot's centre can be here (cell centre)
  std::vector<std::uint8_t> explorable; ///< 1 = explorable free cell
  std::size_t reachable_cells = 0;
  std::size_t explorable_cells = 0;
  double explorable_area_m2 = 0.0;
  bool open_world = false;
  std::vector<std::string> warnings;
};

/// Computes the explorable area for a robot of `robot_radius_m` (> 0) starting at `start` (map
/// frame), which must be valid (checkStartPose; throws std::invalid_argument otherwise). If the
/// start's own cell centre is too close to a wall, the flood fill starts from the nearest fitting
/// cell of its 3 x 3 neighbourhood. O(cells * footprint cells).
ExplorableArea computeExplorableArea(const GroundTruthGrid& world, const Pose2& start, double robot_radius_m);

/// The observed set and the coverage fraction. Cheap to update from inside a ray cast.
class CoverageTracker {
 public:
  CoverageTracker() = default;
  explicit CoverageTracker(const ExplorableArea& area);

  /// Marks cell `index` (GridGeometry::index) observed. O(1).
  void markObserved(std::size_t index) {
    if (observed_[index]) return;
    observed_[index] = 1;
    if (explorable_[index]) ++observed_explorable_;
  }
  /// 1 = observed (any cell, explorable or not).
  const std::vector<std::uint8_t>& observed() const { return observed_; }
  std::size_t observedExplorableCells() const { return observed_explorable_; }
  std::size_t explorableCells() const { return explorable_cells_; }
  /// observed explorable / explorable, in [0, 1] (0 when nothing is explorable).
  double fraction() const {
    return explorable_cells_ == 0 ? 0.0 : static_cast<double>(observed_explorable_) / static_cast<double>(explorable_cells_);
  }
  /// Observed explorable area, m^2.
  double observedAreaM2() const { return static_cast<double>(observed_explorable_) * cell_area_m2_; }
  void reset();
  bool empty() const { return observed_.empty(); }

 private:
  std::vector<std::uint8_t> explorable_;
  std::vector<std::uint8_t> observed_;
  std::size_t explorable_cells_ = 0;
  std::size_t observed_explorable_ = 0;
  double cell_area_m2_ = 0.0;
};

}  // namespace hilbert_explorer
