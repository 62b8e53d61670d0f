#pragma once
/// \file grid_traversal.h
/// Exact 2D grid traversal (Amanatides & Woo, "A Fast Voxel Traversal Algorithm for Ray Tracing",
/// Eurographics 1987): every cell a line segment passes through, in order, with the distances at
/// which the segment enters and leaves it. Used by the laser simulator (ray casting on the ground
/// truth) and by occupancy-grid mappers (free-space carving along a beam).
///
/// Geometry: a `GridGeometry` is an axis-aligned grid of `size_x * size_y` square cells of side
/// `resolution_m`; cell (ix, iy) covers
///   [origin_x_m + ix * resolution_m, origin_x_m + (ix + 1) * resolution_m) x
///   [origin_y_m + iy * resolution_m, origin_y_m + (iy + 1) * resolution_m)
/// in the frame of the segment's end points (usually `map`: x right, y up; so iy = 0 is the BOTTOM
/// row, as in a ROS OccupancyGrid; images, whose row 0 is the top, are flipped by the loader).
///
/// Exactness: the next boundary crossing is computed from the cell index, not accumulated, so there
/// is no drift along long walks; cells are reported exactly as the real segment crosses them (no
/// fixed-step marching, no skipped corners).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// Origin, cell size and extent of a regular 2D grid (see the file comment for the cell layout).
struct GridGeometry {
  double origin_x_m = 0.0;    ///< x of the outer corner of cell (0, 0), metres
  double origin_y_m = 0.0;    ///< y of the outer corner of cell (0, 0), metres
  double resolution_m = 0.1;  ///< side of one square cell, metres (> 0)
  int size_x = 0;             ///< number of columns (cells along x), >= 0
  int size_y = 0;             ///< number of rows (cells along y), >= 0

  /// Throws std::invalid_argument naming the field if the geometry is unusable.
  void validate() const;

  /// Width and height of the grid in metres.
  double widthM() const { return size_x * resolution_m; }
  double heightM() const { return size_y * resolution_m; }

  /// Column / row containing a coordinate (may be outside [0, size)). Cell boundaries belong to the
  /// cell above/right of them (floor).
  /// Far outside the int range the index saturates (never undefined behaviour; such cells are
  /// outside every grid), NaN gives INT_MIN.
  int cellX(double x_m) const { return saturatedIndex(std::floor((x_m - origin_x_m) / resolution_m)); }
  int cellY(double y_m) const { return saturatedIndex(std::floor((y_m - origin_y_m) / resolution_m)); }
  static int saturatedIndex(double v) {
    if (!(v >= static_cast<double>(std::numeric_limits<int>::min()))) return std::numeric_limits<int>::min();
    if (v > static_cast<double>(std::numeric_limits<int>::max())) return std::numeric_limits<int>::max();
    return static_cast<int>(v);
  }

  /// Whether (ix, iy) is a cell of the grid.
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < size_x && iy < size_y; }

  /// Whether a point lies inside the closed rectangle covered by the grid.
  bool containsPoint(const Point2& p) const {
    return p.x_m >= origin_x_m && p.y_m >= origin_y_m && p.x_m <= origin_x_m + widthM() &&
           p.y_m <= origin_y_m + heightM();
  }

  /// Centre of cell (ix, iy) in metres.
  Point2 cellCentre(int ix, int iy) const {
    return {origin_x_m + (ix + 0.5) * resolution_m, origin_y_m + (iy + 0.5) * resolution_m};
  }

  /// Row-major index iy * size_x + ix (no bounds check).
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x) + static_cast<std::size_t>(ix);
  }
};

/// Walks the cells crossed by the segment from `start` to `end` (both in metres, in the grid's
/// frame), in order from `start`, calling `visit(ix, iy, t_enter_m, t_exit_m)` once per cell, where
/// `t_*` are distances along the segment from `start` (0 <= t_enter_m <= t_exit_m <= |end - start|).
///
/// Visitor concept: callable as `visit(int ix, int iy, double t_enter_m, double t_exit_m)` and
/// returning either `bool` (false stops the walk right after this cell) or `void` (never stops).
///
/// Rules:
/// - Only cells inside the grid are visited: a segment that starts outside is clipped to the grid
///   (the first visited cell then has t_enter_m > 0); the walk ends where the segment leaves it.
/// - The cell containing `end` is visited (up to t_exit_m = |end - start|), unless `end` lies
///   exactly on its lower/left boundary while the segment moves up/right, so the walk stops on the
///   boundary instead (t intervals are half-open at the far end).
/// - When the segment passes exactly through a cell corner, the walk steps in x first and visits the
///   cell it only touches with t_enter_m == t_exit_m, so thin diagonal walls (8-connected pixel
///   lines) are never leaked through.
/// - A start point exactly on a boundary is assigned to the cell the segment moves into.
/// - A zero-length segment visits the cell containing `start` once, with t = 0, if it is inside.
///
/// Returns true if the walk ran to the end of the segment (or the grid), false if the visitor
/// stopped it.
///
/// Throws std::invalid_argument on an invalid geometry (see GridGeometry::validate), a non-finite
/// end point, or a segment whose length overflows a double (end points ~1e308 apart).
///
/// Complexity: O(number of visited cells) <= |dx|/res + |dy|/res + 2; no allocation.
template <class Visitor>
bool traverseGrid(const GridGeometry& grid, const Point2& start, const Point2& end, Visitor&& visit);

}  // namespace hilbert_explorer

#include "hilbert_explorer/grid_traversal_inl.h"
