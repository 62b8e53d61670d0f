// hilbert-map: map a CARMEN laser log with the sparse Bayesian Hilbert Map, measure held-out
// accuracy (and, with --baselines, that of a log-odds grid and OctoMap on the same split), write
// pictures, a summary and optionally the saved map and point queries. Mapping runs through the
// real-time map (RealTimeHilbertMap: --hinges hull|box|all, fused map of --map-resolution).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/image_file.h"
#include "hilbert_explorer/io/points_csv.h"
#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/held_out_run.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"
#include "hilbert_explorer/viz/map_pictures.h"
#include "mapping_options.h"

namespace he = hilbert_explorer;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}


nlohmann::json timingJson(const std::vector<double>& ms) {
  return {{"median_ms", he::quantile(ms, 0.5)}, {"p90_ms", he::quantile(ms, 0.9)}, {"count", ms.size()}};
}

struct Bounds {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  void add(double x, double y) {
    min_x = std::min(min_x, x);
    min_y = std::min(min_y, y);
    max_x = std::max(max_x, x);
    max_y = std::max(max_y, y);
  }
  bool valid() const { return max_x >= min_x; }
};

// A grid over the bounds plus a margin; `what` names the option in the error for a grid too large.
he::GridGeometry gridFor(const Bounds& b, double resolution_m, double margin_m, const char* what) {
  try {
    return he::gridCovering({b.min_x, b.min_y}, {b.max_x, b.max_y}, resolution_m, margin_m);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(what) + ": " + e.what());
  }
}
// The summary keys of a mapped log (scans, training, timings, the real-time map `rt` the run made,
// held-out accuracy);
// the held-out points go to `dump_test_path` if set.
nlohmann::json logSummary(const he::HeldOutRunResult& r, const he::RealTimeHilbertMap& rt, const he::HeldOutRunConfig& cfg,
                          const std::string& hinges_mode, const std::string& holdout_points, const std::string& dump_test_path,
                          he::OutputFiles& outputs) {
  nlohmann::json s;
  const std::size_t n = r.scans, mapped = r.scans_mapped;
  s["scans"] = n;
  s["scans_mapped"] = mapped;
  s["scans_held_out"] = n - mapped;
  s["training_points"] = r.training_points;
  s["beams_dropped"] = r.beams_dropped;
  s["cg_iterations_per_scan"] = mapped ? static_cast<double>(r.cg_iterations) / mapped : 0.0;
  s["cg_runs_at_iteration_cap"] = r.cg_capped;
  s["time_per_scan"] = {{"bhm_update", timingJson(r.update_ms)}, {"scan_to_points", timingJson(r.points_ms)}};
  // The real-time map's whole cost per scan: scan -> points + selection + BHM update +
  // re-prediction into the fused map (what RealTimeHilbertMap::integrate(scan) costs).
  s["time_per_scan"]["realtime_map"] = {{"total", timingJson(r.total_ms)},
                                              {"scan_to_points", timingJson(r.points_ms)},
                                              {"hinge_selection", timingJson(r.select_ms)},
                                              {"bhm_update", timingJson(r.update_ms)},
                                              {"repredict", timingJson(r.repredict_ms)}};
  s["realtime_map"] = {{"hinges", hinges_mode},
                             {"hull_margin_m", rt.selector().marginM()},
                             {"map_resolution_m", rt.map().config().resolution_m},
                             {"fused_cells", rt.map().numCells()},
                             {"fused_cells_predicted", rt.map().numPredictedCells()},
                             {"fused_blocks", rt.map().numBlocks()},
                             {"fused_memory_bytes", rt.map().memoryBytes()}};
  if (cfg.baselines) {
    s["time_per_scan"]["log_odds_grid"] = timingJson(r.log_odds_ms);
    s["time_per_scan"]["octomap_insert"] = timingJson(r.octomap_ms);
  }
  if (!r.test_points.empty()) {
    nlohmann::json acc = {{"test_points", r.test_points.size()},
                          {"split", cfg.holdout_every ? "every " + std::to_string(cfg.holdout_every) + "th scan"
                                                  : std::to_string(cfg.holdout_fraction) + " in blocks of " +
                                                        std::to_string(cfg.holdout_block_length)},
                          {"points", holdout_points},
                          {"seed", cfg.points.seed},
                          {"auc_bhm", r.auc_bhm},
                          {"auc_fused_map", r.auc_fused}};
    if (!dump_test_path.empty()) {
      std::ostringstream os;
      os.precision(9);
      os << "x,y,label,p_bhm,variance_bhm,p_fused,end_distance_m\n";
      for (std::size_t i = 0; i < r.test_points.size(); ++i) {
        os << r.test_points[i].x_m << ',' << r.test_points[i].y_m << ',' << int(r.labels[i]) << ',' << r.p_bhm[i] << ','
           << r.variance_bhm[i] << ',' << r.p_fused[i] << ',' << r.test_end_distance_m.at(i) << '\n';
      }
      outputs.add(dump_test_path, os.str());
    }
    if (cfg.baselines) {
      acc["auc_log_odds_grid"] = *r.auc_log_odds;
      acc["auc_octomap"] = *r.auc_octomap;
    }
    s["held_out"] = acc;
  }
  return s;
}

