#include "mission_options.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/explore/planners.h"
#include "hilbert_explorer/mission/config_keys.h"

namespace hilbert_explorer {

Pose2 parseStartPose(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string field;
  while (std::getline(ss, field, ',')) {
    std::size_t n = 0;
    try {
      v.push_back(std::stod(field, &n));
    } catch (const std::exception&) {
      n = std::string::npos;
    }
    if (n != field.size()) throw std::invalid_argument("--start must be 'x,y' or 'x,y,theta' in metres and radians (got '" + text + "')");
  }
  if (v.size() < 2 || v.size() > 3) throw std::invalid_argument("--start must be 'x,y' or 'x,y,theta' (got '" + text + "')");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

void MissionOptions::add(CLI::App& app, unsigned groups) {
  const std::size_t before = app.get_options().size();
  if (groups & kRun) {
    app.add_option("--config", config_path_, "YAML settings file (hilbert-explore --print-config); options given override it");
    app.add_option("--iterations", iterations_, "tree planners: iterations per plan (default " +
                                                    std::to_string(defaults_.planners.mcts.mcts.max_iterations) + ")");
    app.add_option("--max-time", max_time_s_, "stop after this much simulated time, s")->capture_default_str();
    app.add_option("--coverage-target", coverage_target_, "stop at this ground-truth coverage")->capture_default_str();
  }
  if (groups & kMission) {
    std::string planner_help = "planner: ";
    for (const std::string& n : plannerNames()) planner_help += n + (n == plannerNames().back() ? "" : " | ");
    app.add_option("--planner", planner_, planner_help + " (default " + defaults_.planner + ")");
    app.add_option("--seed", seed_, "seed of the laser noise, the faults and the planner")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
    app.add_option("--start", start_text_, "start pose x,y[,theta] (default: the map's, else the documented default)");
  }
  if (groups & kMaxSteps) {
    app.add_option("--max-steps", max_steps_, "stop after this many 0.05 s steps (0: no limit)")->capture_default_str();
  }
  if (groups & kLaser) {
    app.add_option("--noise", noise_m_, "laser range noise, standard deviation in m")->capture_default_str();
    app.add_option("--dropout", dropout_, "laser beam dropout probability")->capture_default_str();
  }
  if (groups & kFaults) {
    FaultConfig& f = faults_;
    app.add_option("--nan-ranges", f.nan_fraction, "fault: per beam, NaN or +inf instead of the range, probability");
    app.add_option("--beam-count-change-every", f.beam_count_change_every, "fault: every N-th scan has half the beams (angle increment doubled)");
    app.add_option("--late-scans", f.late_fraction, "fault: scans delivered one scan late (out of order), probability");
    app.add_option("--pose-jitter", f.pose_jitter_m, "fault: localisation error told to the explorer, std dev per axis, m");
    app.add_option("--heading-jitter", f.pose_jitter_rad, "fault: heading error told to the explorer, std dev, rad");
    app.add_option("--jitter-correlation", f.pose_jitter_correlation_s, "fault: time constant of the pose error, s (0: a fresh error every step)");
    app.add_option("--unmapped-obstacles", f.obstacle_count, "fault: obstacles that appear on the robot's path");
    app.add_option("--obstacle-at", f.obstacle_first_s, "fault: simulated time the first obstacle may appear, s");
    app.add_option("--obstacle-every", f.obstacle_every_s, "fault: time between two obstacles, s");
    app.add_option("--obstacle-size", f.obstacle_size_m, "fault: side of an obstacle's square, m");
  }
  const auto all = app.get_options();
  for (std::size_t i = before; i < all.size(); ++i) names_.push_back(all[i]->get_name());
}

namespace {
bool given(const CLI::App& app, const char* name) {
  const CLI::Option* o = app.get_option_no_throw(name);
  return o != nullptr && o->count() > 0;
}
}  // namespace

MissionConfig MissionOptions::config(const CLI::App& app) const {
  MissionConfig cfg;
  if (!config_path_.empty()) loadMissionConfigYaml(config_path_, cfg);
  if (!planner_.empty()) cfg.planner = planner_;
  if (given(app, "--seed")) cfg.seed = seed_;
  if (given(app, "--iterations")) cfg.planners.mcts.mcts.max_iterations = iterations_;
  if (!start_text_.empty()) cfg.start = parseStartPose(start_text_);
  if (given(app, "--max-time")) cfg.max_time_s = max_time_s_;
  if (given(app, "--coverage-target")) cfg.coverage_target = coverage_target_;
  if (given(app, "--max-steps")) cfg.max_steps = max_steps_;
  if (given(app, "--noise")) cfg.sim.scanner.range_noise_stddev_m = noise_m_;
  if (given(app, "--dropout")) cfg.sim.scanner.dropout_probability = dropout_;
  FaultConfig& f = cfg.faults;
  if (given(app, "--nan-ranges")) f.nan_fraction = faults_.nan_fraction;
  if (given(app, "--beam-count-change-every")) f.beam_count_change_every = faults_.beam_count_change_every;
  if (given(app, "--late-scans")) f.late_fraction = faults_.late_fraction;
  if (given(app, "--pose-jitter")) f.pose_jitter_m = faults_.pose_jitter_m;
  if (given(app, "--heading-jitter")) f.pose_jitter_rad = faults_.pose_jitter_rad;
  if (given(app, "--jitter-correlation")) f.pose_jitter_correlation_s = faults_.pose_jitter_correlation_s;
  if (given(app, "--unmapped-obstacles")) f.obstacle_count = faults_.obstacle_count;
  if (given(app, "--obstacle-at")) f.obstacle_first_s = faults_.obstacle_first_s;
  if (given(app, "--obstacle-every")) f.obstacle_every_s = faults_.obstacle_every_s;
  if (given(app, "--obstacle-size")) f.obstacle_size_m = faults_.obstacle_size_m;
  return cfg;
}

namespace {
// A shell word: quoted unless it is plainly safe.
std::string shellWord(const std::string& w) {
  if (!w.empty() && w.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=.,/:@%") == std::string::npos) {
    return w;
  }
  std::string q = "'";
  for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string MissionOptions::forwardedArguments(const CLI::App& app) const {
  std::string out;
  for (const std::string& name : names_) {
    if (name == "--planner" || name == "--seed") continue;
    const CLI::Option* o = app.get_option_no_throw(name);
    if (o == nullptr || o->count() == 0) continue;
    out += " " + name + " " + shellWord(o->results().back());
  }
  return out;
}

}  // namespace hilbert_explorer
