#include "hilbert_explorer/mission/config_keys.h"

#include "hilbert_explorer/io/excerpt.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace hilbert_explorer {
namespace {

using Type = ConfigKey::Type;

template <class T>
using Ref = std::function<T&(MissionConfig&)>;

template <class T>
ConfigValue read(const Ref<T>& ref, const MissionConfig& c) {
  MissionConfig copy = c;  // getters work on a copy: the reference accessors take a mutable config
  return ConfigValue(ref(copy));
}

ConfigKey dbl(std::string name, std::string help, Ref<double> ref) {
  return {std::move(name), Type::kDouble, std::move(help),
          [ref](MissionConfig& c, const ConfigValue& v) { ref(c) = std::get<double>(v); },
          [ref](const MissionConfig& c) { return read(ref, c); }};
}

ConfigKey boolean(std::string name, std::string help, Ref<bool> ref) {
  return {std::move(name), Type::kBool, std::move(help),
          [ref](MissionConfig& c, const ConfigValue& v) { ref(c) = std::get<bool>(v); },
          [ref](const MissionConfig& c) { return read(ref, c); }};
}

ConfigKey text(std::string name, std::string help, Ref<std::string> ref) {
  return {std::move(name), Type::kString, std::move(help),
          [ref](MissionConfig& c, const ConfigValue& v) { ref(c) = std::get<std::string>(v); },
          [ref](const MissionConfig& c) { return read(ref, c); }};
}

ConfigKey list(std::string name, std::string help, Ref<std::vector<double>> ref) {
  return {std::move(name), Type::kDoubleList, std::move(help),
          [ref](MissionConfig& c, const ConfigValue& v) { ref(c) = std::get<std::vector<double>>(v); },
          [ref](const MissionConfig& c) { return read(ref, c); }};
}

// Integers of any width, range-checked on the way in.
template <class I>
ConfigKey integer(std::string name, std::string help, Ref<I> ref) {
  const std::string n = name;
  return {std::move(name), Type::kInt, std::move(help),
          [ref, n](MissionConfig& c, const ConfigValue& v) {
            const long long x = std::get<long long>(v);
            if (x < static_cast<long long>(std::numeric_limits<I>::min()) ||
                (x > 0 && static_cast<unsigned long long>(x) > static_cast<unsigned long long>(std::numeric_limits<I>::max()))) {
              throw std::invalid_argument("setting '" + n + "' is out of range (got " + std::to_string(x) + ")");
            }
            ref(c) = static_cast<I>(x);
          },
          [ref](const MissionConfig& c) {
            MissionConfig copy = c;
            return ConfigValue(static_cast<long long>(ref(copy)));
          }};
}

std::vector<ConfigKey> makeKeys() {
  std::vector<ConfigKey> k;
  // ---- the mission
  k.push_back(text("planner", "pareto-mcts | mcts-entropy | mcts-weighted | nearest-frontier | explore-lite | greedy-info | frontier-tour",
                   [](MissionConfig& c) -> std::string& { return c.planner; }));
  k.push_back(integer<std::uint64_t>("seed", "seeds the laser noise and the planner",
                                     [](MissionConfig& c) -> std::uint64_t& { return c.seed; }));
  k.push_back(dbl("coverage_target", "stop at this ground-truth coverage, (0, 1]",
                  [](MissionConfig& c) -> double& { return c.coverage_target; }));
  k.push_back(dbl("max_time_s", "stop after this much simulated time", [](MissionConfig& c) -> double& { return c.max_time_s; }));
  k.push_back(integer<std::size_t>("max_steps", "stop after this many simulator steps (0: no limit)",
                                   [](MissionConfig& c) -> std::size_t& { return c.max_steps; }));
  // ---- simulator, robot, laser
  k.push_back(dbl("sim.dt_s", "simulator step", [](MissionConfig& c) -> double& { return c.sim.dt_s; }));
  k.push_back(dbl("sim.scan_rate_hz", "laser scans per second", [](MissionConfig& c) -> double& { return c.sim.scan_rate_hz; }));
  k.push_back(dbl("robot.radius_m", "the robot's disc footprint", [](MissionConfig& c) -> double& { return c.sim.robot.radius_m; }));
  k.push_back(dbl("robot.max_linear_speed_mps", "", [](MissionConfig& c) -> double& { return c.sim.robot.limits.max_linear_speed_mps; }));
  k.push_back(dbl("robot.max_reverse_speed_mps", "", [](MissionConfig& c) -> double& { return c.sim.robot.limits.max_reverse_speed_mps; }));
  k.push_back(dbl("robot.max_angular_speed_radps", "", [](MissionConfig& c) -> double& { return c.sim.robot.limits.max_angular_speed_radps; }));
  k.push_back(integer<int>("laser.num_beams", "", [](MissionConfig& c) -> int& { return c.sim.scanner.num_beams; }));
  k.push_back(dbl("laser.fov_rad", "field of view (2 pi: all around)", [](MissionConfig& c) -> double& { return c.sim.scanner.fov_rad; }));
  k.push_back(dbl("laser.range_min_m", "", [](MissionConfig& c) -> double& { return c.sim.scanner.range_min_m; }));
  k.push_back(dbl("laser.range_max_m", "the sensor range (also the map's and the planners')",
                  [](MissionConfig& c) -> double& { return c.sim.scanner.range_max_m; }));
  k.push_back(dbl("laser.range_noise_stddev_m", "Gaussian range noise",
                  [](MissionConfig& c) -> double& { return c.sim.scanner.range_noise_stddev_m; }));
  k.push_back(boolean("laser.border_is_solid", "the map's border stops beams (the robot cannot leave the map)",
                      [](MissionConfig& c) -> bool& { return c.sim.scanner.border_is_solid; }));
  k.push_back(dbl("laser.dropout_probability", "beams that return nothing",
                  [](MissionConfig& c) -> double& { return c.sim.scanner.dropout_probability; }));
  // ---- faults between the simulator and the explorer (mission/faults.h); none by default
  k.push_back(dbl("faults.nan_fraction", "per beam: NaN or +inf instead of the range, [0, 1]",
                  [](MissionConfig& c) -> double& { return c.faults.nan_fraction; }));
  k.push_back(integer<int>("faults.beam_count_change_every", "every N-th scan has half the beams (0: never)",
                           [](MissionConfig& c) -> int& { return c.faults.beam_count_change_every; }));
  k.push_back(dbl("faults.late_fraction", "scans delivered one scan late, out of order, [0, 1]",
                  [](MissionConfig& c) -> double& { return c.faults.late_fraction; }));
  k.push_back(dbl("faults.pose_jitter_m", "localisation error told to the explorer, per axis, std dev",
                  [](MissionConfig& c) -> double& { return c.faults.pose_jitter_m; }));
  k.push_back(dbl("faults.pose_jitter_rad", "heading error told to the explorer, std dev",
                  [](MissionConfig& c) -> double& { return c.faults.pose_jitter_rad; }));
  k.push_back(dbl("faults.pose_jitter_correlation_s", "0: a fresh error every step; else its time constant",
                  [](MissionConfig& c) -> double& { return c.faults.pose_jitter_correlation_s; }));
  k.push_back(integer<int>("faults.obstacle_count", "obstacles that appear on the robot's path (0: none)",
                           [](MissionConfig& c) -> int& { return c.faults.obstacle_count; }));
  k.push_back(dbl("faults.obstacle_first_s", "when the first may appear, simulated s",
                  [](MissionConfig& c) -> double& { return c.faults.obstacle_first_s; }));
  k.push_back(dbl("faults.obstacle_every_s", "time between two", [](MissionConfig& c) -> double& { return c.faults.obstacle_every_s; }));
  k.push_back(dbl("faults.obstacle_size_m", "side of the square", [](MissionConfig& c) -> double& { return c.faults.obstacle_size_m; }));
  k.push_back(dbl("faults.obstacle_ahead_m", "how far along the path ahead of the robot",
                  [](MissionConfig& c) -> double& { return c.faults.obstacle_ahead_m; }));
  k.push_back(boolean("faults.obstacle_may_block", "false: obstacles always leave a way round",
                      [](MissionConfig& c) -> bool& { return c.faults.obstacle_may_block; }));
  // ---- the map
  k.push_back(dbl("map.hinge_spacing_m", "BHM hinge lattice", [](MissionConfig& c) -> double& { return c.explorer.map.bhm.hinge_spacing_m; }));
  k.push_back(dbl("map.gamma", "RBF precision, 1/m^2", [](MissionConfig& c) -> double& { return c.explorer.map.bhm.gamma; }));
  k.push_back(dbl("map.kernel_cutoff", "", [](MissionConfig& c) -> double& { return c.explorer.map.bhm.kernel_cutoff; }));
  k.push_back(dbl("map.prior_variance", "", [](MissionConfig& c) -> double& { return c.explorer.map.bhm.prior_variance; }));
  k.push_back(boolean("map.use_bias", "a global bias weight (unseen space then reads free)",
                      [](MissionConfig& c) -> bool& { return c.explorer.map.bhm.use_bias; }));
  k.push_back(integer<int>("map.em_iterations", "", [](MissionConfig& c) -> int& { return c.explorer.map.bhm.em_iterations; }));
  k.push_back(dbl("map.resolution_m", "fused-map cells", [](MissionConfig& c) -> double& { return c.explorer.map.map.resolution_m; }));
  k.push_back(dbl("map.free_sample_spacing_m", "one free training point per this much beam",
                  [](MissionConfig& c) -> double& { return c.explorer.map.training.free_sample_spacing_m; }));
  // ---- the view
  k.push_back(dbl("view.free_max_p", "p at or below this is free", [](MissionConfig& c) -> double& { return c.explorer.view.free_max_p; }));
  k.push_back(dbl("view.occupied_min_p", "p at or above this is occupied", [](MissionConfig& c) -> double& { return c.explorer.view.occupied_min_p; }));
  k.push_back(boolean("view.free_needs_a_beam", "for the frontiers a free cell no beam reached is unknown (beam_coverage.h)",
                      [](MissionConfig& c) -> bool& { return c.explorer.view.free_needs_a_beam; }));
  k.push_back(boolean("view.driven_space_passable", "paths may pass where the robot has driven (driven_space.h)",
                      [](MissionConfig& c) -> bool& { return c.explorer.view.driven_space_passable; }));
  k.push_back(dbl("view.wall_band_m", "in-between cells this close to a wall are not unknown",
                  [](MissionConfig& c) -> double& { return c.explorer.view.wall_band_m; }));
  k.push_back(dbl("view.clearance_margin_m", "kept free around the footprint when planning",
                  [](MissionConfig& c) -> double& { return c.explorer.view.clearance_margin_m; }));
  k.push_back(dbl("view.passage_margin_m", "least margin of a path in a narrow passage",
                  [](MissionConfig& c) -> double& { return c.explorer.view.passage_margin_m; }));
  // ---- the explorer loop
  k.push_back(dbl("explorer.integrate_min_travel_m", "integrate a scan after this much travel",
                  [](MissionConfig& c) -> double& { return c.explorer.integrate_min_travel_m; }));
  k.push_back(dbl("explorer.integrate_min_turn_rad", "... or this much turning",
                  [](MissionConfig& c) -> double& { return c.explorer.integrate_min_turn_rad; }));
  k.push_back(dbl("explorer.footprint_free_radius_m", "the robot's footprint is free space",
                  [](MissionConfig& c) -> double& { return c.explorer.footprint_free_radius_m; }));
  k.push_back(dbl("explorer.fd_memory_decay_per_scan", "frontier-dynamics memory decay, [0, 1]",
                  [](MissionConfig& c) -> double& { return c.explorer.fd_memory_decay_per_scan; }));
  k.push_back(dbl("explorer.check_period_s", "a planning cycle at least this often",
                  [](MissionConfig& c) -> double& { return c.explorer.check_period_s; }));
  k.push_back(dbl("explorer.safety_lookahead_s", "", [](MissionConfig& c) -> double& { return c.explorer.safety_lookahead_s; }));
  k.push_back(dbl("explorer.hit_safety_range_m", "raw scan hits this close are checked on the look-ahead arc (0: none)",
                  [](MissionConfig& c) -> double& { return c.explorer.hit_safety_range_m; }));
  k.push_back(dbl("explorer.tight_lookahead_m", "stopped at a jamb, rejoin the path this far ahead (0: never)",
                  [](MissionConfig& c) -> double& { return c.explorer.tight_lookahead_m; }));
  k.push_back(dbl("explorer.hit_max_deflection_radps", "stopped for a hit, steer round it turning up to this much more or less (0: never)",
                  [](MissionConfig& c) -> double& { return c.explorer.hit_max_deflection_radps; }));
  k.push_back(dbl("explorer.spin_timeout_s", "this long in one spot is a spin: back out the way the robot came (0: never)",
                  [](MissionConfig& c) -> double& { return c.explorer.spin_timeout_s; }));
  k.push_back(dbl("explorer.spin_max_motion_m", "less motion than this over the spin timeout is none",
                  [](MissionConfig& c) -> double& { return c.explorer.spin_max_motion_m; }));
  k.push_back(dbl("explorer.back_out_m", "a spin backs out this far along the robot's trail",
                  [](MissionConfig& c) -> double& { return c.explorer.back_out_m; }));
  k.push_back(boolean("explorer.hit_contact_check", "hits next to known walls are checked for contact (the disc and hit_contact_margin_m)",
                      [](MissionConfig& c) -> bool& { return c.explorer.hit_contact_check; }));
  k.push_back(dbl("explorer.hit_contact_margin_m", "the contact check's margin (a hit lies on a wall cell's face)",
                  [](MissionConfig& c) -> double& { return c.explorer.hit_contact_margin_m; }));
  k.push_back(dbl("explorer.hit_safety_margin_m", "kept between the robot's disc and a hit",
                  [](MissionConfig& c) -> double& { return c.explorer.hit_safety_margin_m; }));
  k.push_back(dbl("explorer.hit_mark_memory_s", "a hit that stopped the robot stays an obstacle this long",
                  [](MissionConfig& c) -> double& { return c.explorer.hit_mark_memory_s; }));
  k.push_back(dbl("explorer.progress_timeout_s", "blacklist a goal after this long without progress",
                  [](MissionConfig& c) -> double& { return c.explorer.progress_timeout_s; }));
  k.push_back(dbl("explorer.new_obstacle_range_m", "scan hits this close in free space make a cycle now (0: never)",
                  [](MissionConfig& c) -> double& { return c.explorer.new_obstacle_range_m; }));
  k.push_back(integer<int>("explorer.new_obstacle_min_beams", "... at least this many of them",
                           [](MissionConfig& c) -> int& { return c.explorer.new_obstacle_min_beams; }));
  k.push_back(boolean("explorer.no_return_stops_at_known_walls", "a beam that did not return is not used through a known wall",
                      [](MissionConfig& c) -> bool& { return c.explorer.no_return_stops_at_known_walls; }));
  k.push_back(integer<int>("explorer.max_recoveries", "recovery and approach moves in a row before the explorer stops",
                           [](MissionConfig& c) -> int& { return c.explorer.max_recoveries; }));
  k.push_back(dbl("explorer.stall_timeout_s", "a command held this long without motion is a stall (0: never)",
                  [](MissionConfig& c) -> double& { return c.explorer.stall_timeout_s; }));
  k.push_back(dbl("explorer.stall_min_speed_mps", "slower commands are not watched for a stall",
                  [](MissionConfig& c) -> double& { return c.explorer.stall_min_speed_mps; }));
  k.push_back(dbl("explorer.stall_max_motion_m", "less motion than this over the stall timeout is none",
                  [](MissionConfig& c) -> double& { return c.explorer.stall_max_motion_m; }));
  k.push_back(dbl("explorer.approach_min_gain_m", "an approach move must bring unreachable frontiers this much nearer",
                  [](MissionConfig& c) -> double& { return c.explorer.approach_min_gain_m; }));
  k.push_back(dbl("explorer.blacklist_radius_m", "", [](MissionConfig& c) -> double& { return c.explorer.blacklist_radius_m; }));
  k.push_back(dbl("explorer.min_frontier_size_m", "smaller frontier clusters are ignored",
                  [](MissionConfig& c) -> double& { return c.explorer.frontiers.min_size_m; }));
  k.push_back(boolean("explorer.frontier_size_counts_wall_band", "the wall band at a frontier's ends counts towards its size (off: see frontiers.h)",
                      [](MissionConfig& c) -> bool& { return c.explorer.frontiers.count_wall_band; }));
  k.push_back(dbl("explorer.approach_radius_m", "a frontier is reached from this close",
                  [](MissionConfig& c) -> double& { return c.explorer.paths.approach_radius_m; }));
  k.push_back(dbl("explorer.clearance_cost_weight", "paths keep away from walls",
                  [](MissionConfig& c) -> double& { return c.explorer.paths.clearance_cost_weight; }));
  // ---- the path follower
  k.push_back(dbl("follower.cruise_speed_mps", "also the speed of the tree's motion primitives",
                  [](MissionConfig& c) -> double& { return c.explorer.follower.cruise_speed_mps; }));
  k.push_back(dbl("follower.lookahead_m", "", [](MissionConfig& c) -> double& { return c.explorer.follower.lookahead_m; }));
  k.push_back(dbl("follower.max_angular_speed_radps", "", [](MissionConfig& c) -> double& { return c.explorer.follower.max_angular_speed_radps; }));
  k.push_back(dbl("follower.goal_tolerance_m", "", [](MissionConfig& c) -> double& { return c.explorer.follower.goal_tolerance_m; }));
  // ---- the tree planners
  k.push_back(integer<std::uint64_t>("mcts.iterations", "iterations per plan",
                                     [](MissionConfig& c) -> std::uint64_t& { return c.planners.mcts.mcts.max_iterations; }));
  k.push_back(dbl("mcts.max_plan_s", "wall-clock cap per plan (0: none)", [](MissionConfig& c) -> double& { return c.planners.mcts.max_plan_s; }));
  k.push_back(dbl("mcts.exploration_c", "Pareto UCB weight", [](MissionConfig& c) -> double& { return c.planners.mcts.mcts.exploration_c; }));
  k.push_back(integer<int>("mcts.rollout_depth", "random arcs per rollout", [](MissionConfig& c) -> int& { return c.planners.mcts.mcts.rollout_depth; }));
  k.push_back(integer<int>("mcts.max_tree_depth", "0: no limit", [](MissionConfig& c) -> int& { return c.planners.mcts.mcts.max_tree_depth; }));
  k.push_back(boolean("mcts.reuse_tree", "keep the subtree the robot reached", [](MissionConfig& c) -> bool& { return c.planners.mcts.mcts.reuse_tree; }));
  k.push_back(list("mcts.turn_rates_radps", "the arcs' turn rates", [](MissionConfig& c) -> std::vector<double>& {
    return c.planners.mcts.problem.turn_rates_radps;
  }));
  k.push_back(dbl("mcts.action_duration_s", "each arc's duration", [](MissionConfig& c) -> double& { return c.planners.mcts.problem.action_duration_s; }));
  k.push_back(dbl("mcts.turn_in_place_rad", "turning on the spot (0: none)", [](MissionConfig& c) -> double& { return c.planners.mcts.problem.turn_in_place_rad; }));
  k.push_back(dbl("mcts.discount", "", [](MissionConfig& c) -> double& { return c.planners.mcts.problem.discount; }));
  k.push_back(dbl("mcts.frontier_weight", "mcts-weighted: entropy + this x frontier dynamics",
                  [](MissionConfig& c) -> double& { return c.planners.mcts.problem.frontier_weight; }));
  k.push_back(dbl("mcts.min_local_gain_nats_m2", "below this the tree's plan counts as nothing (frontier fallback)",
                  [](MissionConfig& c) -> double& { return c.planners.mcts.min_local_gain_nats_m2; }));
  k.push_back(dbl("mcts.straight_rollout_probability", "rollouts try the straight arc first with this probability",
                  [](MissionConfig& c) -> double& { return c.planners.mcts.problem.straight_rollout_probability; }));
  k.push_back(ConfigKey{"mcts.fallback", Type::kString, "the global move's goal: nearest-frontier | explore-lite | greedy-info | frontier-tour",
                        [](MissionConfig& c, const ConfigValue& v) {
                          c.planners.mcts.fallback.strategy = parseFrontierStrategy(std::get<std::string>(v));
                        },
                        [](const MissionConfig& c) { return ConfigValue(toString(c.planners.mcts.fallback.strategy)); }});
  k.push_back(integer<int>("mcts.num_rays", "sensor model rays", [](MissionConfig& c) -> int& { return c.planners.mcts.problem.information.num_rays; }));
  k.push_back(dbl("mcts.information_resolution_m", "sensor model grid", [](MissionConfig& c) -> double& {
    return c.planners.mcts.problem.information.resolution_m;
  }));
  // ---- the frontier planners
  k.push_back(dbl("frontier.potential_scale", "explore-lite", [](MissionConfig& c) -> double& { return c.planners.explore_lite.cost.potential_scale; }));
  k.push_back(dbl("frontier.gain_scale", "explore-lite", [](MissionConfig& c) -> double& { return c.planners.explore_lite.cost.gain_scale; }));
  k.push_back(dbl("frontier.orientation_scale", "explore-lite (unused, as in explore_lite)",
                  [](MissionConfig& c) -> double& { return c.planners.explore_lite.cost.orientation_scale; }));
  k.push_back(dbl("frontier.min_frontier_size_m", "explore-lite's own frontier search (size x resolution)",
                  [](MissionConfig& c) -> double& { return c.planners.explore_lite.cost.min_frontier_size_m; }));
  k.push_back(dbl("frontier.planner_frequency_hz", "explore-lite's timer",
                  [](MissionConfig& c) -> double& { return c.planners.explore_lite.planner_frequency_hz; }));
  k.push_back(dbl("frontier.progress_timeout_s", "explore-lite's own progress timeout",
                  [](MissionConfig& c) -> double& { return c.planners.explore_lite.progress_timeout_s; }));
  k.push_back(integer<int>("frontier.tour_max_viewpoints", "frontier-tour: viewpoints in the tour, nearest by path, [1, 16]",
                           [](MissionConfig& c) -> int& { return c.planners.tour.scoring.tour_max_viewpoints; }));
  k.push_back(dbl("frontier.tour_replan_period_s", "frontier-tour: re-plan the tour this often (0: on events only)",
                  [](MissionConfig& c) -> double& { return c.planners.tour.replan_period_s; }));
  k.push_back(dbl("frontier.info_distance_offset_m", "greedy-info: gain / (path + this)",
                  [](MissionConfig& c) -> double& { return c.planners.greedy.scoring.info_distance_offset_m; }));
  return k;
}

// The shortest decimal that reads back to the same double (printed configs round-trip exactly).
std::string shortest(double v) {
  for (int precision = 6; precision <= 17; ++precision) {
    std::ostringstream os;
    os.precision(precision);
    os << v;
    if (std::stod(os.str()) == v) return os.str();
  }
  return std::to_string(v);
}

std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + excerpt(n.Scalar(), 40) + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

ConfigValue fromYaml(const ConfigKey& key, const YAML::Node& n, const std::string& where) {
  const auto bad = [&]() -> ConfigValue {
    throw std::runtime_error(where + ": setting '" + key.name + "' must be a " + toString(key.type) + " (got " +
                             describe(n) + ")");
  };
  try {
    switch (key.type) {
      case Type::kBool:
        if (!n.IsScalar()) return bad();
        return n.as<bool>();
      case Type::kInt:
        if (!n.IsScalar()) return bad();
        return n.as<long long>();
      case Type::kDouble: {
        if (!n.IsScalar()) return bad();
        const double v = n.as<double>();
        return v;
      }
      case Type::kString:
        if (!n.IsScalar()) return bad();
        return n.as<std::string>();
      case Type::kDoubleList: {
        if (!n.IsSequence()) return bad();
        std::vector<double> out;
        for (const YAML::Node& e : n) {
          if (!e.IsScalar()) return bad();
          out.push_back(e.as<double>());
        }
        return out;
      }
    }
  } catch (const YAML::Exception&) {
    return bad();
  }
  return bad();
}

void flatten(const YAML::Node& node, const std::string& prefix, const std::string& where, MissionConfig& config) {
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) throw std::runtime_error(where + ": keys must be names");
    const std::string name = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    const ConfigKey* key = findConfigKey(name);
    if (key == nullptr && kv.second.IsMap()) {
      flatten(kv.second, name, where, config);
      continue;
    }
    if (key == nullptr) throw std::runtime_error(where + ": unknown setting '" + excerpt(name, 80) + "'");
    key->set(config, fromYaml(*key, kv.second, where));
  }
}

}  // namespace

