#pragma once
/// \file path_search.h
/// Shortest paths for the robot's footprint on a MapView: Dijkstra from the robot over the
/// configuration space (the cells whose centre's passage disc, MapViewConfig::passageRadiusM(),
/// lies in known-free space: geometry/grid_mask.h fitMask of the view's blocked cells, and the
/// cells the robot drove through where its own disc fits, MapView::drivenPassable),
/// 8-connected, with a cost for passing close to obstacles (so a path keeps to the middle of a
/// narrow passage); paths come back as polylines shortened by line of sight where the full safety
/// disc (MapViewConfig::safetyRadiusM()) fits all along the shortcut, and cell by cell where it
/// does not (a shortcut never cuts a narrow passage's corner). Also the frontier goals every planner shares:
/// for each frontier cluster, the reachable configuration-space cell within `approach_radius_m`
/// of one of its cells that is cheapest to reach (frontier cells themselves lie next to unknown
/// space, never in the configuration space).
///
/// Cost per search: O(C log C) for the C configuration-space cells reachable from the start.

#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

struct PathSearchConfig {
  /// Extra cost factor for a step through a cell with clearance c below preferred_clearance_m:
  /// length x (1 + weight x (1 - c / preferred)). >= 0 (0: plain shortest paths).
  double clearance_cost_weight = 1.0;
  double preferred_clearance_m = 0.6;  ///< > 0
  /// A frontier is reached from configuration-space cells this close to one of its cells, > 0.
  double approach_radius_m = 0.6;
  /// When the robot's own cell is not in the configuration space (it drifted within the margin of
  /// a wall, or the map changed under it), the search starts from the nearest configuration-space
  /// cell within this distance, > 0.
  double start_search_radius_m = 0.6;
  void validate() const;
};

/// A frontier cluster's goal (see the file comment).
struct FrontierGoal {
  int frontier_id = -1;
  std::int32_t cell = -1;      ///< view cell index of the approach cell
  Point2 position;             ///< its centre
  double cost = std::numeric_limits<double>::infinity();           ///< search cost to it
  double path_length_m = std::numeric_limits<double>::infinity();  ///< metric length of that path
  bool reachable() const { return cell >= 0; }
};

class PathSearch {
 public:
  /// Runs Dijkstra from `start` over the configuration space of `view` (kept by reference: the
  /// view must outlive the search).
  PathSearch(const MapView& view, const Point2& start, const PathSearchConfig& config = {});
  /// A search from `start` on the view, configuration and spaces of `spaces` (shared: `spaces`
  /// need not outlive this one, the view must): O(C log C), without the first search's fitMask.
  PathSearch(const PathSearch& spaces, const Point2& start);

  /// Whether a start cell was found (else nothing is reachable).
  bool hasStart() const { return start_cell_ >= 0; }
  /// Search cost and metric path length to a view cell (+inf if unreachable).
  double costTo(std::int32_t cell) const;
  double lengthTo(std::int32_t cell) const;
  bool reachable(std::int32_t cell) const { return cell >= 0 && costTo(cell) < std::numeric_limits<double>::infinity(); }
  /// The polyline from the start position to the centre of `cell` (empty if unreachable),
  /// shortened by line of sight where the safety disc fits (file comment).
  std::vector<Point2> pathTo(std::int32_t cell) const;
  /// One goal per frontier (same order as frontiers.frontiers; unreachable ones have cell -1).
  std::vector<FrontierGoal> frontierGoals(const FrontierSet& frontiers) const;
  /// The goal of one frontier: its reachable approach cell of least cost, or (with `toward`) the
  /// one nearest to that point (explore_lite sends the robot to the cluster's centroid).
  FrontierGoal approach(const Frontier& frontier, const Point2* toward = nullptr) const;
  /// CV_8U 255 / 0: the configuration space (passage disc), and where the safety disc fits.
  const cv::Mat& configurationSpace() const { return cspace_; }
  const cv::Mat& wideSpace() const { return wide_; }
  /// View cell index of a point (-1 outside).
  std::int32_t cellOf(const Point2& p) const;
  const MapView& view() const { return view_; }

 private:
  void search(const Point2& start);  ///< Dijkstra from `start` on cspace_ (the file comment)
  bool lineOfSight(std::int32_t a, std::int32_t b) const;
  const MapView& view_;
  PathSearchConfig config_;
  Point2 start_;
  std::int32_t start_cell_ = -1;
  cv::Mat cspace_, wide_;
  std::vector<float> cost_, length_;
  std::vector<std::int32_t> parent_;
};

}  // namespace hilbert_explorer
