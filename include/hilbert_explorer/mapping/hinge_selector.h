#pragma once
/// \file hinge_selector.h
/// Which hinges of a SparseBhm one scan updates, and which map cells must be re-predicted after it
/// (the real-time BHM of the seed paper: convex-hull hinge selection).
///
/// ## Modes (one class, one interface)
/// - `hull` (default): the training points within `sensing_radius_m` of the sensor -> their convex
///   hull H (OpenCV `convexHull`) -> enlarged by the margin m: the region H (+) D(m) (Minkowski sum
///   with a disc of radius m), as a convex polygon that circumscribes it (see ConvexRegion) ->
///   the selected hinges are the lattice hinges inside that polygon.
/// - `box`: the same points' axis-aligned bounding box, grown by m on every side.
/// - `all`: every hinge is solved for and the whole map is re-predicted, as a plain BHM does
///   (SparseBhm::updateAllHinges); the scan's enlarged hull is still computed so that the fused map
///   can grow to cover it.
///
/// ## Margin and the re-prediction region
/// The default margin is the kernel radius r_c = SparseBhm::Config::cutoffRadius(): a hinge whose
/// kernel reaches a training point lies within r_c of it, hence within r_c of H, hence inside the
/// region. So with the default (or any m >= r_c) hull mode solves for exactly the hinges the
/// unrestricted SparseBhm::update(points) solves for, and its posterior is bit-identical to it.
/// The hinges a scan changes are the selected hinges the points reach: all within min(m, r_c) of H
/// (within m when `sensing_radius_m` left points out of H). A cell's prediction depends only on the
/// hinges within r_c of it (and on the global bias, see realtime_hilbert_map.h), so every cell whose
/// prediction can change lies in H (+) D(min(m, r_c) + r_c): that is `reprediction_region`
/// (2 r_c around the hull by default). For `box` it is the box grown by the same distance.
///
/// ## Degenerate scans
/// - no point (or none within the sensing radius): empty regions, nothing selected, nothing
///   re-predicted (SparseBhm then changes nothing either).
/// - one point, or all points identical: H is that point, the region a regular polygon around it
///   circumscribing the disc of radius m (the disc is exactly the set of hinges its kernel reaches).
/// - collinear points: H is a segment, the region a "stadium" (the segment's capsule) polygon.
/// - m = 0: the region is H itself (possibly a point or a segment: then only hinges exactly on it).
///
/// ## Precision
/// OpenCV's convexHull works in float. The points are shifted to the sensor origin before the
/// conversion and the hull's vertices are taken back from the original double points (by index);
/// then the distance of every point to that hull is checked in double and any excess (float
/// round-off, ~1e-6 m) is added to the margin, so the guarantees above hold exactly.
///
/// ## Complexity
/// select(): O(N) to leave out the points deep inside the polygon of the extreme points in eight
/// directions (they cannot change the hull: most of a scan's free points), then O(C log C) for the
/// hull of the C others, O(C V) for the check (V hull vertices), plus O(R V) for the R lattice rows
/// of the region. isSelected(): O(1).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/mapping/training_data.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// Hinge selection strategy; see the file comment.
enum class HingeSelectionMode { kHull, kBox, kAll };

/// "hull", "box" or "all".
std::string toString(HingeSelectionMode mode);
/// Parses "hull", "box" or "all"; throws std::invalid_argument naming the bad value otherwise.
HingeSelectionMode parseHingeSelectionMode(const std::string& name);

/// A convex polygon in the map frame (metres), counter-clockwise, possibly degenerate (no vertex =
/// empty, one vertex = a point, two = a segment). Closed: the boundary belongs to it.
class ConvexRegion {
 public:
  ConvexRegion() = default;
  /// Takes the vertices of a convex polygon in counter-clockwise order (not checked beyond that
  /// they are finite: throws std::invalid_argument otherwise).
  explicit ConvexRegion(std::vector<Point2> ccw_vertices);

  /// The Minkowski sum of the convex polygon `ccw_hull` (0, 1, 2 or more CCW vertices) with a disc
  /// of radius `margin_m` >= 0, as a convex polygon that contains it: each vertex's arc of the
  /// disc is replaced by tangent segments spanning at most `max_arc_step_rad` (in (0, pi/2]), so it
  /// overshoots the exact sum by at most margin_m * (1 / cos(max_arc_step_rad / 2) - 1) (2% at
  /// pi/8). The arcs are split relative to the hull's own edges, so the result rotates and
  /// translates with the hull. O(V + 2 pi / max_arc_step_rad).
  static ConvexRegion enlargedHull(const std::vector<Point2>& ccw_hull, double margin_m, double max_arc_step_rad);
  /// The axis-aligned box [min_x - margin_m, max_x + margin_m] x [min_y - margin_m, max_y + margin_m].
  static ConvexRegion box(double min_x, double min_y, double max_x, double max_y, double margin_m);

