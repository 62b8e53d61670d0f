#include "hilbert_explorer/explore/frontier_planner.h"

#include <cmath>
#include <limits>
#include <optional>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

std::string toString(FrontierStrategy s) {
  switch (s) {
    case FrontierStrategy::kNearest: return "nearest-frontier";
    case FrontierStrategy::kExploreLite: return "explore-lite";
    case FrontierStrategy::kGreedyInformation: return "greedy-info";
    case FrontierStrategy::kTour: return "frontier-tour";
  }
  return "?";
}

FrontierStrategy parseFrontierStrategy(const std::string& name) {
  for (const FrontierStrategy s : {FrontierStrategy::kNearest, FrontierStrategy::kExploreLite, FrontierStrategy::kGreedyInformation,
                                   FrontierStrategy::kTour}) {
    if (toString(s) == name) return s;
  }
  throw std::invalid_argument("unknown frontier strategy '" + name + "' (nearest-frontier, explore-lite, greedy-info or frontier-tour)");
}

void FrontierScoring::validate() const {
  explore_lite.validate();
  requireField(tour_max_viewpoints >= 1 && tour_max_viewpoints <= kMaxTourSize, "FrontierScoring::tour_max_viewpoints",
               "in [1, 16] (kMaxTourSize)", tour_max_viewpoints);
  requirePositive("FrontierScoring::info_distance_offset_m", info_distance_offset_m);
  information.validate();
}

void FrontierPlanner::Config::validate() const {
  scoring.validate();
  requireNonNegative("FrontierPlanner::Config::replan_period_s", replan_period_s);
  requirePositive("FrontierPlanner::Config::vanished_radius_m", vanished_radius_m);
}

bool frontierNear(const PlanningContext& context, const Point2& p, double radius_m) {
  const GridGeometry& g = context.view().geometry();
  const cv::Mat& labels = context.frontiers().labels;
  const int k = static_cast<int>(std::ceil(radius_m / g.resolution_m));
  const int cx = g.cellX(p.x_m), cy = g.cellY(p.y_m);
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (!g.contains(x, y) || labels.at<int>(y, x) < 0) continue;
      const Point2 c = g.cellCentre(x, y);
      if (distance(c, p) <= radius_m) return true;
    }
  }
  return false;
}

std::optional<FrontierGoal> selectFrontierGoal(const PlanningContext& context, const FrontierScoring& scoring,
                                               const InformationGrid* information) {
  scoring.validate();
  if (scoring.strategy == FrontierStrategy::kExploreLite) return exploreLiteGoal(context, scoring.explore_lite);
  if (scoring.strategy == FrontierStrategy::kTour) return tourGoal(context, scoring.tour_max_viewpoints);
  const auto& frontiers = context.frontiers().frontiers;
  if (frontiers.empty() || !context.paths().hasStart()) return std::nullopt;
  std::optional<InformationGrid> own_info;
  if (scoring.strategy == FrontierStrategy::kGreedyInformation && information == nullptr) {
    own_info.emplace(context.view(), scoring.information);
    information = &*own_info;
  }
  std::optional<FrontierGoal> best;
  double best_score = std::numeric_limits<double>::infinity();  // lower is better
  for (const Frontier& f : frontiers) {
    FrontierGoal goal;
    double score = 0.0;
    switch (scoring.strategy) {
      case FrontierStrategy::kNearest:
        goal = context.frontierGoals()[static_cast<std::size_t>(f.id)];
        score = goal.path_length_m;
        break;
      case FrontierStrategy::kExploreLite:
      case FrontierStrategy::kTour: break;  // above
      case FrontierStrategy::kGreedyInformation: {
        goal = context.frontierGoals()[static_cast<std::size_t>(f.id)];
        if (!goal.reachable()) break;
        double gain = 0.0;
        information->gainAt(goal.position, &gain, nullptr);
        score = -gain / (goal.path_length_m + scoring.info_distance_offset_m);
        break;
      }
    }
    if (!goal.reachable() || context.blacklist().contains(goal.position)) continue;
    if (score < best_score) {
      best_score = score;
      best = goal;
    }
  }
  return best;
}

FrontierPlanner::FrontierPlanner(const Config& config) : config_(config) { config_.validate(); }

std::string FrontierPlanner::name() const { return toString(config_.scoring.strategy); }

PlanOutcome FrontierPlanner::plan(const PlanningContext& context) {
  const Plan* cur = context.current();
  if (cur && cur->goal && !context.currentBlocked()) {
    const bool alive = frontierNear(context, *cur->goal, config_.vanished_radius_m);
    const bool periodic = config_.replan_period_s > 0.0 && context.timeS() - planned_at_s_ >= config_.replan_period_s - 1e-6;  // a driver's rounded clock must not skip a period
    if (alive && !periodic) return PlanOutcome::keep();
  }
  const std::optional<FrontierGoal> goal = selectFrontierGoal(context, config_.scoring);
  if (!goal) return PlanOutcome::finished();
  if (cur && cur->goal && !context.currentBlocked() &&
      distance(goal->position, *cur->goal) <= config_.vanished_radius_m) {
    planned_at_s_ = context.timeS();  // the same goal: the path stays (see the file comment)
    return PlanOutcome::keep();
  }
  Plan p;
  p.path = context.paths().pathTo(goal->cell);
  if (p.path.size() < 2) return PlanOutcome::finished();
  p.mode = PlanMode::kFrontier;
  p.goal = goal->position;
  p.commit_m = 0.0;
  p.expected_gain = {goal->path_length_m};
  planned_at_s_ = context.timeS();
  return PlanOutcome::newPlan(std::move(p));
}

}  // namespace hilbert_explorer
