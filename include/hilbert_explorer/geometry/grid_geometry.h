#pragma once
/// \file grid_geometry.h
/// The one regular-grid geometry of the project: origin, square cell size and extent. Every grid
/// (ground truth, fused-map windows, prediction grids, planner views, occupancy grids) uses it.
///
/// Cell (ix, iy) covers
///   [origin_x_m + ix * resolution_m, origin_x_m + (ix + 1) * resolution_m) x
///   [origin_y_m + iy * resolution_m, origin_y_m + (iy + 1) * resolution_m)
/// in its frame (usually `map`: x right, y up), so iy = 0 is the BOTTOM row, as in a ROS
/// OccupancyGrid (images, whose row 0 is the top, are flipped when read or drawn). Row-major
/// storage: index = iy * size_x + ix. A cv::Mat laid out on a GridGeometry has rows = size_y and
/// cols = size_x with Mat row iy = grid row iy.

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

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
  void validate() const {
    if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
      throw std::invalid_argument("GridGeometry::resolution_m must be finite and > 0 (got " +
                                  std::to_string(resolution_m) + ")");
    }
    if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m)) {
      throw std::invalid_argument("GridGeometry::origin_x_m/origin_y_m must be finite");
    }
    if (size_x < 0) throw std::invalid_argument("GridGeometry::size_x must be >= 0 (got " + std::to_string(size_x) + ")");
    if (size_y < 0) throw std::invalid_argument("GridGeometry::size_y must be >= 0 (got " + std::to_string(size_y) + ")");
  }

  /// Width and height of the grid in metres.
  double widthM() const { return size_x * resolution_m; }
  double heightM() const { return size_y * resolution_m; }
  /// size_x * size_y.
  std::size_t numCells() const { return static_cast<std::size_t>(size_x) * static_cast<std::size_t>(size_y); }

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

  /// Centre of cell (ix, iy) in metres, and its coordinates separately.
  Point2 cellCentre(int ix, int iy) const { return {cellCentreX(ix), cellCentreY(iy)}; }
  double cellCentreX(int ix) const { return origin_x_m + (ix + 0.5) * resolution_m; }
  double cellCentreY(int iy) const { return origin_y_m + (iy + 0.5) * resolution_m; }

  /// Row-major index iy * size_x + ix (no bounds check).
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(size_x) + static_cast<std::size_t>(ix);
  }
};

/// The grid of cell size `resolution_m` whose cells cover the box [lo, hi] grown by `margin_m` on
/// every side, its origin on the lattice of that size (a multiple of resolution_m). Throws
/// std::invalid_argument for a resolution that is not > 0 or a grid of over 2e8 cells (800 MB per
/// float layer: far beyond any building), saying how many. O(1).
inline GridGeometry gridCovering(const Point2& lo, const Point2& hi, double resolution_m, double margin_m) {
  constexpr double kMaxCells = 2e8;
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("grid resolution " + std::to_string(resolution_m) + " m must be > 0");
  }
  GridGeometry g;
  g.resolution_m = resolution_m;
  g.origin_x_m = std::floor((lo.x_m - margin_m) / resolution_m) * resolution_m;
  g.origin_y_m = std::floor((lo.y_m - margin_m) / resolution_m) * resolution_m;
  const double w = std::ceil((hi.x_m + margin_m - g.origin_x_m) / resolution_m);
  const double h = std::ceil((hi.y_m + margin_m - g.origin_y_m) / resolution_m);
  if (!(w * h <= kMaxCells)) {
    throw std::invalid_argument("a grid of " + std::to_string(resolution_m) + " m gives " + std::to_string(w) + " x " +
                                std::to_string(h) + " cells (over 2e8): raise the resolution");
  }
  g.size_x = static_cast<int>(w);
  g.size_y = static_cast<int>(h);
  return g;
}

}  // namespace hilbert_explorer
