#pragma once
/// \file frontier_tour.h
/// frontier-tour: the classical tour planner of FUEL / TARE-style explorers, without learning.
/// Each cluster's viewpoint is its frontier goal (path_search.h: the reachable approach cell
/// cheapest to reach); the robot goes to the first viewpoint of the shortest open tour from the
/// robot through the `max_viewpoints` viewpoints nearest by path, with path lengths between
/// viewpoints (one Dijkstra from each, on the same configuration space), re-planned as the
/// frontiers change.
///
/// The tour is exact (Held-Karp dynamic programming over subsets, shortestOpenTour) on the
/// viewpoints it considers; the ones beyond `max_viewpoints` wait for a later cycle (they would
/// come last in the order anyway, being the farthest). A pair of viewpoints with no path between
/// them (the search from one found no start cell near it) costs the way through the robot.
///
/// Goal keeping as the frontier planners (frontier_planner.h): the current goal is kept until the
/// robot arrives, its frontier is gone (no frontier cell within `vanished_radius_m`), its path is
/// blocked, or `replan_period_s` has passed; a re-plan that picks the same goal again keeps the
/// current path. Finished when no reachable, not blacklisted viewpoint is left.
///
/// Cost of a re-plan: (k + 1) Dijkstra searches of O(C log C) for k = min(viewpoints,
/// max_viewpoints), plus O(2^k k^2) for the tour (k = 12: 0.6 M steps). Deterministic.

#include <string>
#include <vector>

#include "hilbert_explorer/explore/planner.h"

namespace hilbert_explorer {

/// The visiting order of n places that minimises the open path from a start through all of them
/// (it ends at the last, no return): `from_start[i]` the cost start -> i, `between[i][j]` i -> j
/// (need not be symmetric). Exact, O(2^n n^2) time and O(2^n n) memory; n <= kMaxTourSize, else
/// std::invalid_argument. Ties keep the lower index first.
std::vector<int> shortestOpenTour(const std::vector<double>& from_start, const std::vector<std::vector<double>>& between);
/// The largest n shortestOpenTour takes (2^16 x 16 doubles: 8 MiB).
constexpr int kMaxTourSize = 16;

class FrontierTourPlanner : public Planner {
 public:
  struct Config {
    int max_viewpoints = 12;         ///< in [1, kMaxTourSize]: the tour's viewpoints, nearest by path
    double replan_period_s = 3.0;    ///< >= 0 (0: only on the goal-keeping events)
    double vanished_radius_m = 1.0;  ///< > 0
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };
  explicit FrontierTourPlanner(const Config& config);
  std::string name() const override { return "frontier-tour"; }
  PlanOutcome plan(const PlanningContext& context) override;
  const Config& config() const { return config_; }
  /// The last tour's viewpoints in visiting order (map frame), for pictures and tests.
  const std::vector<Point2>& lastTour() const { return tour_; }

 private:
  Config config_;
  double planned_at_s_ = -1e300;
  std::vector<Point2> tour_;
};

}  // namespace hilbert_explorer
