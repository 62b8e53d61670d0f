#pragma once
/// \file config_keys.h
/// One table of every user-facing setting of a mission (simulator, map, explorer, planners), by a
/// dotted name ("mcts.iterations", "laser.range_noise_stddev_m"), each with its type, a one-line
/// help and a setter/getter on MissionConfig. The YAML config files of hilbert-explore and the ROS
/// package's parameters are both read through it, so a setting has one name everywhere and an
/// unknown or mistyped name is an error that names it. After setting values, the structs'
/// validate() checks the values themselves.

#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "hilbert_explorer/mission/mission.h"

namespace hilbert_explorer {

/// A setting's value: bool, integer, number, text or a list of numbers.
using ConfigValue = std::variant<bool, long long, double, std::string, std::vector<double>>;

struct ConfigKey {
  enum class Type { kBool, kInt, kDouble, kString, kDoubleList };
  std::string name;  ///< dotted, e.g. "mcts.iterations"
  Type type = Type::kDouble;
  std::string help;
  std::function<void(MissionConfig&, const ConfigValue&)> set;  ///< value already of `type`
  std::function<ConfigValue(const MissionConfig&)> get;
};

/// "bool", "int", "number", "text", "list of numbers".
std::string toString(ConfigKey::Type type);

/// Every setting, in a stable order (grouped by section).
const std::vector<ConfigKey>& missionConfigKeys();
/// The key of that name, or null.
const ConfigKey* findConfigKey(const std::string& name);

/// Sets one value, converting between int and number where lossless. Throws std::invalid_argument
/// "unknown setting 'x'" or "setting 'x' must be a <type> (got ...)".
void setConfigValue(MissionConfig& config, const std::string& name, const ConfigValue& value);

/// Reads a YAML file of settings (nested maps are joined with '.': `mcts: {iterations: 500}` is
/// `mcts.iterations`) into `config`, then validates it. Throws std::runtime_error
/// "config 'FILE': ..." (one line) for an unreadable file, bad YAML, an unknown key, a wrong type
/// or a value the structs refuse (naming the field).
void loadMissionConfigYaml(const std::string& path, MissionConfig& config);
/// The same from YAML text (`name` is used in messages).
void loadMissionConfigYamlString(const std::string& text, const std::string& name, MissionConfig& config);

/// Every setting of `config` as a YAML document (sections as nested maps), with help comments:
/// what `hilbert-explore --print-config` prints, and a valid input for loadMissionConfigYaml.
std::string missionConfigYaml(const MissionConfig& config);

}  // namespace hilbert_explorer