std::string toString(ConfigKey::Type type) {
  switch (type) {
    case Type::kBool: return "bool";
    case Type::kInt: return "int";
    case Type::kDouble: return "number";
    case Type::kString: return "text";
    case Type::kDoubleList: return "list of numbers";
  }
  return "?";
}

const std::vector<ConfigKey>& missionConfigKeys() {
  static const std::vector<ConfigKey> keys = makeKeys();
  return keys;
}

const ConfigKey* findConfigKey(const std::string& name) {
  for (const ConfigKey& k : missionConfigKeys()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

void setConfigValue(MissionConfig& config, const std::string& name, const ConfigValue& value) {
  const ConfigKey* key = findConfigKey(name);
  if (key == nullptr) throw std::invalid_argument("unknown setting '" + name + "'");
  ConfigValue v = value;
  if (key->type == Type::kDouble && std::holds_alternative<long long>(v)) v = static_cast<double>(std::get<long long>(v));
  if (key->type == Type::kInt && std::holds_alternative<double>(v)) {
    const double d = std::get<double>(v);
    if (std::floor(d) != d || !(std::abs(d) < 9e18)) {
      throw std::invalid_argument("setting '" + name + "' must be an integer (got " + std::to_string(d) + ")");
    }
    v = static_cast<long long>(d);
  }
  const bool ok = (key->type == Type::kBool && std::holds_alternative<bool>(v)) ||
                  (key->type == Type::kInt && std::holds_alternative<long long>(v)) ||
                  (key->type == Type::kDouble && std::holds_alternative<double>(v)) ||
                  (key->type == Type::kString && std::holds_alternative<std::string>(v)) ||
                  (key->type == Type::kDoubleList && std::holds_alternative<std::vector<double>>(v));
  if (!ok) throw std::invalid_argument("setting '" + name + "' must be a " + toString(key->type));
  key->set(config, v);
}

void loadMissionConfigYamlString(const std::string& text, const std::string& name, MissionConfig& config) {
  const std::string where = "config '" + name + "'";
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(where + ": not valid YAML (" + excerpt(e.msg, 200) + ")");
  }
  if (root.IsNull()) return;  // an empty file sets nothing
  if (!root.IsMap()) throw std::runtime_error(where + ": expected a map of settings");
  try {
    flatten(root, "", where, config);
    config.validate();
  } catch (const std::invalid_argument& e) {  // a value the structs refuse: named, with the file
    throw std::runtime_error(where + ": " + excerpt(e.what(), 300));
  }
}

void loadMissionConfigYaml(const std::string& path, MissionConfig& config) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open config '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  loadMissionConfigYamlString(os.str(), path, config);
}

