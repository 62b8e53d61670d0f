// hilbert-soak: one process explores the same map again and again (a new Mission per round, seed
// + round, the map loaded once) until the simulator has taken a given number of scans, and records
// per planning cycle the explorer's cycle time, the wall time per scan and the process's resident
// memory. A leak or a cost that creeps up over a long run shows as the last 10 % of the scans
// being slower or bigger than the first 10 %; the program prints the two side by side and writes
// them all or none. With --round-scans at a tenth of --scans, the first and the last 10 % are the
// first and the last round, each the same stretch of an exploration from the start: a
// phase-matched comparison (an exploration's map and cycle cost grow within a round, so windows at
// different points of their rounds would differ without any leak). After each round the allocator
// gives its free memory back to the system (malloc_trim), so that the resident size measures what
// the process still holds, not the cache of the largest round so far.
// Exit code 1 on bad input (one line on stderr), 2 if the robot ever collided.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/map_loader.h"
#include "hilbert_explorer/mission/config_keys.h"
#include "hilbert_explorer/mission/mission.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"
#include "mission_options.h"

namespace he = hilbert_explorer;
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// What the allocator has handed out and not got back, MiB (glibc's mallinfo2: in-use chunks of
// the heap plus mmapped ones). Unlike the resident size it does not depend on where in its pages
// the allocator placed the chunks.
double heapMiB() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd) / (1024.0 * 1024.0);
}

// Resident set size of this process in MiB, from /proc/self/statm (pages). 0 where unavailable.
double residentMiB() {
  std::ifstream in("/proc/self/statm");
  long long size = 0, resident = 0;
  if (!(in >> size >> resident)) return 0.0;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}


// One planning cycle of the soak.
struct CycleRow {
  std::size_t round = 0;
  double sim_time_s = 0.0;
  std::size_t scans_total = 0;  // scans the simulator took so far, over all rounds
  std::size_t scans = 0;        // since the previous cycle (or the round's start)
  double cycle_ms = 0.0;        // the explorer's map + view + plan time of the cycle
  double cycle_cpu_ms = 0.0;    // the same in thread CPU time: what the load of other processes leaves out
  double wall_ms = 0.0;         // wall time since the previous cycle: simulation, scans, cycle
  double rss_mib = 0.0;
  double heap_mib = 0.0;  // bytes the allocator has handed out and not got back (mallinfo2)
};

struct RoundRow {
  std::size_t round = 0;
  std::uint64_t seed = 0;
  std::size_t scans = 0, cycles = 0, collisions = 0;
  double coverage = 0.0, sim_time_s = 0.0, wall_s = 0.0;
  double rss_peak_mib = 0.0;   // highest at a cycle of the round
  double rss_after_mib = 0.0;  // once the round's Mission is gone: what the process keeps
  double heap_after_mib = 0.0;
  std::string stop_reason;
};

// Thrown from the cycle callback to end the run early (wall-clock budget): Mission::run has no
// stop request, and a soak that ran out of time should still write what it measured.
struct OutOfTime {};

// The interpolated median (stats.h, as every summary), 0 before the first cycle (valid JSON).
double median(std::vector<double> v) { return he::quantileOr(std::move(v), 0.5, 0.0); }

// Medians over the cycles whose cumulative scan count lies in (lo, hi] of all scans.
nlohmann::json window(const std::vector<CycleRow>& rows, double lo, double hi) {
  std::vector<double> cycle_ms, cycle_cpu_ms, wall_ms_per_scan, rss, heap;
  double rss_max = 0.0, heap_max = 0.0;
  std::size_t scans = 0;
  for (const CycleRow& r : rows) {
    const double s = static_cast<double>(r.scans_total);
    if (s <= lo || s > hi) continue;
    cycle_ms.push_back(r.cycle_ms);
    cycle_cpu_ms.push_back(r.cycle_cpu_ms);
    if (r.scans > 0) wall_ms_per_scan.push_back(r.wall_ms / static_cast<double>(r.scans));
    rss.push_back(r.rss_mib);
    heap.push_back(r.heap_mib);
    heap_max = std::max(heap_max, r.heap_mib);
    rss_max = std::max(rss_max, r.rss_mib);
    scans += r.scans;
  }
  return {{"cycles", cycle_ms.size()},
          {"scans", scans},
          {"cycle_ms_median", median(cycle_ms)},
          {"cycle_cpu_ms_median", median(cycle_cpu_ms)},
          {"wall_ms_per_scan_median", median(wall_ms_per_scan)},
          {"rss_mib_median", median(rss)},
          {"rss_mib_max", rss_max},
          {"heap_mib_median", median(heap)},
          {"heap_mib_max", heap_max}};
}

