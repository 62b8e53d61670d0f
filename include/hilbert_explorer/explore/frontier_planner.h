#pragma once
/// \file frontier_planner.h
/// The classic frontier explorers, as Planners on the same map view, paths and follower as the
/// Pareto-MCTS explorer, and the frontier goal selection the MCTS explorer falls back on.
///
/// Every strategy considers the frontier clusters (frontiers.h) that have a reachable approach
/// cell (path_search.h) not within the blacklist, and scores them:
///   - kNearest (Yamauchi 1997): the least path length to the cluster's nearest approach cell.
///   - kExploreLite: explore_lite's choice (explore_lite.h): its own frontier search and cost, the
///     first cluster (lowest cost) whose approach cell nearest to its centroid is reachable and not
///     blacklisted. The `explore-lite` planner by name is ExploreLitePlanner, the whole of
///     explore_lite's loop; this strategy is its choice alone, for the tree's fallback.
///   - kTour: the first viewpoint of the shortest open tour through the nearest frontier goals
///     (frontier_tour.h).
///   - kGreedyInformation: the information a scan from the approach cell would see (entropy of
///     the unknown cells in view, InformationGrid::gainAt) per metre of path, gain / (length +
///     info_distance_offset_m): the frontier maximising expected entropy reduction per metre.
///
/// A frontier planner keeps its goal until the robot arrives (the path ends), the goal's frontier
/// is gone (no frontier cell within `vanished_radius_m` of the goal: it was explored on the way),
/// the path is blocked, or `replan_period_s` has passed (explore_lite re-plans periodically: its
/// launch file's planner_frequency 0.33 Hz; Yamauchi's only on arrival). A periodic re-plan that
/// picks the same goal again (within `vanished_radius_m`) keeps the current path, as explore_lite
/// sends move_base a goal only when it changed: a fresh path from each new position to a goal
/// with two near-equal ways round an obstacle can take the other way each time (a robot swinging
/// back and forth in front of a doorway that looks open from afar and closes near by, the
/// blocked-path re-plan sending it round and the next periodic one back). It reports kFinished when
/// no reachable frontier is left. Not moving towards the goal for a while (Explorer's progress
/// timeout) blacklists it.

#include <optional>
#include <string>

#include "hilbert_explorer/explore/explore_lite.h"
#include "hilbert_explorer/explore/frontier_tour.h"
#include "hilbert_explorer/explore/information.h"
#include "hilbert_explorer/explore/planner.h"

namespace hilbert_explorer {

enum class FrontierStrategy { kNearest, kExploreLite, kGreedyInformation, kTour };

/// How frontier goals are scored (see the file comment).
struct FrontierScoring {
  FrontierStrategy strategy = FrontierStrategy::kNearest;
  ExploreLiteCost explore_lite;    ///< kExploreLite
  double info_distance_offset_m = 1.0;  ///< kGreedyInformation, > 0
  InformationConfig information;        ///< kGreedyInformation's sensor model
  int tour_max_viewpoints = 12;         ///< kTour: viewpoints in the tour, in [1, kMaxTourSize]
  void validate() const;
};

/// The best frontier goal by `scoring` (reachable, not blacklisted), or nullopt. `information` is
/// needed by kGreedyInformation (built from the context's view when null).
std::optional<FrontierGoal> selectFrontierGoal(const PlanningContext& context, const FrontierScoring& scoring,
                                               const InformationGrid* information = nullptr);

/// Whether some frontier cell of the context lies within `radius_m` of `p`.
bool frontierNear(const PlanningContext& context, const Point2& p, double radius_m);

class FrontierPlanner : public Planner {
 public:
  struct Config {
    FrontierScoring scoring;
    double replan_period_s = 0.0;    ///< >= 0 (0: only on the events of the file comment)
    double vanished_radius_m = 1.0;  ///< > 0
    void validate() const;
  };
  explicit FrontierPlanner(const Config& config);
  /// "nearest-frontier", "explore-lite", "greedy-info" or "frontier-tour".
  std::string name() const override;
  PlanOutcome plan(const PlanningContext& context) override;
  const Config& config() const { return config_; }

 private:
  Config config_;
  double planned_at_s_ = -1e300;
};

/// The command-line names of the strategies ("nearest-frontier", "explore-lite", "greedy-info",
/// "frontier-tour").
std::string toString(FrontierStrategy s);
/// The strategy of that name; throws std::invalid_argument naming it otherwise.
FrontierStrategy parseFrontierStrategy(const std::string& name);

}  // namespace hilbert_explorer
