#pragma once
/// \file beam_coverage.h
/// Which cells a beam has reached: the union of the integrated scans' visibility fans.
///
/// The continuous map is smooth over its kernel's length (0.2-0.5 m), so it reads free a little
/// beyond the space the beams crossed: into the shadow behind a pillar or a shelf end, round a wall
/// end, into a narrow gap. There no frontier appears (free cells next to free cells) although no
/// beam ever looked, and an explorer stops with that space unseen. BeamCoverage keeps, on the
/// fused map's cell lattice, the cells inside the triangle (sensor, end of beam i, end of beam
/// i + 1) of two consecutive valid beams of an integrated scan (a beam's end: its hit, or the free
/// length of a no-return beam; up to two invalid beams between two valid ones are bridged: a
/// dropout's neighbours saw what lies between), and the robot's footprint disc. The triangles
/// close the gaps between the beams at long range (360 beams are 0.14 m apart at 8 m), so the
/// covered region has holes only where something shadowed it. The map view (map_view.h) finds
/// frontiers as if a free cell not covered were unknown; motion keeps the map's own classes.
///
/// Block-sparse like the fused map (its block size): memory grows with the seen area.
/// O(cells of the scan's fan) per scan (OpenCV polygon fills on a window of the scan's extent).
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_mask.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class BeamCoverage {
 public:
  /// On a lattice of `resolution_m` cells (cell (i, j) covers [i, i + 1) x [j, j + 1) times the
  /// resolution, as the fused map's) in blocks of `block_size_cells`^2; both > 0.
  BeamCoverage(double resolution_m, int block_size_cells);

  /// Adds the fans of `scan` and a disc of `footprint_radius_m` (0: none) round the sensor, as the
  /// map's training data reads the beams (training_data.h): a range that is not finite or is
  /// negative is invalid; a no-return beam, or one of `max_range_m` or more, ends
  /// `no_return_length_m` from the sensor (0: such beams are invalid).
  void addScan(const LaserScan& scan, double max_range_m, double no_return_length_m, double footprint_radius_m);
  /// 1 where covered, 0 elsewhere, on a window of the lattice (CV_8U, row = grid row iy).
  cv::Mat window(const GridGeometry& grid) const { return cells_.window(grid); }
  /// Whether the cell holding `p` is covered.
  bool covered(const Point2& p) const { return cells_.test(p); }
  /// Covered cells, for tests and reports.
  std::size_t coveredCells() const { return cells_.count(); }

 private:
  BlockMask cells_;
};

}  // namespace hilbert_explorer
