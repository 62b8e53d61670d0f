#include "hilbert_explorer_ros/params.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <ros/param.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/mission/config_keys.h"

namespace hilbert_explorer_ros {
namespace {

using XmlRpc::XmlRpcValue;

std::string describe(XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpcValue::TypeBoolean: return std::string("the bool ") + (static_cast<bool>(v) ? "true" : "false");
    case XmlRpcValue::TypeInt: return "the int " + std::to_string(static_cast<int>(v));
    case XmlRpcValue::TypeDouble: return "the number " + std::to_string(static_cast<double>(v));
    case XmlRpcValue::TypeString: return "the text '" + static_cast<std::string>(v) + "'";
    case XmlRpcValue::TypeArray: return "a list";
    case XmlRpcValue::TypeStruct: return "a map";
    default: return "an unsupported value";
  }
}

// The parameter as the user sees it: "~mcts/iterations (/explorer/mcts/iterations)".
std::string nameOf(const ros::NodeHandle& pnh, const std::string& path) {
  return "~" + path + " (" + pnh.resolveName(path) + ")";
}

[[noreturn]] void badType(const ros::NodeHandle& pnh, const std::string& path, const std::string& wanted, XmlRpcValue& v) {
  throw ParamError("parameter " + nameOf(pnh, path) + " must be " + wanted + " (got " + describe(v) + ")");
}

bool isNumber(XmlRpcValue& v) { return v.getType() == XmlRpcValue::TypeDouble || v.getType() == XmlRpcValue::TypeInt; }
double asNumber(XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(v)) : static_cast<double>(v);
}

// A node's own parameters: read when present (keeping the default otherwise) and recorded as known.
class Reader {
 public:
  explicit Reader(const ros::NodeHandle& pnh) : pnh_(pnh) {}
  bool fetch(const std::string& path, XmlRpcValue& v) {
    known_.push_back(path);
    return pnh_.getParam(path, v);
  }
  void get(const std::string& path, double& out) {
    XmlRpcValue v;
    if (!fetch(path, v)) return;
    if (!isNumber(v)) badType(pnh_, path, "a number", v);
    out = asNumber(v);
  }
  void get(const std::string& path, int& out) {
    XmlRpcValue v;
    if (!fetch(path, v)) return;
    if (v.getType() != XmlRpcValue::TypeInt) badType(pnh_, path, "an int", v);
    out = static_cast<int>(v);
  }
  void get(const std::string& path, bool& out) {
    XmlRpcValue v;
    if (!fetch(path, v)) return;
    if (v.getType() != XmlRpcValue::TypeBoolean) badType(pnh_, path, "a bool", v);
    out = static_cast<bool>(v);
  }
  void get(const std::string& path, std::string& out) {
    XmlRpcValue v;
    if (!fetch(path, v)) return;
    if (v.getType() != XmlRpcValue::TypeString) badType(pnh_, path, "a text", v);
    out = static_cast<std::string>(v);
  }
  void get(const std::string& path, std::optional<he::Pose2>& out) {
    XmlRpcValue v;
    if (!fetch(path, v)) return;
    const std::string wanted = "a list [x, y] or [x, y, theta] of numbers (metres, radians)";
    if (v.getType() != XmlRpcValue::TypeArray || (v.size() != 2 && v.size() != 3)) badType(pnh_, path, wanted, v);
    double xyz[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < v.size(); ++i) {
      if (!isNumber(v[i])) badType(pnh_, path, wanted, v);
      xyz[i] = asNumber(v[i]);
    }
    out = he::Pose2{xyz[0], xyz[1], xyz[2]};
  }
  void frames(FrameConfig& f) {
    get("map_frame", f.map_frame);
    get("odom_frame", f.odom_frame);
    get("base_frame", f.base_frame);
  }
  void known(const std::vector<std::string>& names) { known_.insert(known_.end(), names.begin(), names.end()); }
  const std::vector<std::string>& known() const { return known_; }
  const ros::NodeHandle& nh() const { return pnh_; }

 private:
  ros::NodeHandle pnh_;
  std::vector<std::string> known_;
};

// Runs a validate() and turns its std::invalid_argument (which names the struct field) into a
// ParamError that also says which node's parameters were at fault.
template <class F>
void validated(const ros::NodeHandle& pnh, F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    throw ParamError("bad parameter of " + pnh.getNamespace() + ": " + e.what());
  }
}

void requireFrame(const std::string& name, const std::string& value) {
  if (value.empty() || value.front() == '/') {
    throw std::invalid_argument(name + " must be a non-empty tf2 frame id without a leading '/' (got '" + value + "')");
  }
}