// occupancy, variance, entropy (and, from the real-time map, frontier dynamics) pictures on `gs`.
void addPictures(const he::SparseBhm& map, const he::RealTimeHilbertMap* rt, const he::GridGeometry& gs, const std::string& out_dir,
                 he::OutputFiles& outputs, nlohmann::json& summary) {
  auto t0 = Clock::now();
  const he::GridPrediction pred = map.predictGrid(gs);
  const double predict_ms = msSince(t0);
  summary["prediction"] = {{"cells", gs.numCells()}, {"ms", predict_ms},
                           {"points_per_second", 1e3 * static_cast<double>(gs.numCells()) / std::max(predict_ms, 1e-9)}};
  const auto image = [&](const char* name, const cv::Mat& picture) {
    outputs.add((fs::path(out_dir) / name).string(), he::encodeImage(".png", picture));
  };
  image("occupancy.png", he::renderOccupancy(pred.p_occupied));
  image("variance.png", he::renderVariance(pred.variance));
  // Entropy of the same prediction; frontier dynamics |P_t - P_t-1| of the last mapped scan, from
  // the fused real-time map (a loaded map has no last step).
  cv::Mat entropy(pred.p_occupied.size(), CV_32F);
  for (int r = 0; r < entropy.rows; ++r) {
    for (int c = 0; c < entropy.cols; ++c) {
      entropy.at<float>(r, c) = static_cast<float>(he::binaryEntropy(pred.p_occupied.at<float>(r, c)));
    }
  }
  image("entropy.png", he::renderEntropy(entropy));
  if (rt) image("frontier_dynamics.png", he::renderFrontierDynamics(rt->map().window(gs).frontier_dynamics));
  summary["images"] = rt ? nlohmann::json::array({"occupancy.png", "variance.png", "entropy.png", "frontier_dynamics.png"})
                         : nlohmann::json::array({"occupancy.png", "variance.png", "entropy.png"});
}

// The settings the map was made with (a loaded map: its own BHM settings).
nlohmann::json configSummary(const he::SparseBhm& map, const he::ScanToTrainingData::Config& tdc, const std::string& free_points,
                             const std::string& no_return) {
  return {{"hinge_spacing_m", map.config().hinge_spacing_m}, {"gamma", map.config().gamma},
                       {"kernel_cutoff", map.config().kernel_cutoff},
                       {"prior_variance", map.config().prior_variance},
                       {"em_iterations", map.config().em_iterations}, {"max_range_m", tdc.max_range_m},
                       {"free_sample_spacing_m", tdc.free_sample_spacing_m}, {"free_points", free_points},
                       {"near_hit_free_points", tdc.near_hit_free_points},
                       {"near_hit_free_min_m", tdc.near_hit_free_min_m},
                       {"near_hit_free_max_m", tdc.near_hit_free_max_m},
                       {"no_return", no_return}, {"use_bias", map.config().use_bias}};
}

// The map's prediction at each query point, as CSV.
void addQueries(const he::SparseBhm& map, const std::vector<he::Point2>& query_points, const std::string& query_out,
                he::OutputFiles& outputs) {
  std::ostringstream os;
  os.precision(17);
  os << "x,y,p_occupied,variance\n";
  for (const auto& p : query_points) {
    const auto r = map.predict(p.x_m, p.y_m);
    os << p.x_m << ',' << p.y_m << ',' << r.p_occupied << ',' << r.variance << '\n';
  }
  outputs.add(query_out, os.str());
}