// One round: a mission on `world` with `c`, its cycles appended to `cycles` (their scan totals
// counting from `scans_before`); ended early, with `out_of_time` set, when `past_budget()` says the
// wall-clock budget ran out.
RoundRow runRound(const std::shared_ptr<const he::GroundTruthGrid>& world, const he::MissionConfig& c, std::size_t index,
                  std::size_t scans_before, const std::function<bool()>& past_budget, std::vector<CycleRow>& cycles,
                  bool& out_of_time) {
  RoundRow round;
  round.round = index;
  round.seed = c.seed;
  const auto round0 = Clock::now();
  {
    he::Mission mission(world, c);
    auto last = Clock::now();
    std::size_t last_scans = 0;
    const auto on_cycle = [&](const he::Mission& m) {
      const auto now = Clock::now();
      CycleRow row;
      row.round = round.round;
      row.sim_time_s = m.sim().timeS();
      row.scans = m.sim().scanCount() - last_scans;
      row.scans_total = scans_before + m.sim().scanCount();
      row.cycle_ms = m.explorer().cycles().back().totalMs();
      row.cycle_cpu_ms = m.explorer().cycles().back().cpu_ms;
      row.wall_ms = std::chrono::duration<double, std::milli>(now - last).count();
      row.rss_mib = residentMiB();
      row.heap_mib = heapMiB();
      round.rss_peak_mib = std::max(round.rss_peak_mib, row.rss_mib);
      cycles.push_back(row);
      last = now;
      last_scans = m.sim().scanCount();
      round.scans = m.sim().scanCount();
      round.collisions = m.sim().collisionCount();
      round.coverage = m.sim().coverageFraction();
      round.sim_time_s = m.sim().timeS();
      ++round.cycles;
      if (past_budget()) throw OutOfTime{};
    };
    try {
      const he::MissionResult r = mission.run(on_cycle);
      round.scans = r.scans;
      round.collisions = r.collisions;
      round.coverage = r.final_coverage;
      round.sim_time_s = r.time_s;
      round.stop_reason = r.stop_reason;
    } catch (const OutOfTime&) {
      round.stop_reason = "max_wall";
      out_of_time = true;
    }
  }
  round.wall_s = std::chrono::duration<double>(Clock::now() - round0).count();
  malloc_trim(0);
  round.rss_after_mib = residentMiB();
  round.heap_after_mib = heapMiB();
  return round;
}

