#pragma once
/// \file recovery.h
/// The explorer's recovery behaviours (explorer.h, "Never stuck"): what it does when the planner
/// has nothing to follow.
///
/// - The planner finds nothing reachable while the view still has frontiers (a doorway the map
///   closed for a moment: noise, a pose error, a new obstacle beside it; a wedge of free space seen
///   through a gap, too narrow near its frontier for the robot): first an **approach** move, the
///   path to the reachable cell nearest to a frontier cell that is not blacklisted, when that is at
///   least `approach_min_gain_m` nearer than the robot is (the next scans see the frontier from
///   there; one distance transform, O(view cells)).
/// - Else, or when the robot is outside the configuration space (within the margin of a wall after
///   a map update) or its path was blocked: a **recovery** move straight to the clearest
///   configuration-space cell within `recovery_radius_m` that the straight move reaches through
///   free cells only (never through a wall into the room behind it), else a **retry**: the
///   robot turns on the spot until the next cycle, for a fresh look (the scans integrate on
///   turning; standing still, the next cycle would see the same view).
/// - Up to `max_recoveries` of these in a row (a planner's plan resets the count); then the
///   explorer stops: "stuck" when the robot has no start cell or its path was blocked, else
///   "no_frontiers". Without frontiers, a robot with a start cell stops at once ("no_frontiers").
#include <optional>

#include "hilbert_explorer/explore/planner.h"

namespace hilbert_explorer {

/// Why the explorer stopped.
enum class ExplorerStop {
  kNone,         ///< it has not
  kNoFrontiers,  ///< nothing reachable is left to explore
  kStuck,        ///< it cannot move and recoveries are used up
};
/// "", "no_frontiers", "stuck".
const char* toString(ExplorerStop stop);

class RecoveryPlanner {
 public:
  struct Config {
    double recovery_radius_m = 1.0;   ///< > 0
    double approach_min_gain_m = 0.3; ///< > 0
    int max_recoveries = 10;          ///< >= 1: in a row, before the explorer stops
    /// > 0, < recovery_radius_m: the least recovery move. A move shorter than the path follower's
    /// goal tolerance ends at once (recoveryPlan); the explorer sets two map cells, and more when
    /// the follower's tolerance is wider.
    double min_move_m = 0.2;
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  enum class Action {
    kApproach,  ///< follow `plan` towards unreachable frontiers
    kRecovery,  ///< follow `plan` to clearer space
    kRetry,     ///< nothing to do now; look again next cycle
    kStop,      ///< give up: `stop` says why
  };
  struct Decision {
    Action action = Action::kStop;
    std::optional<Plan> plan;  ///< for kApproach and kRecovery
    ExplorerStop stop = ExplorerStop::kNone;
  };

  explicit RecoveryPlanner(const Config& config);

  /// What to do when the planner found nothing (`blocked`: the current path was blocked or a
  /// replan was forced). Counts the move in the run of recoveries in a row.
  Decision decide(const PlanningContext& context, bool blocked);
  /// A planner's plan was adopted: the run of recoveries in a row ends.
  void plannerSucceeded() {
    in_a_row_ = 0;
    back_outs_ = 0;
  }
  /// The robot backed out of a spin (spin_watch.h): it stands elsewhere, and the run of
  /// recoveries starts afresh, for `kMaxBackOutRuns` back-outs without a planner's plan.
  void backedOut() {
    if (++back_outs_ <= kMaxBackOutRuns) in_a_row_ = 0;
  }
  static constexpr int kMaxBackOutRuns = 3;
  /// Whether a back-out would still start a fresh run of recoveries.
  bool backOutsLeft() const { return back_outs_ < kMaxBackOutRuns; }

  /// Straight to the clearest configuration-space cell within `radius_m` of the robot (the
  /// distance field minus a tenth of the distance to it) that the straight line reaches clear
  /// (file comment), at least `min_move_m` away; none when no such cell exists.
  /// (A move to the robot's own or next cell ends at once, within the follower's goal tolerance:
  /// the ten recoveries went by in a third of a second standing still, and the explorer stopped
  /// while the hit marks that had closed its way, which live seconds, still stood.)
  /// O((radius / resolution)^2) plus one dilation of the view.
  static std::optional<Plan> recoveryPlan(const PlanningContext& context, double radius_m, double min_move_m);
  /// The path to the reachable cell nearest to a frontier cell that is not blacklisted, when it is
  /// at least `min_gain_m` nearer to one than the robot is; ties go to the shorter path.
  static std::optional<Plan> approachPlan(const PlanningContext& context, double min_gain_m);

 private:
  Config config_;
  int in_a_row_ = 0;
  int back_outs_ = 0;  ///< since the last planner's plan
};

}  // namespace hilbert_explorer