void validateFrames(const FrameConfig& f) {
  requireFrame("map_frame", f.map_frame);
  requireFrame("odom_frame", f.odom_frame);
  requireFrame("base_frame", f.base_frame);
  if (f.map_frame == f.base_frame) throw std::invalid_argument("map_frame and base_frame must differ");
}

}  // namespace

std::string paramPathOf(const std::string& dotted) {
  std::string p = dotted;
  std::replace(p.begin(), p.end(), '.', '/');
  return p;
}

std::vector<std::string> readMissionParams(const ros::NodeHandle& pnh, const std::vector<std::string>& sections,
                                           he::MissionConfig& config) {
  using Type = he::ConfigKey::Type;
  std::vector<std::string> known;
  for (const he::ConfigKey& key : he::missionConfigKeys()) {
    const bool wanted = std::any_of(sections.begin(), sections.end(), [&](const std::string& s) {
      return key.name == s || key.name.rfind(s + ".", 0) == 0;
    });
    if (!wanted) continue;
    const std::string path = paramPathOf(key.name);
    known.push_back(path);
    XmlRpcValue v;
    if (!pnh.getParam(path, v)) continue;
    he::ConfigValue value;
    switch (key.type) {
      case Type::kBool:
        if (v.getType() != XmlRpcValue::TypeBoolean) badType(pnh, path, "a bool", v);
        value = static_cast<bool>(v);
        break;
      case Type::kInt:
        if (v.getType() != XmlRpcValue::TypeInt) badType(pnh, path, "an int", v);
        value = static_cast<long long>(static_cast<int>(v));
        break;
      case Type::kDouble:
        if (!isNumber(v)) badType(pnh, path, "a number", v);
        value = asNumber(v);
        break;
      case Type::kString:
        if (v.getType() != XmlRpcValue::TypeString) badType(pnh, path, "a text", v);
        value = static_cast<std::string>(v);
        break;
      case Type::kDoubleList: {
        if (v.getType() != XmlRpcValue::TypeArray) badType(pnh, path, "a list of numbers", v);
        std::vector<double> list;
        for (int i = 0; i < v.size(); ++i) {
          if (!isNumber(v[i])) badType(pnh, path, "a list of numbers", v);
          list.push_back(asNumber(v[i]));
        }
        value = list;
        break;
      }
    }
    try {
      he::setConfigValue(config, key.name, value);
    } catch (const std::exception& e) {
      throw ParamError("parameter " + nameOf(pnh, path) + ": " + e.what());
    }
  }
  return known;
}

void requireKnownParams(const ros::NodeHandle& pnh, const std::vector<std::string>& known) {
  std::vector<std::string> all;
  if (!ros::param::getParamNames(all)) return;  // no master answer: nothing to check against
  const std::string prefix = pnh.getNamespace() + "/";
  const std::set<std::string> ok(known.begin(), known.end());
  for (const std::string& name : all) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rel = name.substr(prefix.size());
    if (ok.count(rel) == 0) {
      throw ParamError("unknown parameter ~" + rel + " (" + name + "); see docs/ros.md for the parameters of " +
                       pnh.getNamespace());
    }
  }
}

void ExplorerNodeConfig::validate() const {
  mission.validate();
  validateFrames(frames);
  he::requirePositive("control_rate_hz", control_rate_hz);
  he::requirePositive("map_publish_rate_hz", map_publish_rate_hz);
  he::requireNonNegative("octomap_publish_rate_hz", octomap_publish_rate_hz);
  he::requirePositive("tf_timeout_s", tf_timeout_s);
  he::requirePositive("max_scan_age_s", max_scan_age_s);
  he::requirePositive("fd_display_max", fd_display_max);
  grid.validate();
  octomap.validate();
  if (octomap_path.empty()) throw std::invalid_argument("octomap/path must not be empty");
  if (lockstep && !explore) throw std::invalid_argument("lockstep needs explore (it answers each sim step with a cmd_vel)");
}

void SimNodeConfig::validate() const {
  mission.sim.validate();
  validateFrames(frames);
  requireFrame("laser_frame", laser_frame);
  if (map_path.empty()) throw std::invalid_argument("~map is required (a map_server YAML or an image)");
  he::requirePositive("image_resolution_m", image_resolution_m);
  he::requirePositive("realtime_factor", realtime_factor);
  he::requirePositive("cmd_timeout_s", cmd_timeout_s);
  he::requirePositive("coverage_rate_hz", coverage_rate_hz);
  he::requirePositive("lockstep_timeout_s", lockstep_timeout_s);
  if (lockstep && !publish_clock) throw std::invalid_argument("lockstep needs publish_clock (steps are stamped in simulated time)");
}

