#pragma once
/// \file planner.h
/// The one interface of every exploration planner (the Pareto-MCTS explorer, its ablations and the
/// frontier baselines), so that a comparison measures the planner and nothing else: every planner
/// gets the same MapView, frontiers and shortest-path search each cycle, and its plan is driven by
/// the same path follower (Explorer, explorer.h).
///
/// A plan is a polyline path from the robot through known-free space, plus when to replan: after
/// `commit_m` of it (receding horizon: the tree's first action), at its end, or whenever the
/// planner decides at a later cycle (it sees the plan being followed in PlanningContext::current).

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/path_search.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// A snapshot of a search tree for pictures and markers (positions in the map frame).
struct SearchTreeSnapshot {
  struct Node {
    Pose2 pose;
    std::int32_t parent = -1;  ///< index in `nodes`, -1 for the root
    std::uint64_t visits = 0;
    std::vector<double> mean;  ///< mean return per objective
    std::vector<Point2> arc;   ///< sampled positions of the action into the node (empty for the root)
  };
  std::vector<Node> nodes;               ///< node 0 is the root
  std::vector<std::int32_t> pareto_set;  ///< root children on the Pareto front of means
  std::vector<std::int32_t> best_trajectory;  ///< nodes of the chosen trajectory, root excluded
  std::vector<std::string> objectives;   ///< objective names, e.g. {"entropy", "frontier_dynamics"}
};

/// What kind of move a plan is.
enum class PlanMode {
  kLocal,     ///< a short-horizon trajectory (tree planners)
  kFrontier,  ///< a move to a frontier goal
  kApproach,  ///< the explorer's move towards frontiers no path reaches (recovery.h)
  kRecovery,  ///< the explorer's move to clearer space (recovery.h)
};
/// "local", "frontier", "approach", "recovery".
const char* toString(PlanMode mode);

/// What a planner asks the robot to do.
struct Plan {
  std::vector<Point2> path;  ///< from the robot's position, map frame; >= 2 points
  PlanMode mode = PlanMode::kLocal;
  /// Replan after travelling this far along the path (0: follow it to its end).
  double commit_m = 0.0;
  /// The frontier point being gone for (PlanMode::kFrontier): used to notice that it was explored, to
  /// measure progress and to blacklist it.
  std::optional<Point2> goal;
  /// The planner's own estimate of what the plan gains (objective values; for pictures and logs).
  std::vector<double> expected_gain;
  std::shared_ptr<const SearchTreeSnapshot> tree;  ///< tree planners only
};

/// Goals that proved unreachable: frontier goals within `radius_m` of an entry are skipped.
struct GoalBlacklist {
  double radius_m = 0.75;
  std::vector<Point2> points;
  /// Whether `p` lies within `radius_m` of an entry. O(entries).
  bool contains(const Point2& p) const;
};

/// Everything a planner may look at in one cycle. The shortest-path search from the robot is run
/// on first use and shared.
class PlanningContext {
 public:
  PlanningContext(const MapView& view, const FrontierSet& frontiers, const Pose2& robot, double time_s,
                  const PathSearchConfig& path_config, const GoalBlacklist& blacklist, const Plan* current,
                  double current_progress_m, bool current_blocked)
      : view_(view), frontiers_(frontiers), robot_(robot), time_s_(time_s), path_config_(path_config),
        blacklist_(blacklist), current_(current), progress_m_(current_progress_m), blocked_(current_blocked) {}

  const MapView& view() const { return view_; }
  const FrontierSet& frontiers() const { return frontiers_; }
  const Pose2& robot() const { return robot_; }
  double timeS() const { return time_s_; }
  const GoalBlacklist& blacklist() const { return blacklist_; }
  /// The plan being followed (null at the start or after it ended), how far along it the robot is,
  /// and whether its remaining path now crosses unsafe cells.
  const Plan* current() const { return current_; }
  double currentProgressM() const { return progress_m_; }
  bool currentBlocked() const { return blocked_; }
  /// Dijkstra from the robot over the view's configuration space (computed once per cycle).
  const PathSearch& paths() const;
  /// Frontier goals (paths().frontierGoals), computed once per cycle.
  const std::vector<FrontierGoal>& frontierGoals() const;
  bool pathsComputed() const { return paths_.has_value(); }

 private:
  const MapView& view_;
  const FrontierSet& frontiers_;
  Pose2 robot_;
  double time_s_;
  PathSearchConfig path_config_;
  const GoalBlacklist& blacklist_;
  const Plan* current_;
  double progress_m_;
  bool blocked_;
  mutable std::optional<PathSearch> paths_;
  mutable std::optional<std::vector<FrontierGoal>> goals_;
};

/// What one planner call decided.
struct PlanOutcome {
  enum class Kind {
    kNewPlan,      ///< follow `plan` from now on
    kKeepCurrent,  ///< keep following the current plan
    kFinished,     ///< nothing reachable is left to explore (the explorer tries its recoveries)
    /// The planner has stopped for good (explore_lite's stop()): the explorer stops at once,
    /// "no_frontiers", without recovery moves.
    kStopped,
  };
  Kind kind = Kind::kFinished;
  Plan plan;
  static PlanOutcome keep() { return {Kind::kKeepCurrent, {}}; }
  static PlanOutcome finished() { return {Kind::kFinished, {}}; }
  static PlanOutcome stopped() { return {Kind::kStopped, {}}; }
  static PlanOutcome newPlan(Plan p) { return {Kind::kNewPlan, std::move(p)}; }
};

/// An exploration planner. Called once per cycle by the Explorer; deterministic for a given seed.
class Planner {
 public:
  virtual ~Planner() = default;
  /// The name used on the command line and in results ("pareto-mcts", "nearest-frontier", ...).
  virtual std::string name() const = 0;
  virtual PlanOutcome plan(const PlanningContext& context) = 0;
};

}  // namespace hilbert_explorer
