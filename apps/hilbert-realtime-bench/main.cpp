// hilbert-realtime-bench: per-scan cost, accuracy and memory of the real-time Hilbert map
// (RealTimeHilbertMap) in hull, box and all-hinges modes over a whole CARMEN log (by default the
// Intel Research Lab log of ../shared/data), with OctoMap's insertPointCloud of the same beams
// timed in lockstep as the anchor. The per-scan cost is the whole of integrate(scan): scan ->
// points, hinge selection, BHM update, fused-map refresh. Held-out AUC on the random-point
// protocol. Writes a JSON report; docs/benchmarks.md holds the results and the commands. Exits 0
// with "SKIPPED" when the log is absent.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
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
#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/mapping/baselines.h"
#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"
#include "hilbert_explorer/viz/map_pictures.h"
#include "mapping_options.h"

namespace he = hilbert_explorer;
namespace fs = std::filesystem;

namespace {

// This file lives at <project>/apps/hilbert-realtime-bench/main.cpp; the shared data sits beside the
// project (same convention as the tests' HE_SHARED_DATA_DIR).
std::string defaultLogPath() {
  return (fs::path(__FILE__).parent_path().parent_path().parent_path().parent_path() / "shared" / "data" / "logs" /
          "intel.gfs.log")
      .lexically_normal()
      .string();
}


nlohmann::json timing(const std::vector<double>& ms) {
  return {{"median_ms", he::quantile(ms, 0.5)}, {"p90_ms", he::quantile(ms, 0.9)}, {"count", ms.size()}};
}

std::vector<double> slice(const std::vector<double>& v, std::size_t first, std::size_t count) {
  first = std::min(first, v.size());
  const std::size_t last = std::min(v.size(), first + count);
  return {v.begin() + static_cast<std::ptrdiff_t>(first), v.begin() + static_cast<std::ptrdiff_t>(last)};
}

// One mode's map and its per-scan measurements. All modes are stepped in lockstep, scan by scan,
// so that on a shared machine every scan's measurements of the modes see the same load.
struct ModeRun {
  static he::RealTimeHilbertMap::Config withMode(he::RealTimeHilbertMap::Config cfg, he::HingeSelectionMode m) {
    cfg.selector.mode = m;
    return cfg;
  }
  ModeRun(he::HingeSelectionMode m, const he::RealTimeHilbertMap::Config& cfg)
      : mode(he::toString(m)), rt(withMode(cfg, m)) {}
  std::string mode;
  he::RealTimeHilbertMap rt;
  std::vector<double> total_ms, select_ms, update_ms, repredict_ms, points_ms, cells, area, bias;
  std::size_t cg = 0, cg_capped = 0;
  // Filled by finish():
  nlohmann::json json;
  double auc_bhm = 0.0, auc_fused = 0.0;
  he::FusedMapWindow final_window;

  void integrate(const he::LaserScan& scan) {
    const auto st = rt.integrate(scan);
    total_ms.push_back(st.totalMs());
    select_ms.push_back(st.select_ms);
    update_ms.push_back(st.update_ms);
    repredict_ms.push_back(st.repredict_ms);
    points_ms.push_back(st.points_ms);
    cells.push_back(static_cast<double>(st.repredicted_cells));
    area.push_back(st.region_area_m2);
    bias.push_back(rt.bhm().biasMean());
    cg += static_cast<std::size_t>(st.cg_iterations);
    cg_capped += static_cast<std::size_t>(st.cg_capped);
  }