void ReplayNodeConfig::validate() const {
  validateFrames(frames);
  if (log_path.empty()) throw std::invalid_argument("~log is required (a CARMEN log)");
  he::requirePositive("rate_hz", rate_hz);
  he::requireField(max_scans >= 0, "max_scans", ">= 0", max_scans);
  he::requirePositive("range_max_m", range_max_m);
  he::requirePositive("no_return_range_m", no_return_range_m);
  he::requireNonNegative("start_delay_s", start_delay_s);
}

ExplorerNodeConfig readExplorerNodeConfig(const ros::NodeHandle& pnh) {
  ExplorerNodeConfig c;
  Reader r(pnh);
  // What concerns a real robot: its footprint and limits, its laser, the map, the explorer, the
  // follower and the planners ("sim.*" belongs to sim_node). Of "laser.*" only range_max_m acts
  // here; the others are accepted so that one robot/laser YAML can be loaded into both nodes.
  r.known(readMissionParams(pnh, {"planner", "seed", "robot", "laser", "map", "view", "explorer",
                                  "follower", "mcts", "frontier"},
                            c.mission));
  r.frames(c.frames);
  r.get("explore", c.explore);
  r.get("lockstep", c.lockstep);
  r.get("control_rate_hz", c.control_rate_hz);
  r.get("map_publish_rate_hz", c.map_publish_rate_hz);
  r.get("octomap_publish_rate_hz", c.octomap_publish_rate_hz);
  r.get("tf_timeout_s", c.tf_timeout_s);
  r.get("max_scan_age_s", c.max_scan_age_s);
  r.get("fd_display_max", c.fd_display_max);
  r.get("grid/trinary", c.grid.trinary);
  r.get("grid/free_threshold", c.grid.free_threshold);
  r.get("grid/occupied_threshold", c.grid.occupied_threshold);
  r.get("grid/max_known_variance", c.grid.max_known_variance);
  r.get("octomap/resolution_m", c.octomap.resolution_m);
  r.get("octomap/wall_height_m", c.octomap.wall_height_m);
  r.get("octomap/z_min_m", c.octomap.z_min_m);
  r.get("octomap/occupied_min_p", c.octomap.occupied_min_p);
  r.get("octomap/free_max_p", c.octomap.free_max_p);
  r.get("octomap/include_free", c.octomap.include_free);
  r.get("octomap/path", c.octomap_path);
  r.get("stats_path", c.stats_path);
  requireKnownParams(pnh, r.known());
  validated(pnh, [&] {
    c.mission = he::fitExplorerToRobot(c.mission);
    he::makePlanner(c.mission.planner, c.mission.planners, c.mission.explorer.limits);  // names an unknown planner
    c.validate();
  });
  return c;
}

SimNodeConfig readSimNodeConfig(const ros::NodeHandle& pnh) {
  SimNodeConfig c;
  Reader r(pnh);
  r.known(readMissionParams(pnh, {"seed", "sim", "robot", "laser"}, c.mission));
  r.frames(c.frames);
  r.get("laser_frame", c.laser_frame);
  r.get("map", c.map_path);
  r.get("image_resolution_m", c.image_resolution_m);
  r.get("start", c.start);
  r.get("realtime_factor", c.realtime_factor);
  r.get("publish_clock", c.publish_clock);
  r.get("lockstep", c.lockstep);
  r.get("lockstep_timeout_s", c.lockstep_timeout_s);
  r.get("cmd_timeout_s", c.cmd_timeout_s);
  r.get("coverage_rate_hz", c.coverage_rate_hz);
  r.get("summary_path", c.summary_path);
  requireKnownParams(pnh, r.known());
  c.mission.sim.scanner.seed = c.mission.seed;  // as Mission does: one seed for the laser noise
  validated(pnh, [&] { c.validate(); });
  return c;
}

ReplayNodeConfig readReplayNodeConfig(const ros::NodeHandle& pnh) {
  ReplayNodeConfig c;
  Reader r(pnh);
  r.frames(c.frames);
  r.get("log", c.log_path);
  r.get("rate_hz", c.rate_hz);
  r.get("max_scans", c.max_scans);
  r.get("range_max_m", c.range_max_m);
  r.get("no_return_range_m", c.no_return_range_m);
  r.get("start_delay_s", c.start_delay_s);
  requireKnownParams(pnh, r.known());
  validated(pnh, [&] { c.validate(); });
  return c;
}

}  // namespace hilbert_explorer_ros
