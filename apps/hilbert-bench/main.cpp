// hilbert-bench: planners x maps x seeds of simulated explorations, in parallel over the cores,
// into results.csv (one row per run), a Markdown table per planner and a coverage-versus-distance
// plot. Every run also leaves its summary.json and coverage.csv under OUT/runs/. For sweeps that
// outgrow one machine: --emit-jobs prints one hilbert-explore command per run (for GNU parallel, a
// Slurm array, ...), and --collect DIR builds the same results from the summaries those wrote.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "cli_checks.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/image_file.h"
#include "hilbert_explorer/io/map_list.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mission/config_keys.h"
#include "hilbert_explorer/mission/mission.h"
#include "hilbert_explorer/mission/report.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"
#include "hilbert_explorer/viz/coverage_plot.h"
#include "mission_options.h"

namespace he = hilbert_explorer;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// Map images and YAMLs: the files given, and those inside the folders given (sorted).
std::vector<std::string> mapFiles(const std::vector<std::string>& args) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    if (fs::is_directory(a)) {
      std::vector<std::string> in_dir;
      for (const auto& e : fs::directory_iterator(a)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        if (e.is_regular_file() && (ext == ".png" || ext == ".pgm" || ext == ".yaml" || ext == ".yml")) {
          in_dir.push_back(e.path().string());
        }
      }
      std::sort(in_dir.begin(), in_dir.end());
      out.insert(out.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(a)) {
      out.push_back(a);
    } else {
      throw std::runtime_error("map '" + a + "' does not exist");
    }
  }
  if (out.empty()) throw std::runtime_error("no maps found in --maps");
  return out;
}

std::string runName(const std::string& map_name, const std::string& planner, std::uint64_t seed) {
  return map_name + "__" + planner + "__s" + std::to_string(seed);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read '" + p.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// coverage.csv -> (path_m, coverage) points.
std::vector<std::pair<double, double>> readCoverage(const fs::path& csv) {
  std::vector<std::pair<double, double>> pts;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double t = 0, path = 0, cov = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &t, &path, &cov) == 3) pts.emplace_back(path, cov);
  }
  return pts;
}

// Median over runs of each planner's coverage at every metre (a run holds its last coverage).
std::vector<he::CoverageCurve> medianCurves(const std::map<std::string, std::vector<std::vector<std::pair<double, double>>>>& runs) {
  std::vector<he::CoverageCurve> curves;
  for (const auto& [planner, list] : runs) {
    double longest = 0.0;
    for (const auto& r : list) {
      if (!r.empty()) longest = std::max(longest, r.back().first);
    }
    he::CoverageCurve c{planner, {}};
    for (double d = 0.0; d <= longest + 1e-9; d += 1.0) {
      std::vector<double> at;
      for (const auto& r : list) {
        double cov = 0.0;
        for (const auto& p : r) {
          if (p.first > d) break;
          cov = p.second;
        }
        at.push_back(cov);
      }
      c.points.emplace_back(d, he::quantile(std::move(at), 0.5));
    }
    curves.push_back(std::move(c));
  }
  return curves;
}

// results.csv, table.md and coverage.png from every summary.json under `dir` (next to which a
// coverage.csv may lie).
void collect(const fs::path& dir, const fs::path& out, const std::string& title) {
  if (!fs::is_directory(dir)) throw std::runtime_error("--collect: '" + dir.string() + "' is not a folder");
  std::vector<fs::path> summaries;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().filename() == "summary.json") summaries.push_back(e.path());
  }
  std::sort(summaries.begin(), summaries.end());
  if (summaries.empty()) throw std::runtime_error("--collect: no summary.json under '" + dir.string() + "'");
  std::vector<he::ResultRow> rows;
  std::map<std::string, std::vector<std::vector<std::pair<double, double>>>> curves;
  for (const fs::path& s : summaries) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(slurp(s));
    } catch (const nlohmann::json::exception&) {
      throw std::runtime_error(s.string() + ": not valid JSON");
    }
    rows.push_back(he::resultRowFromSummary(j, s.string()));
    const fs::path cov = s.parent_path() / "coverage.csv";
    if (fs::exists(cov)) curves[rows.back().planner].push_back(readCoverage(cov));
  }
  he::OutputFiles files;
  files.add((out / "results.csv").string(), he::resultsCsv(rows));
  files.add((out / "table.md").string(), "# " + title + "\n" + he::markdownTable(rows));
  if (!curves.empty()) {
    files.add((out / "coverage.png").string(), he::encodeImage(".png", he::coveragePlot(medianCurves(curves), title + ": median coverage")));
  }
  files.commit();
  std::cout << he::markdownTable(rows) << std::endl;
}

