#include "hilbert_explorer/explore/planner.h"

namespace hilbert_explorer {

const char* toString(PlanMode mode) {
  switch (mode) {
    case PlanMode::kLocal: return "local";
    case PlanMode::kFrontier: return "frontier";
    case PlanMode::kApproach: return "approach";
    case PlanMode::kRecovery: return "recovery";
  }
  return "?";
}

bool GoalBlacklist::contains(const Point2& p) const {
  for (const Point2& q : points) {
    if ((p.x_m - q.x_m) * (p.x_m - q.x_m) + (p.y_m - q.y_m) * (p.y_m - q.y_m) <= radius_m * radius_m) return true;
  }
  return false;
}

const PathSearch& PlanningContext::paths() const {
  if (!paths_) paths_.emplace(view_, robot_.position(), path_config_);  // on first use, then shared
  return *paths_;
}

const std::vector<FrontierGoal>& PlanningContext::frontierGoals() const {
  if (!goals_) goals_ = paths().frontierGoals(frontiers_);
  return *goals_;
}

}  // namespace hilbert_explorer