// soak.json (the run's keys in `j`, to which this adds the counts, the first and last 10 % and
// the rounds), soak_rounds.csv and soak_cycles.csv, all or none.
void writeReport(const std::string& out_dir, const std::vector<RoundRow>& rounds, const std::vector<CycleRow>& cycles,
                 std::size_t scans_total, nlohmann::json& j) {
  const double total = static_cast<double>(scans_total);
  // The soak's own per-cycle records, which the resident size includes (they grow with the run).
  j["records_mib"] = static_cast<double>(cycles.size() * sizeof(CycleRow)) / (1024.0 * 1024.0);
  j["scans"] = scans_total;
  j["rounds"] = rounds.size();
  j["cycles"] = cycles.size();
  j["first_10pct"] = window(cycles, 0.0, 0.1 * total);
  j["last_10pct"] = window(cycles, 0.9 * total, total);
  nlohmann::json per_round = nlohmann::json::array();
  std::ostringstream rounds_csv, cycles_csv;
  rounds_csv << "round,seed,scans,cycles,coverage,sim_time_s,wall_s,collisions,rss_peak_mib,rss_after_mib,heap_after_mib,stop_reason\n";
  for (const RoundRow& r : rounds) {
    per_round.push_back({{"round", r.round}, {"seed", r.seed}, {"scans", r.scans}, {"coverage", r.coverage},
                         {"collisions", r.collisions}, {"rss_peak_mib", r.rss_peak_mib}, {"rss_after_mib", r.rss_after_mib}, {"heap_after_mib", r.heap_after_mib},
                         {"wall_s", r.wall_s}, {"stop_reason", r.stop_reason}});
    rounds_csv << r.round << ',' << r.seed << ',' << r.scans << ',' << r.cycles << ',' << r.coverage << ',' << r.sim_time_s << ','
               << r.wall_s << ',' << r.collisions << ',' << r.rss_peak_mib << ',' << r.rss_after_mib << ',' << r.heap_after_mib << ',' << r.stop_reason << '\n';
  }
  j["per_round"] = per_round;
  cycles_csv << "round,sim_time_s,scans_total,scans,cycle_ms,cycle_cpu_ms,wall_ms,rss_mib,heap_mib\n";
  for (const CycleRow& r : cycles) {
    cycles_csv << r.round << ',' << r.sim_time_s << ',' << r.scans_total << ',' << r.scans << ',' << r.cycle_ms << ',' << r.cycle_cpu_ms << ',' << r.wall_ms
               << ',' << r.rss_mib << ',' << r.heap_mib << '\n';
  }
  he::OutputFiles outputs;
  const fs::path out(out_dir);
  outputs.add((out / "soak_cycles.csv").string(), cycles_csv.str());
  outputs.add((out / "soak_rounds.csv").string(), rounds_csv.str());
  outputs.add((out / "soak.json").string(), j.dump(2) + "\n");
  outputs.commit();
}

