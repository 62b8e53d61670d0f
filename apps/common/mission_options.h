#pragma once
// The mission settings that hilbert-explore, hilbert-soak and hilbert-bench take on their command
// line, in one place. The options write into this struct, never straight into a MissionConfig:
// a --config file is read first and then exactly the options given on the command line are laid
// over it, so "the command line overrides the file" holds and an option left out keeps the file's
// value (or the default, without a file).
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "hilbert_explorer/mission/mission.h"

namespace hilbert_explorer {

/// "x,y[,theta]" (metres, radians) -> pose. Throws std::invalid_argument naming --start.
Pose2 parseStartPose(const std::string& text);

class MissionOptions {
 public:
  /// Which groups of options a program offers.
  enum Groups : unsigned {
    kRun = 1u << 0,       ///< --config --iterations --max-time --coverage-target
    kMission = 1u << 1,   ///< --planner --seed --start (one mission's; hilbert-bench has its own lists)
    kMaxSteps = 1u << 2,  ///< --max-steps
    kLaser = 1u << 3,     ///< --noise --dropout
    kFaults = 1u << 4,    ///< --nan-ranges ... --obstacle-size (mission/faults.h)
    kAll = kRun | kMission | kMaxSteps | kLaser | kFaults,
  };

  /// Registers the groups' options on `app`; defaults shown in --help are MissionConfig's.
  void add(CLI::App& app, unsigned groups);

  /// Defaults, then the --config file (if given), then every option given on `app`'s command line.
  /// Not validated (the caller validates once it has applied its own options). Throws what
  /// loadMissionConfigYaml and parseStartPose throw.
  MissionConfig config(const CLI::App& app) const;

  /// The options given on `app`'s command line as arguments for another program (hilbert-bench
  /// --emit-jobs), each " --name value", in the order they were registered; --planner and --seed
  /// are left out (the caller writes each job's own).
  std::string forwardedArguments(const CLI::App& app) const;

  const std::string& configPath() const { return config_path_; }

 private:
  MissionConfig defaults_;
  std::vector<std::string> names_;  ///< the options add() registered, in order
  std::string config_path_, planner_, start_text_;
  std::uint64_t seed_ = defaults_.seed;
  std::uint64_t iterations_ = 0;
  std::size_t max_steps_ = defaults_.max_steps;
  double max_time_s_ = defaults_.max_time_s;
  double coverage_target_ = defaults_.coverage_target;
  double noise_m_ = defaults_.sim.scanner.range_noise_stddev_m;
  double dropout_ = defaults_.sim.scanner.dropout_probability;
  FaultConfig faults_ = defaults_.faults;
};

}  // namespace hilbert_explorer
