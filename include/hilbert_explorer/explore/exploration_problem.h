#pragma once
/// \file exploration_problem.h
/// Exploration as a ParetoMcts Problem (planning/pareto_mcts.h): the seed paper's multi-objective
/// informative planning on the Bayesian Hilbert map.
///
/// - State: the robot pose (map frame) plus a handle on what its branch has already seen.
/// - Actions: unicycle motion primitives (control/unicycle.h): arcs at `cruise_speed_mps` with the
///   turn rates of `turn_rates_radps` (each within the robot's limits) held for
///   `action_duration_s`, and, if `turn_in_place_rad` > 0, turning on the spot by +-that angle.
/// - Validity: every pose sampled along the arc (every `collision_step_m`) must be safe in the
///   MapView: the robot's disc plus the clearance margin in known-free space (map_view.h: unknown
///   space and the uncertain band along walls are obstacles for motion). Turning on the spot is
///   always valid (the footprint is a disc).
/// - Rewards, both maximised: the information the sensor would newly see from the arc's end pose
///   (InformationGrid ray casting): (entropy of the unknown cells it sees, their frontier-dynamics
///   memory), in nats m^2 and m^2. A coarse cell counted anywhere earlier in the branch (this
///   node's ancestors, and earlier steps of a rollout) is not counted again. Turning on the spot
///   reveals nothing (360-degree sensor): reward 0.
/// - Objectives (`objectives`): kPareto = the two rewards as a 2-vector (Pareto MCTS); kEntropy =
///   entropy alone; kWeighted = entropy + frontier_weight x frontier-dynamics (the ablations).
/// - Rollout (default policy): up to `depth` valid arcs (each uniformly random, or straight ahead
///   with `straight_rollout_probability`; an invalid one is replaced by the next), then one cast from where
///   it ended: discount^(steps - 1) x its new information. (Casting at every rollout step costs a cast
///   per step for little gain in the decision.)
///
/// The branch memory: each tree state keeps the index of a trace, an entry in an arena owned by the
/// problem that lists the coarse cells its transition counted (as stable lattice keys) and its
/// parent trace. Before evaluating a step or rollout from a state, the trace chain is stamped into
/// a per-cell scratch array: O(cells counted along the branch).
///
/// Not thread safe (mutable scratch): one problem per planner.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/information.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/planning/pareto_mcts.h"
#include "hilbert_explorer/planning/rng.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// Which objectives the tree search optimises (see the file comment).
enum class ExplorationObjectives { kPareto, kEntropy, kWeighted };
/// "pareto", "entropy" or "weighted".
std::string toString(ExplorationObjectives o);

class ExplorationProblem {
 public:
  struct Config {
    double cruise_speed_mps = 0.5;                       ///< > 0
    std::vector<double> turn_rates_radps = {-0.6, -0.3, 0.0, 0.3, 0.6};  ///< arcs (rad/s), >= 1 entry
    double action_duration_s = 2.0;                      ///< > 0: each arc is 1 m by default
    double turn_in_place_rad = 1.5707963267948966;       ///< >= 0 (0: no turning on the spot)
    double collision_step_m = 0.1;                       ///< > 0
    double discount = 0.95;                              ///< in (0, 1]
    ExplorationObjectives objectives = ExplorationObjectives::kPareto;
    double frontier_weight = 10.0;                       ///< kWeighted only, >= 0
    /// Rollouts try the straight arc first with this probability (else a uniformly random one),
    /// in [0, 1]: 1 is the public code's straight-ahead default policy.
    double straight_rollout_probability = 0.0;
    /// Tree reuse: a new root matches a kept state within these tolerances (the robot follows the
    /// first action with a path follower, so it ends near, not exactly at, the child's pose).
    double reuse_position_tolerance_m = 0.25;  ///< > 0
    double reuse_heading_tolerance_rad = 0.35; ///< > 0
    InformationConfig information;
    /// Throws std::invalid_argument naming the bad field (also if a turn rate or the speed exceeds
    /// `limits`).
    void validate(const UnicycleLimits& limits) const;
  };

  struct State {
    Pose2 pose;
    std::int32_t trace = -1;  ///< the branch's memory (-1: nothing counted yet)
    std::int32_t depth = 0;
  };
  using Action = std::uint8_t;  ///< index into primitives()
  static constexpr int kNumObjectives = kDynamicObjectives;
  using Reward = RewardVector<kNumObjectives>;

  /// A motion primitive in the robot frame (its start at the origin facing +x).
  struct Primitive {
    double v_mps = 0.0;
    double omega_radps = 0.0;
    double duration_s = 0.0;
    std::vector<Pose2> samples;  ///< poses along it every collision_step_m, the end pose last
    double length_m = 0.0;
    bool turn_in_place = false;
  };

  ExplorationProblem(const Config& config, const UnicycleLimits& limits);

  /// Sets the map for the next search. With `keep_branch_memory` the arena of traces is kept
  /// (tree reuse: the kept subtree's states refer to it); otherwise it is cleared.
  void setMap(const MapView& view, const InformationGrid& information, bool keep_branch_memory);

  // ---- the ParetoMcts Problem concept ----
  int numObjectives() const { return config_.objectives == ExplorationObjectives::kPareto ? 2 : 1; }
  double discount() const { return config_.discount; }
  void actions(const State& s, std::vector<Action>& out) const;
  bool step(const State& s, const Action& a, State& next, Reward& reward) const;
  void rollout(const State& s, Rng& rng, int depth, Reward& value) const;
  bool sameState(const State& a, const State& b) const;

  /// The pose after primitive `a` from `pose` (no validity check).
  Pose2 endPose(const Pose2& pose, Action a) const;
  /// Whether every sample of primitive `a` from `pose` is safe in the current view.
  bool isValid(const Pose2& pose, Action a) const;
  /// Sampled positions of primitive `a` from `pose` (for paths and pictures), start excluded.
  std::vector<Point2> samplePositions(const Pose2& pose, Action a) const;
  /// The new information (entropy, frontier) of a transition as step() computes it: for re-scoring
  /// a trajectory after the search. `branch` = the trace of the state it starts from.
  void transitionGain(std::int32_t branch, const Pose2& end, double* entropy, double* frontier) const;

  const std::vector<Primitive>& primitives() const { return primitives_; }
  const Config& config() const { return config_; }
  /// Traces in the arena (grows by one per expanded node; cleared by setMap without keep).
  std::size_t traceCount() const { return traces_.size(); }

 private:
  struct Trace {
    std::int32_t parent = -1;
    std::uint32_t begin = 0, end = 0;  ///< range in cells_
  };
  void stampBranch(std::int32_t trace) const;
  void nextStamp() const;
  void score(double entropy, double frontier, double weight, Reward& out) const;

  Config config_;
  std::vector<Primitive> primitives_;
  std::size_t straight_arc_ = 0;  ///< the arc with the smallest |turn rate|
  const MapView* view_ = nullptr;
  const InformationGrid* info_ = nullptr;
  // Mutable scratch: the branch stamps and the arena of traces.
  mutable std::vector<std::uint32_t> stamp_;
  mutable std::uint32_t current_stamp_ = 0;
  mutable std::vector<Trace> traces_;
  // Chunked, not contiguous: a reused tree's arena reaches 10^7 keys, and a vector's doubling
  // copied it all in one planning cycle (a 0.4 s cycle where the tree itself took 15 ms).
  mutable std::deque<std::int64_t> cells_;
  mutable std::vector<std::int32_t> scratch_cells_;
};

}  // namespace hilbert_explorer