int run(int argc, char** argv) {
  CLI::App app{"hilbert-soak: re-explore one map in one process until N scans; cycle time and memory, first vs last 10 %"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-soak");
  app.set_version_flag("--version", std::string("hilbert-soak ") + he::versionString());
  std::string map_path, out_dir;
  he::MissionOptions mission_options;
  std::size_t scans_wanted = 100000, round_scans = 0;
  double max_wall_s = 0.0, resolution = 0.1;
  bool quiet = false, same_seed = false;
  app.add_option("--map", map_path, "map: a map_server YAML or an image");
  app.add_option("--out", out_dir, "output folder (soak.json, soak_cycles.csv, soak_rounds.csv)");
  app.add_option("--scans", scans_wanted, "stop once the simulator has taken this many scans, over all rounds")->capture_default_str();
  app.add_option("--round-scans", round_scans, "a round ends after this many scans (0: when its exploration ends)")
      ->capture_default_str();
  app.add_flag("--same-seed", same_seed, "every round the same mission (seed, not seed + round): rounds to compare like with like");
  app.add_option("--max-wall", max_wall_s, "also stop after this much wall time, s (0: no limit); what was measured is written")
      ->capture_default_str();
  // The mission's settings (apps/common/mission_options.h) for every round; the soak sets each
  // round's step limit itself.
  mission_options.add(app, he::MissionOptions::kRun | he::MissionOptions::kMission | he::MissionOptions::kLaser | he::MissionOptions::kFaults);
  app.get_option("--seed")->description("seed of round 0; round k uses seed + k");
  app.get_option("--max-time")->description("simulated time limit of one round, s");
  app.get_option("--coverage-target")->description("a round stops at this ground-truth coverage");
  app.add_option("--resolution", resolution, "metres per pixel of a bare image")->capture_default_str();
  app.add_flag("--quiet", quiet, "no line per round on stderr");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const he::MissionConfig cfg = mission_options.config(app);
  if (map_path.empty()) throw std::invalid_argument("--map is required (a map_server YAML or an image)");
  if (out_dir.empty()) throw std::invalid_argument("--out is required");
  if (scans_wanted == 0) throw std::invalid_argument("--scans must be >= 1");
  if (!(max_wall_s >= 0.0) || !std::isfinite(max_wall_s)) throw std::invalid_argument("--max-wall must be >= 0");
  if (!(resolution > 0.0) || !std::isfinite(resolution)) throw std::invalid_argument("--resolution must be > 0");
  cfg.validate();
  if (!fs::exists(map_path)) throw std::runtime_error("map '" + map_path + "' does not exist");
  he::MapImageOptions image_options;
  image_options.resolution_m = resolution;
  const auto world = std::make_shared<const he::GroundTruthGrid>(he::loadMap(map_path, image_options));

  // Simulator steps per scan: a round's step limit ends it at the scans still wanted.
  const double steps_per_scan = 1.0 / (cfg.sim.scan_rate_hz * cfg.sim.dt_s);
  const auto wall0 = Clock::now();
  const auto wallS = [&] { return std::chrono::duration<double>(Clock::now() - wall0).count(); };
  const std::function<bool()> past_budget = [&] { return max_wall_s > 0.0 && wallS() > max_wall_s; };
  const double rss_start = residentMiB();
  std::vector<CycleRow> cycles;
  // At most a cycle per simulator step: reserved so that growing it never copies (its pages are
  // touched as rows are written: records_mib in soak.json is that share of the resident size).
  cycles.reserve(static_cast<std::size_t>(std::ceil(static_cast<double>(scans_wanted) * steps_per_scan)) + 1);
  std::vector<RoundRow> rounds;
  std::size_t scans_total = 0, collisions = 0;
  bool out_of_time = false;
  while (scans_total < scans_wanted && !out_of_time) {
    he::MissionConfig c = cfg;
    c.seed = same_seed ? cfg.seed : cfg.seed + rounds.size();
    const std::size_t left = scans_wanted - scans_total;
    const std::size_t this_round = round_scans > 0 ? std::min(left, round_scans) : left;
    // The step at which the simulator takes the round's last scan (scans at steps 0, k, 2k, ...).
    c.max_steps = static_cast<std::size_t>(std::ceil(static_cast<double>(this_round - 1) * steps_per_scan)) + 1;
    RoundRow round = runRound(world, c, rounds.size(), scans_total, past_budget, cycles, out_of_time);
    scans_total += round.scans;
    collisions += round.collisions;
    if (!quiet) {
      std::fprintf(stderr, "round %zu: %zu scans (total %zu / %zu), coverage %.1f %%, %s, %zu collisions, %.0f s, RSS peak %.1f MiB, after %.1f MiB (heap %.1f MiB)\n",
                   round.round, round.scans, scans_total, scans_wanted, 100.0 * round.coverage, round.stop_reason.c_str(),
                   round.collisions, round.wall_s, round.rss_peak_mib, round.rss_after_mib, round.heap_after_mib);
    }
    rounds.push_back(round);
    if (round.scans == 0) throw std::runtime_error("a round took no scans: the soak cannot make progress");
  }

  nlohmann::json j;
  j["map"] = fs::path(map_path).stem().string();
  j["planner"] = cfg.planner;
  j["seed"] = cfg.seed;
  j["scans_wanted"] = scans_wanted;
  j["round_scans"] = round_scans;
  j["same_seed"] = same_seed;
  j["stopped_by"] = out_of_time ? "max_wall" : "scans";
  j["collisions"] = collisions;
  j["wall_s"] = wallS();
  j["rss_mib_start"] = rss_start;
  writeReport(out_dir, rounds, cycles, scans_total, j);

  const nlohmann::json& a = j["first_10pct"];
  const nlohmann::json& b = j["last_10pct"];
  std::printf("%zu scans in %zu rounds, %zu cycles, %.0f s wall, %zu collisions%s\n", scans_total, rounds.size(), cycles.size(),
              wallS(), collisions, out_of_time ? " (stopped by --max-wall)" : "");
  std::printf("%-26s %14s %14s\n", "", "first 10 %", "last 10 %");
  for (const char* k : {"cycles", "scans"}) {
    std::printf("%-26s %14zu %14zu\n", k, a[k].get<std::size_t>(), b[k].get<std::size_t>());
  }
  for (const char* k : {"cycle_ms_median", "cycle_cpu_ms_median", "wall_ms_per_scan_median", "rss_mib_median", "rss_mib_max", "heap_mib_median", "heap_mib_max"}) {
    std::printf("%-26s %14.2f %14.2f\n", k, a[k].get<double>(), b[k].get<double>());
  }
  return collisions > 0 ? 2 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hilbert_explorer::guardedMain("hilbert-soak", [&] { return run(argc, argv); });
}
