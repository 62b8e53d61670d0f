#pragma once
/// \file explore_lite.h
/// m-explore's explore_lite as a Planner, ported from one pinned version: hrnr/m-explore, branch
/// noetic-devel, release 2.1.4 (commit 712bdd41027b645c9c876a4c0071478f090825ea), files
/// explore/src/frontier_search.cpp and explore/src/explore.cpp, defaults of
/// explore/launch/explore.launch. It is the baseline a ROS user runs next to move_base, so it is
/// reproduced as it behaves, quirks included; docs/explore.md ("explore-lite") lists them.
///
/// Frontier search (exploreLiteSearch), on the view's frontier classes (MapView::frontierClasses,
/// the classes this project's own frontiers are found on) read as explore_lite reads a costmap:
/// kFree is FREE_SPACE (0), kUnknown is NO_INFORMATION (255), kOccupied and kUncertain are
/// obstacle values (explore_lite treats every value other than 0 and 255 alike).
///   - A breadth-first search, 4-connected, from the free cell nearest to the robot's cell (an
///     8-connected search for it; the robot's own cell when none exists), enters a neighbour whose
///     value is <= the current cell's (so from free space only free space).
///   - A neighbour that is not entered and is a new frontier cell (NO_INFORMATION, not yet in a
///     frontier, with a FREE_SPACE 4-neighbour) starts a cluster, grown 8-connected over new
///     frontier cells.
///   - Quirks kept: the cluster's first cell counts in `size` but not in the centroid's sum, nor
///     in `min_distance` (the straight-line distance from the robot's cell centre to the nearest
///     other cell; +inf for a one-cell cluster): the centroid is the sum of the other cells'
///     centres divided by `size`, pulled towards the map frame's origin by 1/size of its distance
///     from it. A cluster is kept when size x resolution >= min_frontier_size_m (the metric
///     comparison of this release). cost = potential_scale x min_distance x resolution -
///     gain_scale x size x resolution (a distance in metres and a cell count, both times the
///     resolution), lowest first.
///
/// Planning (ExploreLitePlanner), explore_lite's makePlan: at every tick of its timer
/// (1 / planner_frequency_hz, fixed phase from the first call) and whenever the robot's path
/// ended (move_base's goal callback), search; no frontier left, or every one on the blacklist:
/// explore_lite stops for good (PlanOutcome::stopped: the explorer ends the run, no recovery). The target is the first frontier whose centroid is not blacklisted (within
/// blacklist_tolerance_cells x resolution in both x and y of an entry). A target within 0.01 m of
/// the previous one is the same goal. Progress is a different goal or a smaller min_distance than
/// the last recorded; none for progress_timeout_s blacklists the target and plans again. The same
/// goal while the robot follows it changes nothing. A new goal is sent to the navigation layer:
/// here the path (path_search.h) to the frontier's approach cell nearest to the centroid. This
/// robot drives only through known-free space, while move_base plans through unknown space to the
/// centroid itself: a cluster with no reachable approach cell (seen through a gap too narrow for
/// the robot, or beyond unknown space) sends the robot to the reachable cell nearest to the
/// centroid, as far as known-free space takes it towards where move_base would head; its scans
/// from there resolve the cluster, or the target comes out again on arrival (below).
///
/// Where the port must differ, it makes the decision explore_lite makes, without the wait:
///   - Nothing reachable at all, or a goal the explorer gave up on (PlanningContext::blacklist:
///     its progress and recovery checks stand in for move_base's abort): explore_lite's goal
///     would be ABORTED, which blacklists the centroid and plans again at once; so here.
///   - The robot's path ended and the same target comes out again (its scans did not move the
///     centroid): explore_lite sends nothing and the robot stands until the progress timeout
///     blacklists the target; here it is blacklisted at once.
///   - A path that became blocked is planned again to the same goal (move_base re-plans its path;
///     explore_lite sees nothing), or aborted as above when none is left.
///   - The robot has no start cell (within the margin of a wall after a map update): every goal
///     would look unreachable, but the failure is the robot's. move_base would run its recovery
///     behaviours; here the explorer's recoveries run (PlanOutcome::finished, nothing blacklisted).
///
/// Cost of a search: O(N) for the N cells of the view, plus O(F x B) blacklist tests for F
/// clusters and B entries. Deterministic (no random choice); ties in cost keep the search order.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/explore/planner.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// explore_lite's frontier cost parameters (launch-file defaults of 2.1.4).
struct ExploreLiteCost {
  double potential_scale = 3.0;      ///< >= 0
  double gain_scale = 1.0;           ///< >= 0
  double orientation_scale = 0.0;    ///< >= 0; read by explore_lite but used nowhere, kept for its config
  double min_frontier_size_m = 0.75; ///< >= 0: clusters with size x resolution below this are dropped
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One cluster as explore_lite's FrontierSearch builds it (see the file comment for the quirks).
struct ExploreLiteFrontier {
  std::vector<std::int32_t> cells;  ///< view cell indices, the first (initial) cell first
  std::uint32_t size = 0;           ///< cells.size()
  double min_distance_m = 0.0;      ///< robot cell centre to the nearest non-initial cell, metres
  Point2 centroid;                  ///< sum of the non-initial cells' centres / size (map frame)
  Point2 middle;                    ///< the non-initial cell at min_distance_m
  double cost = 0.0;
};

/// explore_lite's frontier search on a CV_8U CellClass image over `geometry`, from `robot`
/// (map frame), sorted by cost (lowest first; ties keep the search order). Empty when the robot
/// lies outside the grid (explore_lite's "robot out of costmap bounds").
std::vector<ExploreLiteFrontier> exploreLiteSearch(const cv::Mat& classes, const GridGeometry& geometry,
                                                   const Point2& robot, const ExploreLiteCost& cost);

/// Whether `p` lies on explore_lite's blacklist: within tolerance_m in both x and y of an entry.
bool onExploreLiteBlacklist(const std::vector<Point2>& blacklist, const Point2& p, double tolerance_m);

/// The goal explore_lite's navigation is sent to for `f`: the reachable approach cell of the
/// cluster nearest to its centroid (path_search.h; unreachable: cell -1).
FrontierGoal exploreLiteApproach(const PlanningContext& context, const ExploreLiteFrontier& f);

/// explore_lite's choice alone, without its loop (the tree's fallback, frontier_planner.h): the
/// lowest-cost cluster of exploreLiteSearch on the context's view whose approach is reachable and
/// not on the context's blacklist, or nullopt.
std::optional<FrontierGoal> exploreLiteGoal(const PlanningContext& context, const ExploreLiteCost& cost);

class ExploreLitePlanner : public Planner {
 public:
  struct Config {
    ExploreLiteCost cost;
    double planner_frequency_hz = 0.33;  ///< > 0 (explore.launch; the node's own default is 1.0)
    double progress_timeout_s = 30.0;    ///< > 0
    int blacklist_tolerance_cells = 5;   ///< >= 0 (a constant in explore.cpp)
    void validate() const;
  };
  explicit ExploreLitePlanner(const Config& config);
  std::string name() const override { return "explore-lite"; }
  PlanOutcome plan(const PlanningContext& context) override;
  const Config& config() const { return config_; }
  /// The centroids blacklisted so far (explore_lite's frontier_blacklist_).
  const std::vector<Point2>& blacklist() const { return blacklist_; }

 private:
  PlanOutcome makePlan(const PlanningContext& context);
  /// A plan to the approach cell of `f` nearest to its centroid, or nullopt (an abort).
  std::optional<Plan> send(const PlanningContext& context, const ExploreLiteFrontier& f) const;

  Config config_;
  std::optional<double> first_tick_s_;
  double next_tick_s_ = 0.0;
  std::optional<Point2> prev_goal_;
  double prev_distance_m_ = 0.0;
  double last_progress_s_ = 0.0;
  std::vector<Point2> blacklist_;
  bool stopped_ = false;
};

}  // namespace hilbert_explorer