  void finish(const std::vector<he::LabelledPoint>& test_points, const std::string& images_dir) {
    const std::size_t n = total_ms.size();
    const std::size_t w = std::min<std::size_t>(100, n);
    // Held-out accuracy: the BHM itself, and the fused map as stored (what a planner reads).
    std::vector<double> s_bhm, s_fused;
    std::vector<std::uint8_t> labels;
    for (const auto& p : test_points) {
      labels.push_back(p.occupied ? 1 : 0);
      s_bhm.push_back(rt.bhm().predict(p.x_m, p.y_m).p_occupied);
      s_fused.push_back(rt.map().at(p.x_m, p.y_m).p_occupied);
    }
    auc_bhm = he::rocAuc(s_bhm, labels);
    auc_fused = he::rocAuc(s_fused, labels);

    // Staleness of the fused map: stored p vs a fresh prediction at every predicted cell.
    const he::GridGeometry ext = rt.map().extent();
    final_window = rt.map().window(ext);
    const he::GridPrediction fresh = rt.bhm().predictGrid(ext);
    double max_diff = 0.0, sum_diff = 0.0;
    std::size_t known = 0;
    for (int r = 0; r < ext.size_y; ++r) {
      for (int c = 0; c < ext.size_x; ++c) {
        if (final_window.predicted.at<std::uint8_t>(r, c) == 0) continue;
        const double d = std::abs(final_window.p_occupied.at<float>(r, c) - fresh.p_occupied.at<float>(r, c));
        max_diff = std::max(max_diff, d);
        sum_diff += d;
        ++known;
      }
    }
    if (!images_dir.empty()) {
      const fs::path d = fs::path(images_dir) / mode;
      fs::create_directories(d);
      he::writeFusedMapImages(rt.map(), ext, d.string());
    }
    const auto& bhm = rt.bhm();
    json = {
        {"mode", mode},
        {"scans_integrated", n},
        {"per_scan_total", {{"run", timing(total_ms)},
                            {"first_100", timing(slice(total_ms, 0, w))},
                            {"last_100", timing(slice(total_ms, n - w, w))}}},
        {"per_scan_parts_run", {{"scan_to_points", timing(points_ms)},
                                {"select", timing(select_ms)},
                                {"update", timing(update_ms)},
                                {"repredict", timing(repredict_ms)}}},
        {"per_scan_parts_last_100", {{"scan_to_points", timing(slice(points_ms, n - w, w))},
                                     {"select", timing(slice(select_ms, n - w, w))},
                                     {"update", timing(slice(update_ms, n - w, w))},
                                     {"repredict", timing(slice(repredict_ms, n - w, w))}}},
        {"repredicted_cells", {{"median_run", he::quantile(cells, 0.5)}, {"median_last_100", he::quantile(slice(cells, n - w, w), 0.5)}}},
        {"reprediction_region_m2", {{"median_run", he::quantile(area, 0.5)}, {"p90_run", he::quantile(area, 0.9)}}},
        {"cg_iterations_per_scan", n ? static_cast<double>(cg) / static_cast<double>(n) : 0.0},
        {"cg_runs_at_iteration_cap", cg_capped},
        {"held_out_auc", {{"bhm", auc_bhm}, {"fused_map", auc_fused}}},
        {"fused_vs_fresh_prediction",
         {{"max_abs_p_diff", max_diff}, {"mean_abs_p_diff", known ? sum_diff / static_cast<double>(known) : 0.0},
          {"cells_compared", known}}},
        {"bias_mean", {{"after_scan_1", bias.empty() ? 0.0 : bias.front()},
                       {"after_scan_100", bias.size() >= 100 ? bias[99] : std::nan("")},
                       {"final", bias.empty() ? 0.0 : bias.back()}}},
        {"memory_end",
         {{"hinges_allocated", bhm.numHinges()}, {"hinges_updated", bhm.numUpdatedHinges()},
          {"bhm_bytes", bhm.memoryBytes()}, {"cells_allocated", rt.map().numCells()},
          {"cells_predicted", rt.map().numPredictedCells()}, {"fused_map_bytes", rt.map().memoryBytes()},
          {"total_bytes", rt.memoryBytes()}}},
    };
  }
};

// The hull mode's flatness (last 100 scans over the first 100) and, with the all-hinges mode
// run too, the hull's speed-up over it, the AUC differences and the fused maps' largest and mean
// difference in p.
void addModeComparisons(const ModeRun* hull, const ModeRun* all, nlohmann::json& report) {
  if (hull != nullptr) {
    const std::size_t n = hull->total_ms.size(), w = std::min<std::size_t>(100, n);
    report["hull_flatness_last100_over_first100"] =
        he::quantile(slice(hull->total_ms, n - w, w), 0.5) / he::quantile(slice(hull->total_ms, 0, w), 0.5);
  }
  if (hull != nullptr && all != nullptr) {
    const std::size_t n = hull->total_ms.size(), w = std::min<std::size_t>(100, n);
    report["hull_vs_all"] = {
        {"speedup_median_last_100", he::quantile(slice(all->total_ms, n - w, w), 0.5) / he::quantile(slice(hull->total_ms, n - w, w), 0.5)},
        {"speedup_median_run", he::quantile(all->total_ms, 0.5) / he::quantile(hull->total_ms, 0.5)},
        {"auc_bhm_diff", hull->auc_bhm - all->auc_bhm},
        {"auc_fused_diff", hull->auc_fused - all->auc_fused}};
    // Fused maps side by side (both modes allocate the same blocks, so the extents agree).
    const he::FusedMapWindow& a = hull->final_window;
    const he::FusedMapWindow& b = all->final_window;
    if (a.geometry.size_x == b.geometry.size_x && a.geometry.size_y == b.geometry.size_y &&
        a.geometry.origin_x_m == b.geometry.origin_x_m && a.geometry.origin_y_m == b.geometry.origin_y_m) {
      double max_diff = 0.0, sum_diff = 0.0;
      std::size_t count = 0;
      for (int r = 0; r < a.geometry.size_y; ++r) {
        for (int c = 0; c < a.geometry.size_x; ++c) {
          if (a.predicted.at<std::uint8_t>(r, c) == 0) continue;
          const double d = std::abs(a.p_occupied.at<float>(r, c) - b.p_occupied.at<float>(r, c));
          max_diff = std::max(max_diff, d);
          sum_diff += d;
          ++count;
        }
      }
      report["hull_vs_all"]["fused_p_max_abs_diff"] = max_diff;
      report["hull_vs_all"]["fused_p_mean_abs_diff"] = count ? sum_diff / static_cast<double>(count) : 0.0;
    }
  }
}

int run(int argc, char** argv) {
  CLI::App app{"hilbert-realtime-bench: per-scan cost, accuracy and memory of the real-time Hilbert map"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-realtime-bench");
  app.set_version_flag("--version", std::string("hilbert-realtime-bench ") + he::versionString());
  std::string log_path = defaultLogPath(), out_path, images_dir, modes_arg = "hull,box,all", no_return = "drop";
  std::string free_points = "shifted";
  std::size_t max_scans = 0, holdout_every = 10;
  std::string holdout_points = "random";
  he::HeldOutPoints::Config held_cfg;
  he::RealTimeHilbertMap::Config cfg;
  cfg.training.max_range_m = 40.0;
  double octomap_res = 0.05;
  bool octomap = true;
  app.add_option("--log", log_path, "CARMEN log (default: the shared Intel log)")->capture_default_str();
  app.add_option("--modes", modes_arg, "comma-separated hinge modes to run: hull, box, all")->capture_default_str();
  app.add_option("--max-scans", max_scans, "use only the first N scans of the log (0: all)")->capture_default_str();
  app.add_option("--holdout-every", holdout_every, "hold out every K-th scan for AUC (K >= 2)")->capture_default_str();
  app.add_option("--holdout-points", holdout_points,
                 "free test points of held-out beams: 'random' (uniform on (0, d), seeded) or 'stratified'")
      ->check(CLI::IsMember({"random", "stratified"}))
      ->capture_default_str();
  app.add_option("--holdout-seed", held_cfg.seed, "seed of the random held-out points")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  app.add_option("--map-resolution", cfg.map.resolution_m, "fused-map cell size, m")->capture_default_str();
  he::addMappingOptions(app, cfg.bhm, cfg.training, free_points, no_return);
  app.add_option("--octomap-resolution", octomap_res, "OctoMap run in lockstep as the anchor, cell size m")
      ->capture_default_str();
  app.add_flag("!--no-octomap", octomap, "do not run OctoMap alongside");
  app.add_option("--out", out_path, "write the JSON report here too (atomically)");
  app.add_option("--images", images_dir, "write each mode's final fused-map PNGs into DIR/<mode>/");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (holdout_every < 2) throw std::invalid_argument("--holdout-every must be >= 2");
  if (!(octomap_res > 0.0) || !std::isfinite(octomap_res)) throw std::invalid_argument("--octomap-resolution must be > 0");
  if (!fs::exists(log_path)) {
    std::cout << "hilbert-realtime-bench: SKIPPED: log '" << log_path << "' not found" << std::endl;
    return 0;
  }
  he::applyMappingChoices(free_points, no_return, cfg.bhm, cfg.training);
  cfg.validate();
  std::vector<he::HingeSelectionMode> modes;
  {
    std::stringstream ss(modes_arg);
    std::string m;
    while (std::getline(ss, m, ',')) modes.push_back(he::parseHingeSelectionMode(m));
    if (modes.empty()) throw std::invalid_argument("--modes is empty");
  }

  he::CarmenLog log = he::readCarmenLog(log_path);
  if (log.scans.empty()) throw std::runtime_error("'" + log_path + "' holds no FLASER scans");
  if (max_scans > 0 && max_scans < log.scans.size()) log.scans.resize(max_scans);
  const std::vector<bool> held = he::holdoutEveryK(log.scans.size(), holdout_every);
  // Held-out points (the Hilbert-map protocol): max(1, floor(d/2)) free points per usable beam,
  // whatever the training spacing.
  held_cfg.placement = he::parseHoldoutPlacement(holdout_points);
  const he::HeldOutPoints to_test(held_cfg);
  const he::ScanToTrainingData to_beams(cfg.training);
  std::vector<he::LabelledPoint> test_points;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    if (!held[k]) continue;
    const auto tp = to_test(to_beams.usableBeams(log.scans[k]), k);
    test_points.insert(test_points.end(), tp.begin(), tp.end());
  }

  nlohmann::json report;
  report["version"] = he::versionString();
  report["log"] = log_path;
  report["scans"] = log.scans.size();
  report["held_out"] = {{"every", holdout_every}, {"test_points", test_points.size()}, {"points", holdout_points},
                        {"seed", held_cfg.seed}};
  report["config"] = {{"hinge_spacing_m", cfg.bhm.hinge_spacing_m}, {"gamma", cfg.bhm.gamma},
                      {"kernel_cutoff", cfg.bhm.kernel_cutoff}, {"kernel_radius_m", cfg.bhm.cutoffRadius()}, {"map_resolution_m", cfg.map.resolution_m},
                      {"max_range_m", cfg.training.max_range_m}, {"no_return", no_return},
                      {"free_sample_spacing_m", cfg.training.free_sample_spacing_m}, {"free_points", free_points},
                      {"use_bias", cfg.bhm.use_bias}};
  std::vector<std::unique_ptr<ModeRun>> runs;
  for (const auto m : modes) runs.push_back(std::make_unique<ModeRun>(m, cfg));
  // OctoMap, the anchor of the comparison, inserts the same usable beams as each scan's
  // insertPointCloud, scan by scan in lockstep with the modes (same machine load).
  std::optional<he::OctoMapBaseline> octo;
  if (octomap) octo.emplace(octomap_res);
  std::vector<double> octo_ms;
  {
    he::ProgressBar bar("mapping (" + modes_arg + (octomap ? ",octomap" : "") + ")", log.scans.size());
    for (std::size_t k = 0; k < log.scans.size(); ++k) {
      if (held[k]) continue;
      for (auto& r : runs) r->integrate(log.scans[k]);
      if (octo) {
        const std::vector<he::UsableBeam> beams = to_beams.usableBeams(log.scans[k]);
        const auto t0 = std::chrono::steady_clock::now();
        octo->insert(beams);
        octo_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      bar.update(k + 1);
    }
  }
  for (auto& r : runs) {
    r->finish(test_points, images_dir);
    report["modes"][r->mode] = r->json;
  }
  const auto find = [&](const std::string& name) -> const ModeRun* {
    for (const auto& r : runs) {
      if (r->mode == name) return r.get();
    }
    return nullptr;
  };
  const ModeRun* hull = find("hull");
  const ModeRun* all = find("all");
  if (octo) {
    std::vector<double> scores;
    std::vector<std::uint8_t> labels;
    for (const auto& p : test_points) {
      scores.push_back(octo->probability(p.x_m, p.y_m));
      labels.push_back(p.occupied ? 1 : 0);
    }
    report["octomap"] = {{"resolution_m", octomap_res},
                         {"insert_point_cloud", timing(octo_ms)},
                         {"held_out_auc", he::rocAuc(scores, labels)}};
    for (const auto& r : runs) {
      // The whole per-scan cost of each mode over OctoMap's insertPointCloud of the same beams.
      report["octomap"]["median_ratio_" + r->mode] = he::quantile(r->total_ms, 0.5) / he::quantile(octo_ms, 0.5);
    }
  }
  addModeComparisons(hull, all, report);
  const std::string text = report.dump(2);
  if (!out_path.empty()) he::writeFileAtomic(out_path, text + "\n");
  std::cout << text << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hilbert_explorer::guardedMain("hilbert-realtime-bench", [&] { return run(argc, argv); });
}
