// hilbert-explore: a whole simulated exploration on a map image. A unicycle robot with a 2D laser
// explores the map with the chosen planner on the real-time Bayesian Hilbert map; the program
// writes a summary, the coverage curve, the trajectory, the planning cycles, pictures (a final
// four-panel figure, snapshots, optionally an animated PNG) and the final map as an OctoMap .bt,
// all or none. Errors are one line on stderr with exit code 1.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/io/animated_png.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/image_file.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mapping/occupancy_octree.h"
#include "hilbert_explorer/mission/config_keys.h"
#include "hilbert_explorer/mission/mission.h"
#include "hilbert_explorer/mission/report.h"
#include "hilbert_explorer/version.h"
#include "hilbert_explorer/viz/exploration_figure.h"
#include "hilbert_explorer/viz/map_pictures.h"
#include "mission_options.h"

namespace he = hilbert_explorer;
namespace fs = std::filesystem;

namespace {

// The output folder must be creatable and writable before a long run starts (nothing is created
// yet: outputs are written all or none at the end).
void requireWritableDir(const std::string& dir) {
  fs::path p = fs::absolute(dir);
  while (!p.empty() && !fs::exists(p)) p = p.parent_path();
  if (p.empty() || !fs::is_directory(p) || access(p.c_str(), W_OK) != 0) {
    throw std::runtime_error("cannot write to output folder '" + dir + "'");
  }
}

// The scene of the current state of a mission, over the world's extent.
he::ExplorationScene sceneOf(const he::Mission& m, const he::GridGeometry& window, const std::string& title) {
  he::ExplorationScene s;
  s.map = &m.explorer().map().map();
  s.window = window;
  s.frontier_memory = m.explorer().frontierMemory().window(window);
  for (const auto& t : m.trajectory()) s.driven.push_back(t.pose.position());
  s.driven.push_back(m.sim().pose().position());
  s.robot = m.sim().pose();
  s.robot_radius_m = m.config().sim.robot.radius_m;
  s.plan = m.explorer().currentPlan();
  s.frontiers = m.explorer().lastFrontiers();
  s.view = m.explorer().lastView();
  s.title = title;
  return s;
}

std::string stem(const std::string& path) { return fs::path(path).stem().string(); }

int run(int argc, char** argv) {
  CLI::App app{"hilbert-explore: explore a map with a simulated robot on the real-time Bayesian Hilbert map"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-explore");
  app.set_version_flag("--version", std::string("hilbert-explore ") + he::versionString());
  std::string map_path, out_dir;
  he::MissionOptions mission_options;
  double resolution = 0.1;
  std::size_t snapshot_every = 25, video_every = 2;
  bool video = false, print_config = false, quiet = false;
  double wall_height = 2.0;
  app.add_option("--map", map_path, "map: a map_server YAML, or an image (dungeon maps included)");
  app.add_option("--out", out_dir, "output folder");
  // The mission's settings (apps/common/mission_options.h): a --config file first, then every
  // option given on the command line over it.
  mission_options.add(app, he::MissionOptions::kAll);
  app.add_option("--resolution", resolution, "metres per pixel of a bare image (a YAML gives its own)")->capture_default_str();
  app.add_flag("--print-config", print_config, "print every setting with its value and exit");
  app.add_option("--snapshot-every", snapshot_every, "a snapshot picture every this many planning cycles (0: none)")
      ->capture_default_str();
  app.add_flag("--video", video, "also write the run as an animated PNG (run.apng)");
  app.add_option("--video-every", video_every, "a video frame every this many planning cycles")->capture_default_str();
  app.add_option("--wall-height", wall_height, "extrusion of the OctoMap map.bt, m")->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const he::MissionConfig cfg = mission_options.config(app);
  if (print_config) {
    std::cout << he::missionConfigYaml(cfg);
    return 0;
  }
  if (map_path.empty()) throw std::invalid_argument("--map is required (a map_server YAML or an image)");
  if (out_dir.empty()) throw std::invalid_argument("--out is required");
  he::makePlanner(cfg.planner, cfg.planners, cfg.sim.robot.limits);  // an unknown name fails before anything runs
  cfg.validate();
  if (!(resolution > 0.0) || !std::isfinite(resolution)) throw std::invalid_argument("--resolution must be > 0");
  if (video_every == 0) throw std::invalid_argument("--video-every must be >= 1");
  he::OctreeExportConfig octree_cfg;
  octree_cfg.wall_height_m = wall_height;
  octree_cfg.validate();
  requireWritableDir(out_dir);
  if (!fs::exists(map_path)) throw std::runtime_error("map '" + map_path + "' does not exist");

  he::MapImageOptions image_options;
  image_options.resolution_m = resolution;
  const he::LoadedMap loaded = he::loadMap(map_path, image_options);
  auto world = std::make_shared<const he::GroundTruthGrid>(loaded);
  he::Mission mission(world, cfg);
  if (mission.sim().explorableArea().explorable_cells == 0) {
    throw std::runtime_error("map '" + map_path + "' has no explorable free space around the start");
  }
  {
    // Where the robot starts, and by which rule (sim/ground_truth_grid.h, resolveStartPose).
    const char* rule = cfg.start ? "as requested" : world->mapStart() ? "the map's own start" : "the default start: the building's main region";
    if (!quiet) {
      std::cout << "hilbert-explore: start " << he::formatPose(mission.sim().pose()) << " (" << rule << "), "
                << static_cast<long>(std::lround(mission.sim().explorableArea().explorable_area_m2)) << " m^2 explorable from there"
                << std::endl;
    }
  }
  const he::GridGeometry& wg = world->geometry();
  const he::GridGeometry window =
      mission.explorer().map().map().cellWindow(wg.origin_x_m, wg.origin_y_m, wg.origin_x_m + wg.widthM(), wg.origin_y_m + wg.heightM());
  const std::string name = stem(map_path);

  he::OutputFiles outputs;
  const fs::path out(out_dir);
  std::size_t snapshots = 0;
  he::AnimatedPngWriter apng(150);
  he::ProgressBar bar("exploring", 1000);
  std::size_t cycle = 0;
  const auto on_cycle = [&](const he::Mission& m) {
    ++cycle;
    char text[160];
    const auto& cs = m.explorer().cycles().back();
    std::snprintf(text, sizeof text, "coverage %.1f %%, %.1f m, t %.0f s, cycle %.1f ms", 100.0 * m.sim().coverageFraction(),
                  m.sim().pathLengthM(), m.sim().timeS(), cs.totalMs());
    if (!quiet) bar.update(static_cast<std::size_t>(1000.0 * m.sim().coverageFraction()), text);
    const bool snap = snapshot_every > 0 && cycle % snapshot_every == 0;
    const bool frame = video && cycle % video_every == 0;
    if (!snap && !frame) return;
    char title[160];
    std::snprintf(title, sizeof title, "%s on %s: t = %.0f s, %.1f m, coverage %.1f %%", cfg.planner.c_str(), name.c_str(),
                  m.sim().timeS(), m.sim().pathLengthM(), 100.0 * m.sim().coverageFraction());
    const he::ExplorationScene scene = sceneOf(m, window, title);
    if (snap) {
      char file[64];
      std::snprintf(file, sizeof file, "snapshots/cycle_%05zu.png", cycle);
      outputs.add((out / file).string(), he::encodeImage(".png", he::renderExplorationFigure(scene, 480)));
      ++snapshots;
    }
    if (frame) apng.addFrame(he::renderExplorationFrame(scene, 240));  // two small panels: the file stays small
  };
  const he::MissionResult result = mission.run(on_cycle);
  bar.finish();

  he::MissionInfo info{name, map_path, cfg.sim.scanner.range_noise_stddev_m, cfg.sim.scanner.dropout_probability};
  nlohmann::json summary = he::missionSummary(result, info, mission.config());
  char title[200];
  std::snprintf(title, sizeof title, "%s on %s: %s after %.0f s, %.1f m, coverage %.1f %%, %zu collisions", cfg.planner.c_str(),
                name.c_str(), result.stop_reason.c_str(), result.time_s, result.path_m, 100.0 * result.final_coverage,
                result.collisions);
  outputs.add((out / "final.png").string(), he::encodeImage(".png", he::renderExplorationFigure(sceneOf(mission, window, title))));
  const he::FusedMapWindow w = mission.explorer().map().map().window(window);
  outputs.add((out / "occupancy.png").string(), he::encodeImage(".png", he::renderOccupancy(w.p_occupied)));
  outputs.add((out / "entropy.png").string(), he::encodeImage(".png", he::renderEntropy(w.entropy)));
  outputs.add((out / "frontier_dynamics.png").string(),
              he::encodeImage(".png", he::renderFrontierDynamics(mission.explorer().frontierMemory().window(window))));
  if (video && apng.frames() > 0) outputs.add((out / "run.apng").string(), apng.bytes());
  const he::OccupancyOctree octree = he::OccupancyOctree::fromFusedMap(mission.explorer().map().map(), window, octree_cfg);
  outputs.add((out / "map.bt").string(), octree.binaryBytes());
  summary["outputs"] = {{"snapshots", snapshots}, {"video", video && apng.frames() > 0}, {"octomap_leaves", octree.numLeafNodes()}};
  outputs.add((out / "coverage.csv").string(), he::coverageCsv(result));
  outputs.add((out / "trajectory.csv").string(), he::trajectoryCsv(result));
  outputs.add((out / "cycles.csv").string(), he::cyclesCsv(result));
  outputs.add((out / "config.yaml").string(), he::missionConfigYaml(mission.config()));
  outputs.add((out / "summary.json").string(), summary.dump(2) + "\n");
  outputs.commit();
  std::cout << summary.dump(2) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hilbert_explorer::guardedMain("hilbert-explore", [&] { return run(argc, argv); });
}
