#pragma once
/// \file driven_space.h
/// Where the robot has been: the cells of the fused map's lattice its centre passed through.
///
/// The robot's disc swept that space without touching anything, so a passage it drove through is
/// passable whatever the map says of it later. The map's walls are smooth over a kernel's length,
/// and with laser noise their uncertain bands grow by a cell now and then: a doorway of 0.6 m (a
/// 0.4 m robot) that was open when the robot came in can close behind it, and the robot, shut in
/// a room or a gap between obstacles, sees no frontier it can reach. The map view (map_view.h,
/// MapViewConfig::driven_space_passable) lets paths through these cells where the robot's own
/// disc overlaps no occupied cell: an uncertain band does not close the way back, a wall or an
/// obstacle mark (something that appeared since) does.
///
/// Block-sparse like the fused map (its resolution and block size): memory grows with the driven
/// area. O(length / resolution) per segment.
#include <cstddef>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_mask.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class DrivenSpace {
 public:
  /// On a lattice of `resolution_m` cells (cell (i, j) covers [i, i + 1) x [j, j + 1) times the
  /// resolution, as the fused map's) in blocks of `block_size_cells`^2; both > 0.
  DrivenSpace(double resolution_m, int block_size_cells);

  /// The robot moved from `from` to `to` (map frame): marks every cell the segment crosses (a
  /// 4-connected trace: geometry/grid_traversal.h), or only
  /// `to`'s cell when the two are more than `max_step_m` apart (a pose that jumped, e.g. a
  /// localisation correction, did not sweep the space between).
  void add(const Point2& from, const Point2& to);
  /// 1 where driven, 0 elsewhere, on a window of the lattice (CV_8U, row = grid row iy).
  cv::Mat window(const GridGeometry& grid) const { return cells_.window(grid); }
  /// Whether the cell holding `p` was driven through.
  bool driven(const Point2& p) const { return cells_.test(p); }
  std::size_t cells() const { return cells_.count(); }

  static constexpr double kMaxStepM = 0.5;

 private:
  BlockMask cells_;
};

}  // namespace hilbert_explorer
