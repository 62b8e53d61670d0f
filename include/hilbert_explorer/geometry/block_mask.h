#pragma once
/// \file block_mask.h
/// A block-sparse binary layer on an unbounded lattice of square cells of `resolution_m` (cell
/// (i, j) covers [i, i + 1) x [j, j + 1) times the resolution, the fused map's lattice), stored in
/// blocks of `block_size_cells`^2 allocated on first touch (block_index.h): memory grows with the
/// touched area. The cells a beam reached (explore/beam_coverage.h), the cells the robot drove
/// through (explore/driven_space.h). Set and look-up O(1); a window O(window + blocks).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_index.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class BlockMask {
 public:
  /// Both > 0; `what` names the owner in the std::invalid_argument thrown otherwise.
  BlockMask(double resolution_m, int block_size_cells, const char* what = "BlockMask");

  /// Lattice index of a coordinate (floor(v / resolution)).
  std::int32_t cellOf(double v_m) const;
  /// Sets cell (cx, cy); false when it was set already.
  bool set(std::int32_t cx, std::int32_t cy);
  /// Sets the cell holding `p`.
  bool set(const Point2& p) { return set(cellOf(p.x_m), cellOf(p.y_m)); }
  /// Whether the cell holding `p` is set.
  bool test(const Point2& p) const;
  /// 1 where set, 0 elsewhere, on a window of the lattice (CV_8U, row = grid row iy; the window's
  /// origin must lie on the lattice).
  cv::Mat window(const GridGeometry& grid) const;
  /// Cells set.
  std::size_t count() const { return count_; }
  double resolutionM() const { return resolution_m_; }

 private:
  double resolution_m_;
  BlockIndex blocks_;
  std::vector<std::uint8_t> value_;  ///< per cell slot
  std::size_t count_ = 0;
};

}  // namespace hilbert_explorer