int run(int argc, char** argv) {
  CLI::App app{"hilbert-map: map a CARMEN laser log with a sparse Bayesian Hilbert Map"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-map");
  app.set_version_flag("--version", std::string("hilbert-map ") + he::versionString());
  std::string carmen, out_dir, save_path, load_path, query_path, query_out;
  std::size_t holdout_every = 0, holdout_block_len = 40;
  double holdout_fraction = 0.0, image_res = 0.05, baseline_res = 0.05;
  bool baselines = false, skip_malformed = false;
  std::string no_return = "free", free_points = "shifted";
  std::string hinges_mode = "hull";
  std::string dump_test_path;
  std::string holdout_points = "random";
  he::HeldOutPoints::Config held_cfg;
  double map_res = 0.1;
  he::SparseBhm::Config bhm;
  he::ScanToTrainingData::Config tdc;
  app.add_option("--carmen", carmen, "CARMEN log to map (FLASER lines)")->check(CLI::ExistingFile);
  app.add_option("--load", load_path, "load a saved map instead of mapping a log")->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder for PNGs and summary.json")->required();
  app.add_option("--save", save_path, "save the map to this file (binary, versioned)");
  app.add_option("--query", query_path, "CSV of x,y points to predict at (header allowed)")->check(CLI::ExistingFile);
  app.add_option("--query-out", query_out, "where to write x,y,p_occupied,variance (default OUT/query.csv)");
  app.add_option("--holdout-every", holdout_every, "hold out every K-th scan (K >= 2) and report held-out AUC");
  app.add_option("--holdout-blocks", holdout_fraction, "hold out this fraction of scans in blocks (Ott: 0.1)");
  app.add_option("--holdout-block-length", holdout_block_len, "block length for --holdout-blocks")->capture_default_str();
  app.add_option("--holdout-points", holdout_points,
                 "free test points of held-out beams, max(1, floor(d/2)) per beam: 'random' (uniform on (0, d), "
                 "seeded: the Hilbert-map protocol) or 'stratified' (strata centres)")
      ->check(CLI::IsMember({"random", "stratified"}))
      ->capture_default_str();
  app.add_option("--holdout-seed", held_cfg.seed, "seed of the random held-out points")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  app.add_flag("--baselines", baselines, "also map with a log-odds grid and OctoMap and report their AUC/time");
  app.add_option("--baseline-resolution", baseline_res, "cell size of the baselines, m")->capture_default_str();
  app.add_option("--image-resolution", image_res, "cell size of the PNGs, m")->capture_default_str();
  app.add_flag("--skip-malformed", skip_malformed, "skip and count malformed log lines instead of failing");
  he::addMappingOptions(app, bhm, tdc, free_points, no_return);
  app.add_option("--dump-test-points", dump_test_path,
                 "write the held-out points as CSV: x,y,label,p_bhm,variance_bhm,p_fused,distance to the beam's end (m)");
  app.add_option("--hinges", hinges_mode,
                 "hinges each scan updates: 'hull' (enlarged convex hull, re-predicts only inside it), 'box', "
                 "or 'all' (every hinge, whole map re-predicted: the plain BHM)")
      ->check(CLI::IsMember({"hull", "box", "all"}))
      ->capture_default_str();
  app.add_option("--map-resolution", map_res, "cell size of the fused real-time map, m (<= --hinge-spacing)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (carmen.empty() == load_path.empty()) throw std::invalid_argument("give exactly one of --carmen FILE or --load FILE");
  if (holdout_every > 0 && holdout_fraction > 0.0) throw std::invalid_argument("give at most one of --holdout-every and --holdout-blocks");
  if (holdout_every == 1) throw std::invalid_argument("--holdout-every must be >= 2");
  if (!(image_res > 0.0) || !std::isfinite(image_res)) throw std::invalid_argument("--image-resolution must be > 0");
  if (!(baseline_res > 0.0) || !std::isfinite(baseline_res)) {
    throw std::invalid_argument("--baseline-resolution must be > 0");
  }
  if (app.count("--holdout-blocks") > 0 && !(holdout_fraction > 0.0 && holdout_fraction < 1.0)) {
    throw std::invalid_argument("--holdout-blocks must be in (0, 1)");
  }
  he::applyMappingChoices(free_points, no_return, bhm, tdc);
  // Every input is checked before the (long) mapping starts; outputs are written all or none at
  // the end (OutputFiles), so an error leaves no half-written output.
  const std::vector<he::Point2> query_points = query_path.empty() ? std::vector<he::Point2>{} : he::readPointsCsv(query_path);
  he::OutputFiles outputs;
  const std::string save_tmp = save_path.empty() ? std::string() : outputs.reserve(save_path);

  nlohmann::json summary;
  summary["version"] = he::versionString();
  std::optional<he::SparseBhm> map;
  std::optional<he::RealTimeHilbertMap> rt;  // log mode: the real-time map that builds `map`
  Bounds bounds;
  if (!load_path.empty()) {
    map.emplace(he::SparseBhm::load(load_path));
    map->forEachHinge([&](const he::HingeIndex& h, double, double v) {
      if (v < map->config().prior_variance) bounds.add(map->hingePosition(h).x_m, map->hingePosition(h).y_m);
    });
    summary["loaded"] = load_path;
  } else {
    he::CarmenReadOptions ro;
    ro.skip_malformed = skip_malformed;
    const he::CarmenLog log = he::readCarmenLog(carmen, ro);
    if (log.scans.empty()) throw std::runtime_error("'" + carmen + "' holds no FLASER scans");
    he::HeldOutRunConfig run_cfg;
    run_cfg.map.bhm = bhm;
    run_cfg.map.selector.mode = he::parseHingeSelectionMode(hinges_mode);
    run_cfg.map.map.resolution_m = map_res;
    run_cfg.map.training = tdc;
    run_cfg.holdout_every = holdout_every;
    run_cfg.holdout_fraction = holdout_fraction;
    run_cfg.holdout_block_length = holdout_block_len;
    held_cfg.placement = he::parseHoldoutPlacement(holdout_points);
    run_cfg.points = held_cfg;
    run_cfg.baselines = baselines;
    run_cfg.baseline_resolution_m = baseline_res;
    he::ProgressBar bar("mapping", log.scans.size());
    he::HeldOutRunResult r = he::runHeldOut(log.scans, run_cfg, [&](std::size_t done, std::size_t, double ms) {
      char extra[64];
      std::snprintf(extra, sizeof(extra), "%.2f ms/scan", ms);
      bar.update(done, ms > 0.0 ? extra : "");
    });
    bar.finish();
    rt.emplace(std::move(*r.map));
    map.emplace(rt->bhm());
    if (r.scans_mapped > 0) {  // else the box is empty (min > max): nothing to draw, said below
      bounds.add(r.data_min.x_m, r.data_min.y_m);
      bounds.add(r.data_max.x_m, r.data_max.y_m);
    }
    summary.update(logSummary(r, *rt, run_cfg, hinges_mode, holdout_points, dump_test_path, outputs));
    summary["log"] = carmen;
    summary["log_lines_skipped_malformed"] = log.skipped_malformed;
  }
  summary["hinges"] = {{"allocated", map->numHinges()}, {"updated", map->numUpdatedHinges()},
                       {"blocks", map->numBlocks()}, {"memory_bytes", map->memoryBytes()}};
  summary["config"] = configSummary(*map, tdc, free_points, no_return);

  if (!bounds.valid()) throw std::runtime_error("the map holds no data to draw");
  const he::GridGeometry gs = gridFor(bounds, image_res, 1.0, "--image-resolution");
  addPictures(*map, rt ? &*rt : nullptr, gs, out_dir, outputs, summary);

  if (!query_path.empty()) {
    if (query_out.empty()) query_out = (fs::path(out_dir) / "query.csv").string();
    addQueries(*map, query_points, query_out, outputs);
    summary["query"] = {{"points", query_points.size()}, {"file", query_out}};
  }
  if (!save_path.empty()) {
    map->save(save_tmp);
    summary["saved"] = save_path;
  }
  outputs.add((fs::path(out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  outputs.commit();
  std::cout << summary.dump(2) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return hilbert_explorer::guardedMain("hilbert-map", [&] { return run(argc, argv); });
}
