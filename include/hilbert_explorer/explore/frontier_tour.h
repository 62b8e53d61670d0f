#pragma once
/// \file frontier_tour.h
/// frontier-tour: the classical tour planner of FUEL / TARE-style explorers, without learning
/// (FrontierPlanner with FrontierStrategy::kTour, frontier_planner.h; also the tree's fallback
/// when `mcts.fallback` is frontier-tour).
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
/// Goal keeping is the frontier planners' (frontier_planner.h), re-planned every 3 s: the current
/// goal is kept until the robot arrives, its frontier is gone, its path is blocked, or the period
/// has passed; a re-plan that picks the same goal again keeps the current path. Finished when no
/// reachable, not blacklisted viewpoint is left.
///
/// Cost of a re-plan: (k + 1) Dijkstra searches of O(C log C) for k = min(viewpoints,
/// max_viewpoints), plus O(2^k k^2) for the tour (k = 12: 0.6 M steps). Deterministic.

#include <optional>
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

/// The goal of the tour (file comment): the first viewpoint of the shortest open tour through the
/// `max_viewpoints` (in [1, kMaxTourSize]) reachable, not blacklisted frontier goals of the context
/// nearest by path, or nullopt when there is none. `tour` (optional) receives the viewpoints in
/// visiting order.
std::optional<FrontierGoal> tourGoal(const PlanningContext& context, int max_viewpoints, std::vector<Point2>* tour = nullptr);

}  // namespace hilbert_explorer
