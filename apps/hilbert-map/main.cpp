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

#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/image_file.h"
#include "hilbert_explorer/io/points_csv.h"
#include "hilbert_explorer/mapping/baselines.h"
#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"
#include "hilbert_explorer/viz/map_pictures.h"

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
  constexpr double kMaxCells = 2e8;  // 800 MB of floats per layer: far beyond any building
  he::GridGeometry g;
  g.resolution_m = resolution_m;
  g.origin_x_m = std::floor((b.min_x - margin_m) / resolution_m) * resolution_m;
  g.origin_y_m = std::floor((b.min_y - margin_m) / resolution_m) * resolution_m;
  const double w = std::ceil((b.max_x + margin_m - g.origin_x_m) / resolution_m);
  const double h = std::ceil((b.max_y + margin_m - g.origin_y_m) / resolution_m);
  if (!(w * h <= kMaxCells)) {
    throw std::invalid_argument(std::string(what) + " " + std::to_string(resolution_m) + " m gives a grid of " +
                                std::to_string(w) + " x " + std::to_string(h) + " cells (over 2e8): raise it");
  }
  g.size_x = static_cast<int>(w);
  g.size_y = static_cast<int>(h);
  return g;
}

int run(int argc, char** argv) {
  CLI::App app{"hilbert-map: map a CARMEN laser log with a sparse Bayesian Hilbert Map"};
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
  app.add_option("--holdout-seed", held_cfg.seed, "seed of the random held-out points")->capture_default_str();
  app.add_flag("--baselines", baselines, "also map with a log-odds grid and OctoMap and report their AUC/time");
  app.add_option("--baseline-resolution", baseline_res, "cell size of the baselines, m")->capture_default_str();
  app.add_option("--image-resolution", image_res, "cell size of the PNGs, m")->capture_default_str();
  app.add_flag("--skip-malformed", skip_malformed, "skip and count malformed log lines instead of failing");
  app.add_option("--hinge-spacing", bhm.hinge_spacing_m, "hinge lattice spacing, m")->capture_default_str();
  app.add_option("--gamma", bhm.gamma, "RBF precision, 1/m^2")->capture_default_str();
  app.add_option("--kernel-cutoff", bhm.kernel_cutoff, "kernel truncation threshold")->capture_default_str();
  app.add_option("--prior-variance", bhm.prior_variance, "initial weight variance")->capture_default_str();
  app.add_option("--em-iterations", bhm.em_iterations, "EM iterations per scan")->capture_default_str();
  app.add_option("--bias", bhm.use_bias, "learn a global bias weight (true/false)")->capture_default_str();
  app.add_option("--max-range", tdc.max_range_m, "usable beam range, m")->capture_default_str();
  app.add_option("--min-range", tdc.min_range_m, "minimum beam range, m")->capture_default_str();
  app.add_option("--free-spacing", tdc.free_sample_spacing_m, "one free training point per this much beam, m")
      ->capture_default_str();
  app.add_option("--near-hit-free-points", tdc.near_hit_free_points,
                 "extra free training points per hit, just in front of it (0: none)")
      ->capture_default_str();
  app.add_option("--near-hit-free-min", tdc.near_hit_free_min_m, "nearest a near-hit free point lies to the hit, m")
      ->capture_default_str();
  app.add_option("--near-hit-free-max", tdc.near_hit_free_max_m, "farthest a near-hit free point lies from the hit, m")
      ->capture_default_str();
  app.add_option("--dump-test-points", dump_test_path,
                 "write the held-out points as CSV: x,y,label,p_bhm,variance_bhm,p_fused,distance to the beam's end (m)");
  app.add_option("--free-points", free_points,
                 "where a beam's free training points lie: 'shifted' (even comb, random offset per beam) or "
                 "'stratified' (strata centres)")
      ->check(CLI::IsMember({"shifted", "stratified"}))
      ->capture_default_str();
  app.add_option("--no-return", no_return, "beams beyond --max-range: 'free' (free space up to it) or 'drop'")
      ->check(CLI::IsMember({"free", "drop"}))
      ->capture_default_str();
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
  tdc.free_space_from_no_return = no_return == "free";
  tdc.free_point_placement = he::parseFreePointPlacement(free_points);
  tdc.validate();
  bhm.validate();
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
    const std::size_t n = log.scans.size();
    std::vector<bool> held(n, false);
    if (holdout_every > 0) held = he::holdoutEveryK(n, holdout_every);
    if (holdout_fraction > 0.0) held = he::holdoutBlocks(n, holdout_fraction, holdout_block_len);

    const he::ScanToTrainingData to_points(tdc);
    // Held-out points: the beams the maps could have used, max(1, floor(d/2)) free points each
    // whatever the training spacing (the Hilbert-map protocol).
    held_cfg.placement = he::parseHoldoutPlacement(holdout_points);
    const he::HeldOutPoints to_test_points(held_cfg);
    he::RealTimeHilbertMap::Config rt_cfg;
    rt_cfg.bhm = bhm;
    rt_cfg.selector.mode = he::parseHingeSelectionMode(hinges_mode);
    rt_cfg.map.resolution_m = map_res;
    rt_cfg.training = tdc;
    rt.emplace(rt_cfg);
    std::optional<he::LogOddsGrid> grid;
    std::optional<he::OctoMapBaseline> octo;
    if (baselines) {
      Bounds all;
      for (const auto& s : log.scans) {
        for (const auto& b : to_points.usableBeams(s)) {
          all.add(b.origin.x_m, b.origin.y_m);
          all.add(b.end.x_m, b.end.y_m);
        }
      }
      he::LogOddsGrid::Config gc;
      const he::GridGeometry gs = gridFor(all, baseline_res, 1.0, "--baseline-resolution");
      gc.geometry = gs;
      grid.emplace(gc);
      octo.emplace(baseline_res);
    }

    std::vector<double> t_points_ms, t_update_ms, t_grid_ms, t_octo_ms, t_rt_ms, t_select_ms, t_repredict_ms;
    std::vector<he::LabelledPoint> test_points;
    std::vector<double> test_end_distance_m;  // of each test point to its beam's end
    std::size_t train_points = 0, dropped = 0, cg_iters = 0, cg_capped = 0, mapped = 0;
    he::ProgressBar bar("mapping", n);
    for (std::size_t k = 0; k < n; ++k) {
      const he::LaserScan& scan = log.scans[k];
      if (held[k]) {
        const std::vector<he::LabelledPoint> tp = to_test_points(to_points.usableBeams(scan), k);
        test_points.insert(test_points.end(), tp.begin(), tp.end());
        std::size_t i = 0;  // walk the points in HeldOutPoints' order: the hit, then the free points
        for (const auto& b : to_points.usableBeams(scan)) {
          if (b.hit) test_end_distance_m.push_back(0.0), ++i;
          if (!(b.length_m > 0.0)) continue;
          const double n_real = std::floor(b.length_m / held_cfg.free_spacing_m);
          const int nf = n_real < 1.0 ? 1 : static_cast<int>(std::min(n_real, 1e7));
          for (int f = 0; f < nf; ++f, ++i) {
            test_end_distance_m.push_back(std::hypot(tp[i].x_m - b.end.x_m, tp[i].y_m - b.end.y_m));
          }
        }
        if (i != tp.size()) throw std::logic_error("hilbert-map: held-out points out of step with their beams");
        continue;
      }
      auto t0 = Clock::now();
      const he::TrainingData td = to_points(scan);
      t_points_ms.push_back(msSince(t0));
      const auto st = rt->integrate(td.points, {scan.T_map_sensor.x_m, scan.T_map_sensor.y_m});
      t_update_ms.push_back(st.update_ms);
      t_select_ms.push_back(st.select_ms);
      t_repredict_ms.push_back(st.repredict_ms);
      t_rt_ms.push_back(t_points_ms.back() + st.totalMs());  // what integrate(scan) costs
      cg_iters += static_cast<std::size_t>(st.cg_iterations);
      cg_capped += static_cast<std::size_t>(st.cg_capped);
      train_points += td.points.size();
      dropped += td.dropped();
      ++mapped;
      for (const auto& p : td.points) {
        if (p.occupied) bounds.add(p.x_m, p.y_m);
      }
      bounds.add(scan.T_map_sensor.x_m, scan.T_map_sensor.y_m);
      if (baselines) {
        const auto beams = to_points.usableBeams(scan);
        t0 = Clock::now();
        grid->insert(beams);
        t_grid_ms.push_back(msSince(t0));
        t0 = Clock::now();
        octo->insert(beams);
        t_octo_ms.push_back(msSince(t0));
      }
      char extra[64];
      std::snprintf(extra, sizeof(extra), "%.2f ms/scan", t_rt_ms.back());
      bar.update(k + 1, extra);
    }
    bar.finish();
    map.emplace(rt->bhm());
    summary["log"] = carmen;
    summary["scans"] = n;
    summary["scans_mapped"] = mapped;
    summary["scans_held_out"] = n - mapped;
    summary["training_points"] = train_points;
    summary["beams_dropped"] = dropped;
    summary["log_lines_skipped_malformed"] = log.skipped_malformed;
    summary["cg_iterations_per_scan"] = mapped ? static_cast<double>(cg_iters) / mapped : 0.0;
    summary["cg_runs_at_iteration_cap"] = cg_capped;
    summary["time_per_scan"] = {{"bhm_update", timingJson(t_update_ms)}, {"scan_to_points", timingJson(t_points_ms)}};
    // The real-time map's whole cost per scan: scan -> points + selection + BHM update +
    // re-prediction into the fused map (what RealTimeHilbertMap::integrate(scan) costs).
    summary["time_per_scan"]["realtime_map"] = {{"total", timingJson(t_rt_ms)},
                                                {"scan_to_points", timingJson(t_points_ms)},
                                                {"hinge_selection", timingJson(t_select_ms)},
                                                {"bhm_update", timingJson(t_update_ms)},
                                                {"repredict", timingJson(t_repredict_ms)}};
    summary["realtime_map"] = {{"hinges", hinges_mode},
                               {"hull_margin_m", rt->selector().marginM()},
                               {"map_resolution_m", rt->map().config().resolution_m},
                               {"fused_cells", rt->map().numCells()},
                               {"fused_cells_predicted", rt->map().numPredictedCells()},
                               {"fused_blocks", rt->map().numBlocks()},
                               {"fused_memory_bytes", rt->map().memoryBytes()}};
    if (baselines) {
      summary["time_per_scan"]["log_odds_grid"] = timingJson(t_grid_ms);
      summary["time_per_scan"]["octomap_insert"] = timingJson(t_octo_ms);
    }
    if (!test_points.empty()) {
      std::vector<double> s_bhm, s_grid, s_octo, s_fused, v_bhm;
      std::vector<std::uint8_t> labels;
      for (const auto& p : test_points) {
        labels.push_back(p.occupied ? 1 : 0);
        const he::BhmPrediction pr = map->predict(p.x_m, p.y_m);
        s_bhm.push_back(pr.p_occupied);
        v_bhm.push_back(pr.variance);
        s_fused.push_back(rt->map().at(p.x_m, p.y_m).p_occupied);
        if (baselines) {
          s_grid.push_back(grid->probability(p.x_m, p.y_m));
          s_octo.push_back(octo->probability(p.x_m, p.y_m));
        }
      }
      nlohmann::json acc = {{"test_points", test_points.size()},
                            {"split", holdout_every ? "every " + std::to_string(holdout_every) + "th scan"
                                                    : std::to_string(holdout_fraction) + " in blocks of " +
                                                          std::to_string(holdout_block_len)},
                            {"points", holdout_points},
                            {"seed", held_cfg.seed},
                            {"auc_bhm", he::rocAuc(s_bhm, labels)},
                            {"auc_fused_map", he::rocAuc(s_fused, labels)}};
      if (!dump_test_path.empty()) {
        std::ostringstream os;
        os.precision(9);
        os << "x,y,label,p_bhm,variance_bhm,p_fused,end_distance_m\n";
        for (std::size_t i = 0; i < test_points.size(); ++i) {
          os << test_points[i].x_m << ',' << test_points[i].y_m << ',' << int(labels[i]) << ',' << s_bhm[i] << ',' << v_bhm[i]
             << ',' << s_fused[i] << ',' << test_end_distance_m.at(i) << '\n';
        }
        outputs.add(dump_test_path, os.str());
      }
      if (baselines) {
        acc["auc_log_odds_grid"] = he::rocAuc(s_grid, labels);
        acc["auc_octomap"] = he::rocAuc(s_octo, labels);
      }
      summary["held_out"] = acc;
    }
  }
  summary["hinges"] = {{"allocated", map->numHinges()}, {"updated", map->numUpdatedHinges()},
                       {"blocks", map->numBlocks()}, {"memory_bytes", map->memoryBytes()}};
  summary["config"] = {{"hinge_spacing_m", map->config().hinge_spacing_m}, {"gamma", map->config().gamma},
                       {"kernel_cutoff", map->config().kernel_cutoff},
                       {"prior_variance", map->config().prior_variance},
                       {"em_iterations", map->config().em_iterations}, {"max_range_m", tdc.max_range_m},
                       {"free_sample_spacing_m", tdc.free_sample_spacing_m}, {"free_points", free_points},
                       {"near_hit_free_points", tdc.near_hit_free_points},
                       {"near_hit_free_min_m", tdc.near_hit_free_min_m},
                       {"near_hit_free_max_m", tdc.near_hit_free_max_m},
                       {"no_return", no_return}, {"use_bias", map->config().use_bias}};

  if (!bounds.valid()) throw std::runtime_error("the map holds no data to draw");
  const he::GridGeometry gs = gridFor(bounds, image_res, 1.0, "--image-resolution");
  auto t0 = Clock::now();
  const he::GridPrediction pred = map->predictGrid(gs);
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

  if (!query_path.empty()) {
    std::ostringstream os;
    os.precision(17);
    os << "x,y,p_occupied,variance\n";
    for (const auto& p : query_points) {
      const auto r = map->predict(p.x_m, p.y_m);
      os << p.x_m << ',' << p.y_m << ',' << r.p_occupied << ',' << r.variance << '\n';
    }
    if (query_out.empty()) query_out = (fs::path(out_dir) / "query.csv").string();
    outputs.add(query_out, os.str());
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
