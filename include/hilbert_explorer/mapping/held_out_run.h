#pragma once
/// \file held_out_run.h
/// One run of the held-out mapping protocol (evaluation.h) over a laser log: the held-out scans
/// give test points, the others are mapped in order by the real-time Hilbert map (and, if asked,
/// by a log-odds grid and OctoMap on the same scans), and every map is scored at the test points
/// by ROC-AUC. `hilbert-map` is this function plus options, pictures and files; tests call it on
/// a simulated log.
///
/// Cost: the mapping (RealTimeHilbertMap::integrate per mapped scan) plus one prediction per test
/// point and map. Deterministic: the map and the test points depend only on the scans and the
/// configs (the test points' seed is HeldOutPoints::Config::seed); only the *_ms timings vary.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

struct HeldOutRunConfig {
  /// The mapper; its `training` turns scans into training points and decides the usable beams.
  RealTimeHilbertMap::Config map;
  /// The split: every `holdout_every`-th scan (>= 2), or `holdout_fraction` (in (0, 1)) of the
  /// scans in blocks of `holdout_block_length` (Ott: 0.1 in blocks of 40); both 0: nothing is
  /// held out (the log is mapped, no accuracy). At most one of the two.
  std::size_t holdout_every = 0;
  double holdout_fraction = 0.0;
  std::size_t holdout_block_length = 40;
  HeldOutPoints::Config points;  ///< the held-out beams' test points
  /// Also map with a log-odds grid and OctoMap of this cell size (the baselines of baselines.h).
  bool baselines = false;
  double baseline_resolution_m = 0.05;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct HeldOutRunResult {
  std::optional<RealTimeHilbertMap> map;  ///< the map of the mapped scans (always set on return)
  std::size_t scans = 0, scans_mapped = 0;
  std::size_t training_points = 0, beams_dropped = 0;
  std::size_t cg_iterations = 0, cg_capped = 0;  ///< summed over the mapped scans
  /// Per mapped scan, ms: scan -> points, hinge selection, BHM update, fused-map refresh, and the
  /// whole of integrate(scan) (points + the rest); the baselines' inserts if they ran.
  std::vector<double> points_ms, select_ms, update_ms, repredict_ms, total_ms, log_odds_ms, octomap_ms;
  /// The box of the mapped scans' occupied points and sensor positions (min > max if none).
  Point2 data_min{1e300, 1e300}, data_max{-1e300, -1e300};

  /// Test points of the held-out scans (HeldOutPoints order: per beam the hit, then the free
  /// points), with each one's distance to its beam's end (0 for a hit), m.
  std::vector<LabelledPoint> test_points;
  std::vector<double> test_end_distance_m;
  /// Per test point: 1 occupied, 0 free; the BHM's p and variance; the fused map's p; the
  /// baselines' p (empty without baselines).
  std::vector<std::uint8_t> labels;
  std::vector<double> p_bhm, variance_bhm, p_fused, p_log_odds, p_octomap;
  /// ROC-AUC of each map at the test points (NaN: no test points, or one class only).
  double auc_bhm = std::numeric_limits<double>::quiet_NaN(), auc_fused = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> auc_log_odds, auc_octomap;
};

/// Called after each scan: (scans done, scans in all, ms of this scan's integrate; 0 if held out).
using HeldOutProgress = std::function<void(std::size_t, std::size_t, double)>;

/// Runs the protocol over `scans` in order (see the file comment). Throws std::invalid_argument for
/// a bad config, no scans, or (with baselines) no usable beam or a baseline grid over 2e8 cells.
HeldOutRunResult runHeldOut(const std::vector<LaserScan>& scans, const HeldOutRunConfig& config,
                            const HeldOutProgress& progress = {});

}  // namespace hilbert_explorer
