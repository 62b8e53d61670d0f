#include "hilbert_explorer/explore/mcts_planner.h"

#include <chrono>
#include <cmath>
#include <optional>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

// The one instantiation of the planner template for exploration, compiled here.
template class ParetoMcts<ExplorationProblem>;

MctsPlanner::Config::Config() {
  mcts.rollout_depth = 3;
  mcts.max_tree_depth = 8;
  fallback.strategy = FrontierStrategy::kNearest;
}

void MctsPlanner::Config::validate() const {
  mcts.validate();
  requireNonNegative("MctsPlanner::Config::max_plan_s", max_plan_s);
  requireNonNegative("MctsPlanner::Config::min_local_gain_nats_m2", min_local_gain_nats_m2);
  fallback.validate();
  requirePositive("MctsPlanner::Config::vanished_radius_m", vanished_radius_m);
}

struct MctsPlanner::Impl {
  Impl(const Config& c, const UnicycleLimits& limits) : problem(c.problem, limits), mcts(problem, c.mcts) {}
  ExplorationProblem problem;
  ParetoMcts<ExplorationProblem> mcts;
  ParetoMcts<ExplorationProblem>::Result result;
  std::optional<InformationGrid> info;
};

MctsPlanner::MctsPlanner(const Config& config, const UnicycleLimits& limits) : config_(config) {
  config_.validate();
  config_.problem.validate(limits);
  impl_ = std::make_unique<Impl>(config_, limits);
}

MctsPlanner::~MctsPlanner() = default;

std::string MctsPlanner::name() const {
  switch (config_.problem.objectives) {
    case ExplorationObjectives::kPareto: return "pareto-mcts";
    case ExplorationObjectives::kEntropy: return "mcts-entropy";
    case ExplorationObjectives::kWeighted: return "mcts-weighted";
  }
  return "mcts";
}

