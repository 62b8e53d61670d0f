#pragma once
/// \file fused_map.h
/// The global fused map of a real-time Bayesian Hilbert Map: the map products on a fine regular
/// grid, re-predicted only where a scan can have changed them.
///
/// ## Grid and storage
/// Cell (cx, cy) (any integers) is the square [cx, cx + 1) x [cy, cy + 1) * `resolution_m`, centre
/// ((cx + 0.5), (cy + 0.5)) * resolution_m, in the map frame. Cells are stored in square blocks of
/// `block_size_cells`^2, allocated when a refresh first reaches them, so memory grows with the
/// explored area (not a bounding box). Per cell (float): occupancy probability p, latent predictive
/// variance, entropy H(p) = -p ln p - (1-p) ln(1-p) in nats, frontier dynamics, and whether it was
/// ever predicted. 17 bytes per cell.
///
/// ## Unknown cells
/// A cell never predicted (in no allocated block, or allocated but outside every refresh) reads as
/// unknown: p = 0.5, entropy ln 2 (the maximum), variance `Config::unknown_variance`, frontier
/// dynamics 0, predicted = false.
///
/// ## Refresh = one step
/// refresh(region, predictor) re-predicts the cells whose centre is inside `region` (a
/// ConvexRegion, e.g. HingeSelection::reprediction_region) and rewrites all their products; every
/// other cell is left untouched (bit-identical), so the cost is O(cells in region), independent of
/// the map size. refreshAll() re-predicts every allocated cell (the plain-BHM comparison). With a
/// SparseBhm as predictor both go block by block through SparseBhm::predictBlock (equal to
/// per-cell SparseBhm::predict up to round-off; stored as float, the products almost always agree
/// bit for bit), several times faster than per-cell prediction.
///
/// ## Frontier dynamics
/// |P_t - P_{t-1}| of the last step: at a re-predicted cell the change of its stored (float) p in
/// that refresh (from 0.5 for a cell seen for the first time); 0 everywhere else. It is kept per
/// step, not decayed: it is exactly the seed paper's "change between two consecutive maps", it says
/// where the latest scan taught the map something (what an exploration planner rewards), and a
/// decayed version would have to touch the whole map each step (or mix stale history in). A
/// planner that wants memory can accumulate it itself. The reset costs nothing: each block stamps
/// the step its values belong to and reads 0 when that is not the current step.
///
/// ## Exports
/// Windows (any GridGeometry) as cv::Mat copies, sampled at the map cell containing each window
/// cell's centre (an exact copy when the window is aligned with the map's cells, see
/// cellWindow()); an OccupancyGrid (nav_msgs/OccupancyGrid layout and values, plain C++). Pictures
/// are drawn by viz/map_pictures.h.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/block_index.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/geometry/occupancy_grid.h"
#include "hilbert_explorer/mapping/hinge_selector.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"

namespace hilbert_explorer {

/// The products of one fused-map cell.
struct FusedCell {
  float p_occupied = 0.5f;
  float variance = 0.0f;
  float entropy = 0.0f;            ///< nats
  float frontier_dynamics = 0.0f;  ///< |P_t - P_{t-1}| of the last step
  bool predicted = false;          ///< false: never predicted (unknown)
};

/// A window of the fused map: CV_32F (p_occupied, variance, entropy, frontier_dynamics) and CV_8U
/// (predicted: 1 or 0) matrices, size_y x size_x of the geometry, row 0 = lowest y.
struct FusedMapWindow {
  GridGeometry geometry;
  cv::Mat p_occupied;
  cv::Mat variance;
  cv::Mat entropy;
  cv::Mat frontier_dynamics;
  cv::Mat predicted;
};

/// How probabilities become occupancy-grid values (-1 unknown, 0..100).
struct OccupancyGridConfig {
  /// false: a known cell gets round(100 p) in 0..100; true: 100 if p >= occupied_threshold, 0 if
  /// p <= free_threshold, -1 in between (what map_server's trinary mode produces).
  bool trinary = false;
  double free_threshold = 0.196;    ///< trinary mode (map_server's default free_thresh)
  double occupied_threshold = 0.65; ///< trinary mode (map_server's default occupied_thresh)
  /// Cells whose latent variance exceeds this are -1 (too uncertain to call); +inf: off.
  double max_known_variance = std::numeric_limits<double>::infinity();
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Window -> occupancy grid. -1 for cells never predicted, cells the BHM's data never reached (it
/// predicts exactly p = 0.5 there), cells above max_known_variance, and the trinary middle band.
OccupancyGrid toOccupancyGrid(const FusedMapWindow& window, const OccupancyGridConfig& config = {});

class FusedMap {
 public:
  struct Config {
    double resolution_m = 0.1;   ///< cell side; finer than the hinge spacing (RealTimeHilbertMap checks)
    int block_size_cells = 32;   ///< cells per block side (memory granularity)
    /// Latent variance read at never-predicted cells (RealTimeHilbertMap sets the BHM's prior
    /// predictive variance at a hinge). >= 0.
    double unknown_variance = 1.0;
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  /// Predictor of one cell centre (map frame, metres).
  using CellPredictor = std::function<BhmPrediction(double x_m, double y_m)>;