  bool empty() const { return vertices_.empty(); }
  const std::vector<Point2>& vertices() const { return vertices_; }
  /// Bounding box (meaningless when empty()).
  double minX() const { return min_x_; }
  double minY() const { return min_y_; }
  double maxX() const { return max_x_; }
  double maxY() const { return max_y_; }
  /// Area in m^2 (0 for degenerate polygons).
  double area() const;

  /// The region's intersection with the horizontal line at `y_m`: false if empty, else
  /// [*x_min_m, *x_max_m]. O(V).
  bool rowInterval(double y_m, double* x_min_m, double* x_max_m) const;
  /// Whether the point is in the (closed) region, consistent with rowInterval(). O(V).
  bool contains(double x_m, double y_m) const;

 private:
  void computeBounds();
  std::vector<Point2> vertices_;
  double min_x_ = 0.0, min_y_ = 0.0, max_x_ = 0.0, max_y_ = 0.0;
};

/// The lattice hinges inside a region, stored as one index interval per lattice row. O(1) lookup.
class HingeSet {
 public:
  HingeSet() = default;
  /// Hinges (i, j) with (i, j) * spacing inside `region`. O(rows * V).
  HingeSet(const ConvexRegion& region, double hinge_spacing_m);
  bool contains(const HingeIndex& h) const {
    if (h.j < j_min_ || h.j >= j_min_ + static_cast<std::int32_t>(rows_.size())) return false;
    const auto& r = rows_[static_cast<std::size_t>(h.j - j_min_)];
    return h.i >= r.first && h.i <= r.second;
  }
  /// Number of lattice hinges in the set (allocated in the map or not).
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  /// Calls f(index) for every hinge, row by row. O(size()).
  void forEach(const std::function<void(const HingeIndex&)>& f) const;

 private:
  std::int32_t j_min_ = 0;
  std::vector<std::pair<std::int32_t, std::int32_t>> rows_;  ///< [i_lo, i_hi] per row (empty if lo > hi)
  std::size_t size_ = 0;
};

/// The outcome of HingeSelector::select for one scan.
struct HingeSelection {
  HingeSelectionMode mode = HingeSelectionMode::kHull;
  /// Hinges inside it are solved for (hull / box); in `all` mode the scan's enlarged hull
  /// (informative: every hinge is solved for).
  ConvexRegion selection_region;
  /// Cells whose centre is inside must be re-predicted (see the file comment). In `all` mode the
  /// whole map is re-predicted; this region then tells the fused map where to grow.
  ConvexRegion reprediction_region;
  /// Lattice hinges inside selection_region (empty in `all` mode: use isSelected()).
  HingeSet hinges;
  std::size_t hull_points = 0;      ///< points that built the hull (within the sensing radius)
  std::size_t excluded_points = 0;  ///< points beyond the sensing radius (still trained on)
  double margin_m = 0.0;            ///< margin actually used (configured + round-off excess)

  /// Whether the update solves for hinge h (always true in `all` mode).
  bool isSelected(const HingeIndex& h) const { return mode == HingeSelectionMode::kAll || hinges.contains(h); }
  /// Whether the whole map must be re-predicted (`all` mode).
  bool repredictEverything() const { return mode == HingeSelectionMode::kAll; }
};

/// Per-scan hinge selection (see the file comment). Stateless between scans; cheap to copy.
class HingeSelector {
 public:
  struct Config {
    HingeSelectionMode mode = HingeSelectionMode::kHull;
    /// Enlargement of the hull (or box), metres, >= 0. Unset: the kernel radius r_c of the BHM,
    /// the smallest margin with which hull mode equals the unrestricted update.
    std::optional<double> hull_margin_m;
    /// Only training points within this distance of the sensor build the hull, metres (> 0; +inf:
    /// all of them, which is what the training data's max range already bounds).
    double sensing_radius_m = 1e300;
    /// Largest angle of disc arc replaced by one polygon edge, rad, in (0, pi/2].
    double max_arc_step_rad = kPi / 8.0;
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  /// `bhm` gives the hinge lattice spacing and the kernel radius. Throws on an invalid config.
  HingeSelector(const Config& config, const SparseBhm::Config& bhm);

  /// Selection for one scan's training points, the sensor at `sensor_origin`. Throws
  /// std::invalid_argument on a non-finite coordinate.
  HingeSelection select(const std::vector<LabelledPoint>& points, const Point2& sensor_origin) const;

  /// The margin m (configured, or r_c).
  double marginM() const { return margin_m_; }
  /// The kernel radius r_c of the BHM.
  double kernelRadiusM() const { return kernel_radius_m_; }
  const Config& config() const { return config_; }

 private:
  Config config_;
  double hinge_spacing_m_;
  double kernel_radius_m_;
  double margin_m_;
  double max_abs_coordinate_m_;  ///< SparseBhm::maxAbsCoordinateM() of the lattice
};

}  // namespace hilbert_explorer