PlanOutcome MctsPlanner::plan(const PlanningContext& context) {
  const auto t0 = std::chrono::steady_clock::now();
  Impl& im = *impl_;
  im.info.emplace(context.view(), config_.problem.information);
  // The arena of branch memories must survive while a tree is kept; keep it bounded.
  constexpr std::size_t kMaxTraces = 200000;
  // A kept tree's nodes were checked against earlier views: when the explorer found its path
  // blocked (something new in the way), start afresh on this view.
  const bool keep = config_.mcts.reuse_tree && im.problem.traceCount() < kMaxTraces && !context.currentBlocked();
  if (!keep) im.mcts.reset();
  im.problem.setMap(context.view(), *im.info, keep);

  ExplorationProblem::State root;
  root.pose = context.robot();
  const auto deadline = config_.max_plan_s > 0.0
                            ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>(config_.max_plan_s))
                            : std::chrono::steady_clock::time_point::max();
  im.mcts.plan(root, deadline, im.result);
  // The same for a best trajectory that is no longer safe on this view (the map changed under a
  // kept branch without the explorer's path check noticing): search once more from scratch.
  const auto validOnThisView = [&] {
    Pose2 pose = root.pose;
    for (const auto& step : im.result.best_trajectory) {
      if (!im.problem.isValid(pose, step.action)) return false;
      pose = step.state.pose;
    }
    return true;
  };
  if (keep && im.result.has_action && !validOnThisView()) {
    im.mcts.reset();
    im.problem.setMap(context.view(), *im.info, false);
    im.mcts.plan(root, deadline, im.result);
  }
  const auto& res = im.result;

  last_ = SearchStats{};
  last_.iterations = res.iterations;
  last_.tree_nodes = res.tree_nodes;
  last_.tree_depth = res.tree_depth;
  last_.reused_tree = res.reused_tree;
  last_.had_action = res.has_action;

  // Re-score the chosen trajectory on this map (a reused tree's means are from the last one):
  // the information it newly sees, step by step with the branch's own memory.
  double gain_e = 0.0, gain_f = 0.0;
  std::vector<Point2> path{root.pose.position()};
  double commit = 0.0;
  if (res.has_action) {
    // Walk from the root along the best trajectory: states are stored in the stats.
    std::int32_t branch = -1;
    Pose2 pose = root.pose;
    double discount = 1.0;
    for (const auto& step : res.best_trajectory) {
      const auto& prim = im.problem.primitives()[step.action];
      for (const Point2& p : im.problem.samplePositions(pose, step.action)) path.push_back(p);
      if (!prim.turn_in_place) {
        double e = 0.0, f = 0.0;
        im.problem.transitionGain(branch, step.state.pose, &e, &f);
        gain_e += discount * e;
        gain_f += discount * f;
        if (commit == 0.0) commit = prim.length_m;
      }
      discount *= config_.problem.discount;
      pose = step.state.pose;
      branch = step.state.trace;
    }
  }
  last_.trajectory_entropy = gain_e;
  last_.trajectory_frontier = gain_f;

  std::shared_ptr<SearchTreeSnapshot> snapshot;
  if (config_.keep_tree_snapshot && res.has_action) {
    snapshot = std::make_shared<SearchTreeSnapshot>();
    snapshot->objectives = config_.problem.objectives == ExplorationObjectives::kPareto
                               ? std::vector<std::string>{"entropy", "frontier_dynamics"}
                               : std::vector<std::string>{toString(config_.problem.objectives)};
    const auto nodes = im.mcts.tree();
    snapshot->nodes.reserve(nodes.size());
    for (const auto& n : nodes) {
      SearchTreeSnapshot::Node s;
      s.pose = n.state.pose;
      s.parent = n.parent;
      s.visits = n.visits;
      s.mean.assign(n.mean.data(), n.mean.data() + n.mean.size());
      if (n.parent >= 0) s.arc = im.problem.samplePositions(nodes[static_cast<std::size_t>(n.parent)].state.pose, n.action);
      snapshot->nodes.push_back(std::move(s));
    }
    // Children of the root and the best trajectory, matched to node indices by their states.
    const auto matchChild = [&](std::int32_t parent, const ExplorationProblem::State& st) {
      for (std::size_t i = 1; i < nodes.size(); ++i) {
        if (nodes[i].parent == parent && nodes[i].state.trace == st.trace && nodes[i].state.pose.x_m == st.pose.x_m &&
            nodes[i].state.pose.y_m == st.pose.y_m && nodes[i].state.pose.theta_rad == st.pose.theta_rad) {
          return static_cast<std::int32_t>(i);
        }
      }
      return std::int32_t{-1};
    };
    for (const auto& c : res.pareto_set) snapshot->pareto_set.push_back(matchChild(0, c.state));
    std::int32_t parent = 0;
    for (const auto& st : res.best_trajectory) {
      const std::int32_t i = matchChild(parent, st.state);
      if (i < 0) break;
      snapshot->best_trajectory.push_back(i);
      parent = i;
    }
  }
  last_.search_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  if (res.has_action && gain_e >= config_.min_local_gain_nats_m2 && path.size() >= 2 && commit > 0.0) {
    Plan p;
    p.path = std::move(path);
    p.mode = PlanMode::kLocal;
    p.commit_m = commit;
    p.expected_gain = {gain_e, gain_f};
    p.tree = std::move(snapshot);
    return PlanOutcome::newPlan(std::move(p));
  }

  // Global move: keep the current one while its frontier is still there and its path is clear.
  const Plan* cur = context.current();
  if (cur && cur->mode == PlanMode::kFrontier && cur->goal && !context.currentBlocked() &&
      frontierNear(context, *cur->goal, config_.vanished_radius_m)) {
    return PlanOutcome::keep();
  }
  const std::optional<FrontierGoal> goal = selectFrontierGoal(context, config_.fallback, &*im.info);
  if (!goal) return PlanOutcome::finished();
  Plan p;
  p.path = context.paths().pathTo(goal->cell);
  if (p.path.size() < 2) return PlanOutcome::finished();
  p.mode = PlanMode::kFrontier;
  p.goal = goal->position;
  p.expected_gain = {gain_e, gain_f};
  p.tree = std::move(snapshot);
  return PlanOutcome::newPlan(std::move(p));
}

}  // namespace hilbert_explorer