int run(int argc, char** argv) {
  CLI::App app{"hilbert-bench: planners x maps x seeds of simulated explorations, in parallel"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-bench");
  app.set_version_flag("--version", std::string("hilbert-bench ") + he::versionString());
  std::vector<std::string> maps;
  std::string planners = "pareto-mcts,nearest-frontier,explore-lite,greedy-info";
  std::string out_dir, collect_dir, title = "hilbert-bench";
  std::size_t seeds = 1, jobs = std::max(1u, std::thread::hardware_concurrency());
  std::uint64_t first_seed = 1;
  double resolution = 0.1;
  he::MissionOptions mission_options;
  bool emit = false;
  std::string map_list, maps_root;
  app.add_option("--maps", maps, "map files (YAML or images) and/or folders of them");
  app.add_option("--map-list", map_list, "a benchmark set: YAML list of maps with resolution and start (io/map_list.h; "
                                         "data/benchmarks/realistic.yaml)");
  app.add_option("--maps-root", maps_root, "folder the --map-list paths are relative to (default: the list's own root)");
  app.add_option("--planners", planners, "comma-separated planner names")->capture_default_str();
  app.add_option("--seeds", seeds, "seeds per map and planner: first-seed, first-seed + 1, ...")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  app.add_option("--first-seed", first_seed, "")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  app.add_option("--out", out_dir, "output folder (results.csv, table.md, coverage.png, runs/)");
  app.add_option("--jobs", jobs, "runs in parallel (default: the number of cores)")->capture_default_str();
  // Every run's settings (apps/common/mission_options.h): a --config file, then the options given.
  mission_options.add(app, he::MissionOptions::kRun | he::MissionOptions::kLaser);
  app.add_option("--resolution", resolution, "metres per pixel of bare images")->capture_default_str();
  app.add_option("--title", title, "title of the table and the plot")->capture_default_str();
  app.add_flag("--emit-jobs", emit, "print one hilbert-explore command per run instead of running them");
  app.add_option("--collect", collect_dir, "build results.csv and the table from the summaries under this folder");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (out_dir.empty()) throw std::invalid_argument("--out is required");
  if (!collect_dir.empty()) {
    collect(collect_dir, out_dir, title);
    return 0;
  }
  if (maps.empty() == map_list.empty()) throw std::invalid_argument("give either --maps (files or folders) or --map-list");
  if (seeds == 0) throw std::invalid_argument("--seeds must be >= 1");
  if (jobs == 0) throw std::invalid_argument("--jobs must be >= 1");
  // Every map with its name, resolution and start: from the list, or the files with the options.
  std::vector<he::MapListEntry> map_entries;
  if (!map_list.empty()) {
    map_entries = he::loadMapList(map_list, maps_root);
  } else {
    for (const std::string& m : mapFiles(maps)) map_entries.push_back({fs::path(m).stem().string(), m, std::nullopt, std::nullopt});
  }
  const std::vector<std::string> planner_names = splitList(planners);
  if (planner_names.empty()) throw std::invalid_argument("--planners is empty");
  const he::MissionConfig base = mission_options.config(app);
  for (const std::string& p : planner_names) he::makePlanner(p, base.planners, base.sim.robot.limits);  // names first
  base.validate();

  const fs::path out(out_dir);
  if (emit) {
    const std::string exe = (fs::path(argv[0]).parent_path() / "hilbert-explore").string();
    for (const he::MapListEntry& m : map_entries) {
      for (const std::string& p : planner_names) {
        for (std::uint64_t s = first_seed; s < first_seed + seeds; ++s) {
          std::cout << exe << " --map " << m.path << " --planner " << p << " --seed " << s << " --out "
                    << (out / "runs" / runName(m.name, p, s)).string() << " --quiet --snapshot-every 0 --resolution "
                    << m.resolution_m.value_or(resolution);
          if (m.start) std::cout << " --start " << m.start->x_m << ',' << m.start->y_m << ',' << m.start->theta_rad;
          std::cout << mission_options.forwardedArguments(app) << "\n";
        }
      }
    }
    return 0;
  }

  struct Job {
    std::size_t map;  ///< index in map_entries
    std::string planner;
    std::uint64_t seed;
  };
  std::vector<Job> work;
  for (std::size_t m = 0; m < map_entries.size(); ++m) {
    for (const std::string& p : planner_names) {
      for (std::uint64_t s = first_seed; s < first_seed + seeds; ++s) work.push_back({m, p, s});
    }
  }
  // Each map is loaded once; runs are single-threaded (OpenCV's own threads off).
  cv::setNumThreads(1);
  std::vector<std::shared_ptr<const he::GroundTruthGrid>> worlds;
  for (const he::MapListEntry& m : map_entries) {
    he::MapImageOptions image_options;
    image_options.resolution_m = m.resolution_m.value_or(resolution);
    worlds.push_back(std::make_shared<const he::GroundTruthGrid>(he::loadMap(m.path, image_options)));
  }

  std::atomic<std::size_t> next{0}, done{0};
  std::mutex mu;
  std::vector<std::string> errors;
  he::ProgressBar bar("runs", work.size());
  const auto worker = [&]() {
    for (std::size_t i = next++; i < work.size(); i = next++) {
      const Job& job = work[i];
      try {
        const he::MapListEntry& m = map_entries[job.map];
        he::MissionConfig c = base;
        c.planner = job.planner;
        c.seed = job.seed;
        if (m.start) c.start = m.start;
        he::Mission mission(worlds[job.map], c);
        const he::MissionResult r = mission.run();
        const he::MissionInfo info{m.name, m.path, base.sim.scanner.range_noise_stddev_m, base.sim.scanner.dropout_probability};
        const fs::path dir = out / "runs" / runName(m.name, job.planner, job.seed);
        he::OutputFiles files;
        files.add((dir / "summary.json").string(), he::missionSummary(r, info, mission.config()).dump(2) + "\n");
        files.add((dir / "coverage.csv").string(), he::coverageCsv(r));
        files.commit();
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(mu);
        errors.push_back(runName(map_entries[job.map].name, job.planner, job.seed) + ": " + e.what());
      }
      const std::lock_guard<std::mutex> lock(mu);
      bar.update(++done);
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < std::min(jobs, work.size()); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  bar.finish();
  if (!errors.empty()) throw std::runtime_error(std::to_string(errors.size()) + " run(s) failed, the first: " + errors.front());
  collect(out / "runs", out, title);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hilbert_explorer::guardedMain("hilbert-bench", [&] { return run(argc, argv); });
}
