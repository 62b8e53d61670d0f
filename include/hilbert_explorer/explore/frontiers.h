#pragma once
/// \file frontiers.h
/// Frontiers of a MapView (Yamauchi 1997): known-free cells with an unknown 4-neighbour, grouped
/// into 8-connected clusters; clusters shorter than `min_size_m` (cells x resolution, as
/// explore_lite measures them) are dropped as noise. Uncertain cells (the band along walls, see
/// map_view.h) are neither free nor unknown, so walls never make frontiers. The band also eats
/// `wall_band_m` of an opening's frontier at each wall it meets (a 0.8 m door seen from a room
/// leaves 0.4 m): for the size test only, a cluster counts the uncertain cells next to unknown
/// space within the band's width of its cells when they lie at two ends at least (two separate
/// groups: an opening's sides; one group is a wall beside a speck) (`count_wall_band`); its cells
/// and size stay its own; off by default (FrontierConfig). O(cells within the band's width of a
/// small cluster) per small cluster.
///
/// O(cells of the view).

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

struct FrontierConfig {
  double min_size_m = 0.5;  ///< drop clusters shorter than this (cells x resolution), >= 0
  /// The size test counts the wall band at a cluster's ends (file comment). Off by default: on the
  /// dungeon maps the extra small openings cost the frontier planners path (docs/benchmarks.md,
  /// "Realistic maps", second round).
  bool count_wall_band = false;
  void validate() const;
};

/// One frontier cluster.
struct Frontier {
  int id = 0;                       ///< index in the detectFrontiers() result
  std::vector<std::int32_t> cells;  ///< view cell indices (geometry().index(ix, iy))
  Point2 centroid;                  ///< mean of the cells' centres (may lie off the frontier)
  double size_m = 0.0;              ///< cells x resolution
};

/// The frontier clusters of a view, with a per-cell label image for look-ups.
struct FrontierSet {
  std::vector<Frontier> frontiers;
  /// CV_32S on the view's geometry: the cluster id of each frontier cell, -1 elsewhere (also for
  /// frontier cells of dropped clusters).
  cv::Mat labels;
  std::size_t frontierCells() const {
    std::size_t n = 0;
    for (const Frontier& f : frontiers) n += f.cells.size();
    return n;
  }
};

/// Detects the frontiers of `view`.
FrontierSet detectFrontiers(const MapView& view, const FrontierConfig& config = {});

}  // namespace hilbert_explorer
