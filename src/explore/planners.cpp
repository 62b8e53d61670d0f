#include "hilbert_explorer/explore/planners.h"

#include <stdexcept>

namespace hilbert_explorer {

PlannerSettings::PlannerSettings() {
  nearest.scoring.strategy = FrontierStrategy::kNearest;
  greedy.scoring.strategy = FrontierStrategy::kGreedyInformation;
  tour.scoring.strategy = FrontierStrategy::kTour;
  tour.replan_period_s = 3.0;
}

void PlannerSettings::validate() const {
  mcts.validate();
  nearest.validate();
  explore_lite.validate();
  greedy.validate();
  tour.validate();
}

std::vector<std::string> plannerNames() {
  return {"pareto-mcts", "mcts-entropy", "mcts-weighted", "nearest-frontier", "explore-lite", "greedy-info", "frontier-tour"};
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const PlannerSettings& s, const UnicycleLimits& limits) {
  const auto mcts = [&](ExplorationObjectives o) {
    MctsPlanner::Config c = s.mcts;
    c.problem.objectives = o;
    return std::make_unique<MctsPlanner>(c, limits);
  };
  if (name == "pareto-mcts") return mcts(ExplorationObjectives::kPareto);
  if (name == "mcts-entropy") return mcts(ExplorationObjectives::kEntropy);
  if (name == "mcts-weighted") return mcts(ExplorationObjectives::kWeighted);
  const auto frontier = [&](FrontierPlanner::Config c, FrontierStrategy strategy) {
    c.scoring.strategy = strategy;  // the name decides the strategy
    return std::make_unique<FrontierPlanner>(c);
  };
  if (name == "nearest-frontier") return frontier(s.nearest, FrontierStrategy::kNearest);
  if (name == "explore-lite") return std::make_unique<ExploreLitePlanner>(s.explore_lite);
  if (name == "greedy-info") return frontier(s.greedy, FrontierStrategy::kGreedyInformation);
  if (name == "frontier-tour") return frontier(s.tour, FrontierStrategy::kTour);
  std::string all;
  for (const std::string& n : plannerNames()) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown planner '" + name + "' (one of: " + all + ")");
}

}  // namespace hilbert_explorer
