#pragma once
/// \file planners.h
/// Every exploration planner by name, with one settings struct for all of them: what the command
/// line, a config file and the ROS node pick from.
///
/// | name | planner |
/// |---|---|
/// | pareto-mcts | MctsPlanner, objectives (entropy, frontier dynamics): the seed paper's method |
/// | mcts-entropy | MctsPlanner on entropy alone (ablation) |
/// | mcts-weighted | MctsPlanner on entropy + frontier_weight x frontier dynamics (ablation) |
/// | nearest-frontier | FrontierPlanner kNearest (Yamauchi 1997) |
/// | explore-lite | ExploreLitePlanner (m-explore's explore_lite 2.1.4, ported: explore_lite.h) |
/// | greedy-info | FrontierPlanner kGreedyInformation (entropy seen per metre) |
/// | frontier-tour | FrontierPlanner kTour (the first viewpoint of the shortest tour, frontier_tour.h; replans every 3 s) |

#include <memory>
#include <string>
#include <vector>

#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/explore_lite.h"
#include "hilbert_explorer/explore/frontier_planner.h"
#include "hilbert_explorer/explore/mcts_planner.h"
#include "hilbert_explorer/explore/planner.h"

namespace hilbert_explorer {

struct PlannerSettings {
  /// The tree planners (objectives are set by the name: pareto / entropy / weighted).
  MctsPlanner::Config mcts;
  FrontierPlanner::Config nearest;       ///< kNearest, replans on events only
  ExploreLitePlanner::Config explore_lite;  ///< explore.launch's defaults
  FrontierPlanner::Config greedy;        ///< kGreedyInformation
  FrontierPlanner::Config tour;          ///< kTour, replan_period_s 3
  PlannerSettings();
  /// Sets every planner's seed (the tree planners'; the frontier planners are deterministic).
  void setSeed(std::uint64_t seed) { mcts.mcts.seed = seed; }
  void validate() const;
};

/// Every planner name, in the order of the table above.
std::vector<std::string> plannerNames();

/// The planner of that name. Throws std::invalid_argument "unknown planner 'x' (one of: ...)".
std::unique_ptr<Planner> makePlanner(const std::string& name, const PlannerSettings& settings,
                                     const UnicycleLimits& limits);

}  // namespace hilbert_explorer