  /// What one refresh did.
  struct RefreshStats {
    std::size_t cells = 0;           ///< cells re-predicted
    std::size_t new_blocks = 0;      ///< blocks allocated by it
    double max_change = 0.0;         ///< largest frontier-dynamics value written
  };

  FusedMap();  ///< default Config
  explicit FusedMap(const Config& config);

  /// Allocates (as unknown) the blocks holding a cell whose centre is inside `region`; returns how
  /// many were new. O(cells in region).
  std::size_t allocate(const ConvexRegion& region);
  /// One step: re-predicts every cell whose centre is inside `region`, allocating blocks as
  /// needed; everything else untouched. O(cells in region * predictor cost).
  RefreshStats refresh(const ConvexRegion& region, const CellPredictor& predictor);
  /// With a SparseBhm; `changed_by_last_update`: of the cells inside `region`, re-predict only
  /// those whose prediction the BHM's last update can have changed (a hinge it solved for lies
  /// within their kernel band; SparseBhm::predictBlock's last_update_only) and leave the others,
  /// which keep exactly their value, untouched. Exact without the BHM's global bias (its default);
  /// RealTimeHilbertMap uses it then (what it skips: docs/benchmarks.md, "Mapping").
  RefreshStats refresh(const ConvexRegion& region, const SparseBhm& bhm, bool changed_by_last_update = false);
  /// Throws std::invalid_argument if `region` reaches beyond the cells this map can index
  /// (|coordinate| < 1e9 cells); refresh() and allocate() would throw the same. Lets a caller check
  /// before it changes anything else.
  void requireInReach(const ConvexRegion& region) const;
  /// One step re-predicting every allocated cell. O(numCells() * predictor cost).
  RefreshStats refreshAll(const CellPredictor& predictor);
  RefreshStats refreshAll(const SparseBhm& bhm);

  /// The products at the cell containing a point (unknown if never predicted). O(1).
  FusedCell at(double x_m, double y_m) const;
  /// Copies of all products over a window. O(window cells).
  FusedMapWindow window(const GridGeometry& grid) const;
  /// The window aligned with the map's cells that covers [min_x_m, max_x_m] x [min_y_m, max_y_m].
  GridGeometry cellWindow(double min_x_m, double min_y_m, double max_x_m, double max_y_m) const;
  /// The aligned window covering every allocated block (0 x 0 if none).
  GridGeometry extent() const;
  /// Window -> occupancy grid (see toOccupancyGrid).
  OccupancyGrid toOccupancyGrid(const GridGeometry& grid, const OccupancyGridConfig& config = {}) const;

  /// Refreshes so far (the frontier dynamics belong to the last one).
  std::uint64_t step() const { return step_; }
  std::size_t numBlocks() const { return blocks_.size(); }
  /// Cells in allocated blocks.
  std::size_t numCells() const { return p_.size(); }
  /// Cells predicted at least once.
  std::size_t numPredictedCells() const { return predicted_cells_; }
  /// Bytes held by the cell layers, the block index and the refresh scratch.
  std::size_t memoryBytes() const;
  const Config& config() const { return config_; }

 private:
  std::int64_t allocateBlock(std::int32_t bx, std::int32_t by, std::size_t* new_blocks);
  /// Calls f(block, slot_of_first_cell, cx0, cx1, cy) for each row segment of the region's cells
  /// that lies within one block, allocating blocks.
  using SegmentVisitor = std::function<void(std::size_t, std::size_t, std::int32_t, std::int32_t, std::int32_t)>;
  void forRegionSegments(const ConvexRegion& region, std::size_t* new_blocks, const SegmentVisitor& f);
  void writeCell(std::size_t slot, float p_occupied, float variance, float entropy, RefreshStats* stats);
  void writeSegment(std::size_t first, const float* p, const float* var, const float* ent, const std::uint8_t* changed,
                    std::size_t n, RefreshStats* stats);
  void stampBlock(std::size_t block);
  /// A row segment of a refresh: its block, the slot of its first cell, its cells [cx0, cx1] x cy.
  struct Segment {
    std::size_t block, first;
    std::int32_t cx0, cx1, cy;
  };

  Config config_;
  float unknown_entropy_ = 0.0f;
  std::uint64_t step_ = 0;
  std::size_t predicted_cells_ = 0;
  BlockIndex blocks_;
  std::vector<std::uint64_t> fd_step_;  ///< per block: the step its frontier-dynamics values belong to
  std::vector<float> p_, var_, ent_, fd_;  ///< per cell slot (BlockIndex::slot)
  std::vector<std::uint8_t> known_;
  // Scratch of refresh(region, bhm), kept to allocate nothing per scan once warm.
  std::vector<Segment> segments_;
  std::vector<std::pair<int, int>> spans_;
  std::vector<float> pred_p_, pred_var_, pred_ent_;
  std::vector<std::uint8_t> pred_changed_;
};

}  // namespace hilbert_explorer