std::string missionConfigYaml(const MissionConfig& config) {
  std::ostringstream os;
  os << "# hilbert_explorer mission settings (hilbert-explore --config FILE); every key is optional\n";
  std::string section;
  for (const ConfigKey& k : missionConfigKeys()) {
    const auto dot = k.name.find('.');
    const std::string sec = dot == std::string::npos ? "" : k.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    if (sec != section) {
      section = sec;
      if (!sec.empty()) os << sec << ":\n";
    }
    os << (sec.empty() ? "" : "  ") << leaf << ": ";
    const ConfigValue v = k.get(config);
    if (std::holds_alternative<bool>(v)) os << (std::get<bool>(v) ? "true" : "false");
    if (std::holds_alternative<long long>(v)) os << std::get<long long>(v);
    if (std::holds_alternative<double>(v)) os << shortest(std::get<double>(v));
    if (std::holds_alternative<std::string>(v)) {  // quoted and escaped by yaml-cpp where YAML needs it
      YAML::Emitter e;
      e << std::get<std::string>(v);
      os << e.c_str();
    }
    if (std::holds_alternative<std::vector<double>>(v)) {
      os << "[";
      const auto& l = std::get<std::vector<double>>(v);
      for (std::size_t i = 0; i < l.size(); ++i) os << (i ? ", " : "") << shortest(l[i]);
      os << "]";
    }
    if (!k.help.empty()) os << "  # " << k.help;
    os << "\n";
  }
  return os.str();
}

}  // namespace hilbert_explorer
