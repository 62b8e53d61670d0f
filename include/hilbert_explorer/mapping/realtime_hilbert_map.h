#pragma once
/// \file realtime_hilbert_map.h
/// The real-time Bayesian Hilbert Map: a SparseBhm, a HingeSelector and a FusedMap driven together,
/// one scan at a time. This is what the exploration loop calls.
///
/// ## Per scan (integrate)
/// 1. training points of the scan (ScanToTrainingData with `Config::training`);
/// 2. hinge selection (HingeSelector): the enlarged convex hull of the points (or the box);
/// 3. BHM update: hull / box mode solve only for the selected hinges
///    (SparseBhm::update(points, is_selected)), every other hinge keeps its posterior bit-identical;
///    `all` mode solves for every allocated hinge (SparseBhm::updateAllHinges);
/// 4. fused-map refresh: hull / box mode re-predict only the cells inside
///    HingeSelection::reprediction_region (all cells whose prediction can change through a hinge);
///    `all` mode grows the map by that region and re-predicts every cell, as a plain BHM does.
/// Cost of hull mode: O(points * kernel neighbourhood * CG iterations + cells in the region),
/// independent of the size of the map; `all` mode grows with the map.
///
/// ## Exactness
/// With the default margin hull mode's BHM posterior is bit-identical to SparseBhm::update(points).
/// `all` mode's differs only by CG round-off and by CG stopping earlier (its relative tolerance is
/// taken over the larger system). With the default config (no global bias) the fused map equals
/// the BHM's own prediction at every cell, re-predicted this scan or not: outside the region no
/// prediction can have changed. The one approximation is opt-in: with
/// SparseBhm::Config::use_bias = true the bias weight shifts the logit of every data-informed cell
/// a little each scan, and hull mode keeps, outside the region, the value of a cell's last
/// re-prediction (its posterior variance shrinks like 1 / (points seen), so the drift is small;
/// docs/benchmarks.md, "Mapping").
///
/// ## Frames and units
/// Map frame, metres; times in milliseconds (std::chrono::steady_clock).

#include <cstddef>
#include <vector>

#include "hilbert_explorer/mapping/fused_map.h"
#include "hilbert_explorer/mapping/hinge_selector.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/mapping/training_data.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class RealTimeHilbertMap {
 public:
  struct Config {
    SparseBhm::Config bhm;
    HingeSelector::Config selector;  ///< mode hull | box | all, margin (default r_c), sensing radius
    /// Fused-map grid. resolution_m must not exceed bhm.hinge_spacing_m; unknown_variance is
    /// replaced by the BHM's prior predictive variance at a hinge.
    FusedMap::Config map;
    ScanToTrainingData::Config training;  ///< used by integrate(const LaserScan&)
    /// Throws std::invalid_argument naming the bad field (of any part).
    void validate() const;
  };

  /// What one integrate() did and what it cost.
  struct ScanStats {
    std::size_t points = 0;             ///< training points
    std::size_t hull_points = 0;        ///< of which built the hull
    std::size_t selected_hinges = 0;    ///< lattice hinges inside the selection region (0 in all mode)
    std::size_t active_hinges = 0;      ///< weights the BHM solved for (SparseBhm::UpdateStats)
    int cg_iterations = 0;
    int cg_capped = 0;                  ///< CG runs stopped at their iteration cap (UpdateStats)
    std::size_t repredicted_cells = 0;  ///< fused-map cells rewritten
    std::size_t new_blocks = 0;         ///< fused-map blocks allocated
    double region_area_m2 = 0.0;        ///< area of the re-prediction region
    double max_frontier_dynamics = 0.0; ///< largest |P_t - P_{t-1}| written
    double points_ms = 0.0;             ///< scan -> training points (integrate(scan) only, else 0)
    double select_ms = 0.0;             ///< hinge selection
    double update_ms = 0.0;             ///< BHM update
    double repredict_ms = 0.0;          ///< fused-map refresh
    /// The whole per-scan cost of the real-time map, what a caller of integrate() pays:
    /// points + select + update + re-predict.
    double totalMs() const { return points_ms + select_ms + update_ms + repredict_ms; }
  };

  RealTimeHilbertMap();  ///< default Config
  explicit RealTimeHilbertMap(const Config& config);

  /// Integrates one scan (training points from Config::training, sensor at scan.T_map_sensor).
  ScanStats integrate(const LaserScan& scan);
  /// Integrates one scan's labelled points taken from `sensor_origin`. Throws std::invalid_argument
  /// on a non-finite coordinate (nothing changes then).
  ScanStats integrate(const std::vector<LabelledPoint>& points, const Point2& sensor_origin);

  const SparseBhm& bhm() const { return bhm_; }
  const FusedMap& map() const { return map_; }
  /// The selection of the last integrate() (empty before the first).
  const HingeSelection& lastSelection() const { return last_selection_; }
  HingeSelectionMode mode() const { return config_.selector.mode; }
  const HingeSelector& selector() const { return selector_; }
  const Config& config() const { return config_; }
  /// BHM + fused map bytes.
  std::size_t memoryBytes() const { return bhm_.memoryBytes() + map_.memoryBytes(); }

 private:
  static Config prepared(Config c);
  Config config_;
  SparseBhm bhm_;
  HingeSelector selector_;
  FusedMap map_;
  ScanToTrainingData to_points_;
  HingeSelection last_selection_;
};

}  // namespace hilbert_explorer
