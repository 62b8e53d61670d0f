#include "hilbert_explorer/mapping/held_out_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/mapping/baselines.h"

namespace hilbert_explorer {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

void grow(Point2& lo, Point2& hi, const Point2& p) {
  lo = {std::min(lo.x_m, p.x_m), std::min(lo.y_m, p.y_m)};
  hi = {std::max(hi.x_m, p.x_m), std::max(hi.y_m, p.y_m)};
}

}  // namespace

void HeldOutRunConfig::validate() const {
  map.validate();
  points.validate();
  requireField(holdout_every != 1, "HeldOutRunConfig::holdout_every", "0 (off) or >= 2", holdout_every);
  requireField(holdout_fraction == 0.0 || (holdout_fraction > 0.0 && holdout_fraction < 1.0), "HeldOutRunConfig::holdout_fraction",
               "0 (off) or in (0, 1)", holdout_fraction);
  requireField(holdout_every == 0 || holdout_fraction == 0.0, "HeldOutRunConfig::holdout_every",
               "0 when holdout_fraction is set (one split at a time)", holdout_every);
  requireField(holdout_block_length >= 1, "HeldOutRunConfig::holdout_block_length", ">= 1", holdout_block_length);
  requirePositive("HeldOutRunConfig::baseline_resolution_m", baseline_resolution_m);
}

HeldOutRunResult runHeldOut(const std::vector<LaserScan>& scans, const HeldOutRunConfig& config, const HeldOutProgress& progress) {
  config.validate();
  if (scans.empty()) throw std::invalid_argument("runHeldOut: no scans");
  HeldOutRunResult out;
  const std::size_t n = scans.size();
  out.scans = n;
  std::vector<bool> held(n, false);
  if (config.holdout_every > 0) held = holdoutEveryK(n, config.holdout_every);
  if (config.holdout_fraction > 0.0) held = holdoutBlocks(n, config.holdout_fraction, config.holdout_block_length);

  const ScanToTrainingData to_points(config.map.training);
  // Held-out points: the beams the maps could have used, whatever the training spacing.
  const HeldOutPoints to_test_points(config.points);
  out.map.emplace(config.map);
  RealTimeHilbertMap& rt = *out.map;
  std::optional<LogOddsGrid> grid;
  std::optional<OctoMapBaseline> octo;
  if (config.baselines) {
    Point2 lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto& s : scans) {
      for (const auto& b : to_points.usableBeams(s)) {
        grow(lo, hi, b.origin);
        grow(lo, hi, b.end);
      }
    }
    if (hi.x_m < lo.x_m) throw std::invalid_argument("runHeldOut: no usable beam for the baselines");
    LogOddsGrid::Config gc;
    try {
      gc.geometry = gridCovering(lo, hi, config.baseline_resolution_m, 1.0);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("HeldOutRunConfig::baseline_resolution_m: ") + e.what());
    }
    grid.emplace(gc);
    octo.emplace(config.baseline_resolution_m);
  }

  for (std::size_t k = 0; k < n; ++k) {
    const LaserScan& scan = scans[k];
    if (held[k]) {
      const std::vector<UsableBeam> beams = to_points.usableBeams(scan);
      const std::vector<LabelledPoint> tp = to_test_points(beams, k, &out.test_end_distance_m);
      out.test_points.insert(out.test_points.end(), tp.begin(), tp.end());
      if (progress) progress(k + 1, n, 0.0);
      continue;
    }
    auto t0 = Clock::now();
    const TrainingData td = to_points(scan);
    out.points_ms.push_back(msSince(t0));
    const auto st = rt.integrate(td.points, {scan.T_map_sensor.x_m, scan.T_map_sensor.y_m});
    out.update_ms.push_back(st.update_ms);
    out.select_ms.push_back(st.select_ms);
    out.repredict_ms.push_back(st.repredict_ms);
    out.total_ms.push_back(out.points_ms.back() + st.totalMs());  // what integrate(scan) costs
    out.cg_iterations += static_cast<std::size_t>(st.cg_iterations);
    out.cg_capped += static_cast<std::size_t>(st.cg_capped);
    out.training_points += td.points.size();
    out.beams_dropped += td.dropped();
    ++out.scans_mapped;
    for (const auto& p : td.points) {
      if (p.occupied) grow(out.data_min, out.data_max, {p.x_m, p.y_m});
    }
    grow(out.data_min, out.data_max, {scan.T_map_sensor.x_m, scan.T_map_sensor.y_m});
    if (config.baselines) {
      const auto beams = to_points.usableBeams(scan);
      t0 = Clock::now();
      grid->insert(beams);
      out.log_odds_ms.push_back(msSince(t0));
      t0 = Clock::now();
      octo->insert(beams);
      out.octomap_ms.push_back(msSince(t0));
    }
    if (progress) progress(k + 1, n, out.total_ms.back());
  }

  if (out.test_points.empty()) return out;
  for (const auto& p : out.test_points) {
    out.labels.push_back(p.occupied ? 1 : 0);
    const BhmPrediction pr = rt.bhm().predict(p.x_m, p.y_m);
    out.p_bhm.push_back(pr.p_occupied);
    out.variance_bhm.push_back(pr.variance);
    out.p_fused.push_back(rt.map().at(p.x_m, p.y_m).p_occupied);
    if (config.baselines) {
      out.p_log_odds.push_back(grid->probability(p.x_m, p.y_m));
      out.p_octomap.push_back(octo->probability(p.x_m, p.y_m));
    }
  }
  out.auc_bhm = rocAuc(out.p_bhm, out.labels);
  out.auc_fused = rocAuc(out.p_fused, out.labels);
  if (config.baselines) {
    out.auc_log_odds = rocAuc(out.p_log_odds, out.labels);
    out.auc_octomap = rocAuc(out.p_octomap, out.labels);
  }
  return out;
}

}  // namespace hilbert_explorer
