#pragma once
/// \file params.h
/// The one place of the package that reads ROS parameters. Every node's settings are a Config
/// struct with its defaults in-class (the core's structs for everything the core does), and
/// `read*Config(private_nh)` fills it:
///
/// - Core settings come through the core's settings table (hilbert_explorer/mission/config_keys.h):
///   the dotted name "mcts.iterations" is the private parameter `~mcts/iterations`,
///   "planner" is `~planner`, and so on: one name in YAML configs, on the command line
///   (hilbert-explore --config) and here. Ints are accepted for numbers; everything else must have
///   the setting's type.
/// - The node's own settings (frames, rates, topics) are plain private parameters.
/// - Any private parameter that is neither is an error ("unknown parameter '~mcts/iteratons'"),
///   so a typo never silently falls back to a default.
/// - The structs' validate() checks the values.
/// Every problem throws ParamError with a one-line message naming the parameter; the nodes'
/// main turns it into ROS_FATAL and a non-zero exit (node_main.h).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "hilbert_explorer/mapping/fused_map.h"
#include "hilbert_explorer/mapping/occupancy_octree.h"
#include "hilbert_explorer/mission/mission.h"

namespace hilbert_explorer_ros {

namespace he = hilbert_explorer;

/// A bad, mistyped or unknown parameter; what() names it.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Frame names (REP-105).
struct FrameConfig {
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
};

/// explorer_node (explorer_node.h).
struct ExplorerNodeConfig {
  /// Robot ("robot.*": radius, limits), laser ("laser.*"; only range_max_m acts here: the map's and
  /// the planners' range), map, view, explorer, follower and planner settings; fitted with
  /// he::fitExplorerToRobot, so `mission.explorer` / `mission.planners` are what the Explorer gets.
  he::MissionConfig mission;
  FrameConfig frames;
  bool explore = true;                 ///< false: map only (no planning, no cmd_vel)
  /// true: one control step per `sim_step` message of a lockstep sim_node, after that step's scan,
  /// at the step's time and pose: the CLI's loop (hilbert-explore) through ROS. explore only.
  bool lockstep = false;
  double control_rate_hz = 20.0;       ///< Explorer::update (and cmd_vel) at least this often; the CLI's 0.05 s step
  double map_publish_rate_hz = 1.0;    ///< occupancy / entropy / frontier-dynamics grids, at most this often
  double octomap_publish_rate_hz = 0.2;  ///< OctoMap voxel markers and cloud, at most this often (0: only on request)
  double tf_timeout_s = 0.3;           ///< a scan whose sensor pose tf cannot give within this (wall) time is dropped
  double max_scan_age_s = 1.0;         ///< scans older than this (ROS time, at their turn) are dropped as stale
  double fd_display_max = 0.25;        ///< frontier dynamics shown as 100 at and above this value
  he::OccupancyGridConfig grid;        ///< probabilities -> grid values (~grid/trinary, ...)
  he::OctreeExportConfig octomap;      ///< ~octomap/wall_height_m, ~octomap/resolution_m, ...
  std::string octomap_path = "hilbert_explorer_map.bt";  ///< where ~save_octomap writes (relative: to the node's cwd, $ROS_HOME)
  std::string stats_path;              ///< if set: latency and cycle statistics written here (JSON) at shutdown
  void validate() const;
};

/// sim_node (sim_node.h).
struct SimNodeConfig {
  /// "sim.*" (dt, scan rate), "robot.*", "laser.*" (beams, range, noise), "seed".
  he::MissionConfig mission;
  FrameConfig frames;
  std::string laser_frame = "base_laser";
  std::string map_path;                ///< required: a map_server YAML or an image
  double image_resolution_m = 0.1;     ///< metres per pixel of a bare image (a YAML gives its own)
  std::optional<he::Pose2> start;      ///< ~start: [x, y, theta]; else the map's, else the default
  double realtime_factor = 1.0;        ///< simulated seconds per wall second, > 0
  bool publish_clock = true;           ///< drive /clock (run the other nodes with /use_sim_time)
  /// true: after each step publish `sim_step` and wait for the explorer's cmd_vel before the next
  /// one (the explorer with ~lockstep), so ROS runs the CLI's loop step for step; realtime_factor
  /// then caps the speed. Needs publish_clock.
  bool lockstep = false;
  double lockstep_timeout_s = 5.0;     ///< wall seconds a lockstep step waits for cmd_vel before going on
  double cmd_timeout_s = 0.5;          ///< simulated seconds; an older cmd_vel counts as zero
  double coverage_rate_hz = 2.0;       ///< coverage / path length topics, simulated Hz
  std::string summary_path;            ///< if set: coverage, path length and thresholds written here (JSON)
  void validate() const;
};

/// carmen_replay_node (carmen_replay_node.h).
struct ReplayNodeConfig {
  FrameConfig frames;
  std::string log_path;                ///< required: a CARMEN log (FLASER lines)
  double rate_hz = 10.0;               ///< scans per wall second, > 0
  int max_scans = 0;                   ///< 0: the whole log
  double range_max_m = 40.0;           ///< the LaserScan's range_max (the Intel log: 40 m usable)
  double no_return_range_m = 81.83;    ///< log ranges at or above this are published as +inf
  double start_delay_s = 1.0;          ///< wall seconds before the first scan (subscribers connect)
  void validate() const;
};

/// Read the private parameters of `pnh` ("~") into the config; throw ParamError (see the file comment).
ExplorerNodeConfig readExplorerNodeConfig(const ros::NodeHandle& pnh);
SimNodeConfig readSimNodeConfig(const ros::NodeHandle& pnh);
ReplayNodeConfig readReplayNodeConfig(const ros::NodeHandle& pnh);

/// Reads the core settings table into `config`: for every key whose first section is in
/// `sections` ("" = the top-level keys such as planner and seed), the private parameter of its
/// path. Returns the parameter names it knows (relative, "mcts/iterations"). Throws ParamError
/// naming the parameter for a wrong type or a value the table refuses.
std::vector<std::string> readMissionParams(const ros::NodeHandle& pnh, const std::vector<std::string>& sections,
                                           he::MissionConfig& config);
/// The parameter path of a dotted setting name: "mcts.iterations" -> "mcts/iterations".
std::string paramPathOf(const std::string& dotted);
/// Throws ParamError naming the first private parameter of `pnh` that is not in `known`.
void requireKnownParams(const ros::NodeHandle& pnh, const std::vector<std::string>& known);

}  // namespace hilbert_explorer_ros
