// hilbert-sim-log: drives the simulated unicycle robot along waypoints (pure pursuit) on a map and
// writes its laser scans as a CARMEN FLASER log, like the Intel Research Lab log:
//   FLASER n r1 .. rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
// with the beams spanning the field of view from theta - fov/2, fov/n apart (default 180 beams over
// 180 degrees, 1 degree apart). x y theta is the true sensor pose (odometry = the same pose). A
// no-return beam is written as --no-return-range (81.83 m as in the Intel log).
//
// Example (the demo log):
//   hilbert-sim-log --map data/maps/office.yaml --waypoints data/maps/office_tour.csv
//       --out data/logs/office_sim.log
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/points_csv.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/sim/ground_truth_grid.h"
#include "hilbert_explorer/control/pure_pursuit.h"
#include "hilbert_explorer/sim/simulation.h"

namespace he = hilbert_explorer;
using he::kPi;

namespace {

// The robot must make this much progress along the path within kStuckAfterS of simulated time.
constexpr double kStuckProgressM = 0.05;
constexpr double kStuckAfterS = 30.0;

std::optional<he::Pose2> parsePose(const std::string& s) {
  if (s.empty()) return std::nullopt;
  std::stringstream ss(s);
  std::vector<double> v;
  std::string f;
  while (std::getline(ss, f, ',')) {
    std::size_t n = 0;
    const double x = std::stod(f, &n);
    if (n != f.size() || !std::isfinite(x)) throw std::invalid_argument("");
    v.push_back(x);
  }
  if (v.size() < 2 || v.size() > 3) throw std::invalid_argument("");
  return he::Pose2{v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Drive the simulated robot along waypoints and write its scans as a CARMEN FLASER log"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-sim-log");
  std::string map_path, waypoints_path, out_path, start_str, summary_path, host = "hilbert_sim";
  double resolution_m = 0.05, radius_m = 0.2, speed_mps = 0.5, max_omega_radps = 1.5, lookahead_m = 0.5;
  int beams = 180;
  double fov_deg = 180.0, max_range_m = 8.0, min_range_m = 0.0, noise_m = 0.01, dropout = 0.0;
  double scan_rate_hz = 1.0, dt_s = 0.05, no_return_m = 81.83, max_time_s = 0.0, t0_s = 0.0;
  std::uint64_t seed = 1;
  bool unknown_free = false;
  app.add_option("--map", map_path, "map: a map_server YAML or an image")->required();
  app.add_option("--resolution", resolution_m, "m/px for a bare image")->capture_default_str();
  app.add_option("--waypoints", waypoints_path, "CSV of waypoints x,y (m)")->required();
  app.add_option("--out", out_path, "output CARMEN log")->required();
  app.add_option("--start", start_str, "start pose x,y[,theta] (default: the first waypoint, facing the second)");
  app.add_option("--radius", radius_m, "robot radius (m)")->capture_default_str();
  app.add_option("--speed", speed_mps, "cruise speed (m/s)")->capture_default_str();
  app.add_option("--max-omega", max_omega_radps, "max yaw rate (rad/s)")->capture_default_str();
  app.add_option("--lookahead", lookahead_m, "pure-pursuit lookahead (m)")->capture_default_str();
  app.add_option("--beams", beams, "beams per scan")->capture_default_str();
  app.add_option("--fov-deg", fov_deg, "field of view (degrees)")->capture_default_str();
  app.add_option("--max-range", max_range_m, "max range (m)")->capture_default_str();
  app.add_option("--min-range", min_range_m, "min range (m)")->capture_default_str();
  app.add_option("--noise", noise_m, "range noise std-dev (m)")->capture_default_str();
  app.add_option("--dropout", dropout, "beam dropout probability")->capture_default_str();
  app.add_option("--seed", seed, "random seed of the scanner")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  app.add_option("--scan-rate", scan_rate_hz, "scans per second")->capture_default_str();
  app.add_option("--dt", dt_s, "simulation step (s)")->capture_default_str();
  app.add_option("--no-return-range", no_return_m, "range written for no-return beams (m)")->capture_default_str();
  app.add_option("--max-time", max_time_s, "give up after this much simulated time (s; 0: automatic)");
  app.add_option("--t0", t0_s, "timestamp of the start (s)")->capture_default_str();
  app.add_option("--hostname", host, "hostname field")->capture_default_str();
  app.add_option("--summary-json", summary_path, "also write a JSON summary here");
  app.add_flag("--unknown-free", unknown_free, "treat unknown map cells as free space (default: solid)");
  CLI11_PARSE(app, argc, argv);

  try {
    he::MapImageOptions map_options;
    map_options.resolution_m = resolution_m;
    const he::LoadedMap map = he::loadMap(map_path, map_options);
    for (const auto& w : map.warnings) std::cerr << "warning: " << w << "\n";
    he::GroundTruthGrid::Config world_config;
    world_config.unknown_is_solid = !unknown_free;
    auto world = std::make_shared<const he::GroundTruthGrid>(map, world_config);

    const std::vector<he::Point2> waypoints = he::readPointsCsv(waypoints_path);
    if (waypoints.empty()) throw std::runtime_error(waypoints_path + ": no waypoints");
    std::optional<he::Pose2> start;
    try {
      start = parsePose(start_str);
    } catch (const std::exception&) {
      throw std::invalid_argument("--start must be x,y[,theta] (got '" + start_str + "')");
    }
    if (!start) {
      start = he::Pose2{waypoints[0].x_m, waypoints[0].y_m, 0.0};
      if (waypoints.size() > 1) {
        start->theta_rad = std::atan2(waypoints[1].y_m - waypoints[0].y_m, waypoints[1].x_m - waypoints[0].x_m);
      }
    }

    he::Simulation::Config config;
    config.dt_s = dt_s;
    config.scan_rate_hz = scan_rate_hz;
    config.robot.radius_m = radius_m;
    config.robot.limits.max_linear_speed_mps = speed_mps;
    config.robot.limits.max_angular_speed_radps = max_omega_radps;
    config.scanner.num_beams = beams;
    config.scanner.fov_rad = fov_deg * he::kPi / 180.0;
    config.scanner.range_min_m = min_range_m;
    config.scanner.range_max_m = max_range_m;
    config.scanner.range_noise_stddev_m = noise_m;
    config.scanner.dropout_probability = dropout;
    config.scanner.seed = seed;
    he::Simulation sim(world, *start, config);
    for (const auto& w : sim.explorableArea().warnings) std::cerr << "warning: " << w << "\n";

    he::PurePursuit::Config pp_config;
    pp_config.lookahead_m = lookahead_m;
    pp_config.cruise_speed_mps = speed_mps;
    pp_config.max_angular_speed_radps = max_omega_radps;
    he::PurePursuit follower(waypoints, pp_config);
    if (max_time_s <= 0.0) max_time_s = 60.0 + 5.0 * follower.pathLengthM() / speed_mps;

    he::CarmenWriteOptions log_options;
    log_options.fov_rad = config.scanner.fov_rad;
    log_options.no_return_range_m = no_return_m;
    log_options.hostname = host;
    log_options.time_offset_s = t0_s;
    log_options.header_comments = {
        "made by hilbert-sim-log: map " + map_path + ", waypoints " + waypoints_path,
        "FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp; "
        "no return = " + std::to_string(no_return_m) + " m"};
    log_options.validate();
    std::vector<he::LaserScan> scans{sim.scan()};
    double last_progress = 0.0, last_progress_time = 0.0;
    while (!follower.done()) {
      const auto r = sim.step(follower.command(sim.pose()));
      if (r.scan) scans.push_back(*r.scan);
      if (follower.progressM() > last_progress + kStuckProgressM) {
        last_progress = follower.progressM();
        last_progress_time = sim.timeS();
      }
      if (sim.timeS() - last_progress_time > kStuckAfterS) {
        throw std::runtime_error("robot stuck at " + he::formatPose(sim.pose()) + " after " +
                                 std::to_string(follower.progressM()) + " of " +
                                 std::to_string(follower.pathLengthM()) + " m of the path");
      }
      if (sim.timeS() > max_time_s) {
        throw std::runtime_error("path not finished within --max-time " + std::to_string(max_time_s) + " s");
      }
    }
    std::ostringstream log_text;
    he::writeCarmenLog(log_text, scans, log_options);
    const std::string log = log_text.str();
    he::writeFileAtomic(out_path, log);
    nlohmann::json summary = {{"map", map_path},
                              {"waypoints", waypoints_path},
                              {"log", out_path},
                              {"scans", sim.scanCount()},
                              {"time_s", sim.timeS()},
                              {"path_length_m", sim.pathLengthM()},
                              {"collisions", sim.collisionCount()},
                              {"coverage", sim.coverageFraction()},
                              {"explorable_area_m2", sim.explorableArea().explorable_area_m2},
                              {"open_world", sim.explorableArea().open_world},
                              {"log_bytes", log.size()}};
    if (!summary_path.empty()) he::writeFileAtomic(summary_path, summary.dump(2) + "\n");
    std::cout << summary.dump() << "\n";
    if (sim.collisionCount() > 0) std::cerr << "warning: " << sim.collisionCount() << " collision(s) on the way\n";
  } catch (const std::exception& e) {
    std::cerr << "hilbert-sim-log: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
