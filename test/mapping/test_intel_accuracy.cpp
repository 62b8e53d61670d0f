// The real-time map in its default set-up on the shared Intel Research Lab log, scored on the
// Hilbert-map accuracy protocol (every 10th scan held out, held-out free points drawn uniformly
// along the beams, seeded), against OctoMap and a log-odds grid fed the same beams. This is what
// the README's headline accuracy rests on; the timings are measured by hilbert-realtime-bench, not
// here. Skipped without ../shared/data (failing with -DHE_REQUIRE_SHARED_DATA=ON, as in CI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/mapping/baselines.h"
#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "test_support.h"

namespace he = hilbert_explorer;

namespace {

// Measured 0.9836 for the BHM and 0.9783 for its fused map (0.1 m cells; the earlier defaults,
// 0.25 m hinges / gamma 27 / cut-off 1e-3 / 1 m free spacing, scored 0.9819 and 0.9772); OctoMap and
// the log-odds grid score 0.934. The bound leaves room for round-off across compilers, not for a
// return to the earlier defaults.
constexpr double kMinBhmAuc = 0.9825;
constexpr double kMinFusedAuc = 0.9777;
// The Intel protocol: beams over 40 m dropped (the log's no-return value is 81.83 m).
constexpr double kIntelMaxRangeM = 40.0;
constexpr std::size_t kHoldoutEvery = 10;
constexpr double kBaselineResolutionM = 0.05;

}  // namespace

TEST(IntelLog, DefaultSetUpBeatsOctoMapAndLogOddsOnTheRandomPointProtocol) {
  const std::string path = std::string(HE_SHARED_DATA_DIR) + "/logs/intel.gfs.log";
  HE_SKIP_UNLESS_SHARED_DATA(path);
  const he::CarmenLog log = he::readCarmenLog(path);
  ASSERT_EQ(log.scans.size(), 910u);

  he::RealTimeHilbertMap::Config cfg;  // defaults everywhere but the log's range protocol
  cfg.training.max_range_m = kIntelMaxRangeM;
  cfg.training.free_space_from_no_return = false;
  he::RealTimeHilbertMap rt(cfg);
  const he::ScanToTrainingData to_beams(cfg.training);
  he::OctoMapBaseline octomap(kBaselineResolutionM);
  std::vector<std::vector<he::UsableBeam>> beams(log.scans.size());
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    beams[k] = to_beams.usableBeams(log.scans[k]);
    for (const auto& b : beams[k]) {
      x0 = std::min({x0, b.origin.x_m, b.end.x_m});
      y0 = std::min({y0, b.origin.y_m, b.end.y_m});
      x1 = std::max({x1, b.origin.x_m, b.end.x_m});
      y1 = std::max({y1, b.origin.y_m, b.end.y_m});
    }
  }
  he::LogOddsGrid::Config gc;
  gc.geometry = {x0 - 1.0, y0 - 1.0, kBaselineResolutionM, static_cast<int>((x1 - x0 + 2.0) / kBaselineResolutionM) + 1,
                 static_cast<int>((y1 - y0 + 2.0) / kBaselineResolutionM) + 1};
  he::LogOddsGrid grid(gc);

  const std::vector<bool> held = he::holdoutEveryK(log.scans.size(), kHoldoutEvery);
  const he::HeldOutPoints to_test;  // random placement, 2 m, seed 1
  std::vector<he::LabelledPoint> test;
  int capped = 0;
  for (std::size_t k = 0; k < log.scans.size(); ++k) {
    if (held[k]) {
      const auto t = to_test(beams[k], k);
      test.insert(test.end(), t.begin(), t.end());
      continue;
    }
    capped += rt.integrate(log.scans[k]).cg_capped;
    octomap.insert(beams[k]);
    grid.insert(beams[k]);
  }
  EXPECT_EQ(capped, 0) << "CG runs stopped at their iteration cap";

  std::vector<double> s_bhm, s_fused, s_octo, s_grid;
  std::vector<std::uint8_t> labels;
  for (const auto& p : test) {
    s_bhm.push_back(rt.bhm().predict(p.x_m, p.y_m).p_occupied);
    s_fused.push_back(rt.map().at(p.x_m, p.y_m).p_occupied);
    s_octo.push_back(octomap.probability(p.x_m, p.y_m));
    s_grid.push_back(grid.probability(p.x_m, p.y_m));
    labels.push_back(p.occupied ? 1 : 0);
  }
  EXPECT_GT(test.size(), 30000u);
  const double auc_bhm = he::rocAuc(s_bhm, labels), auc_fused = he::rocAuc(s_fused, labels);
  const double auc_octo = he::rocAuc(s_octo, labels), auc_grid = he::rocAuc(s_grid, labels);
  EXPECT_GE(auc_bhm, kMinBhmAuc);
  EXPECT_GE(auc_fused, kMinFusedAuc);
  EXPECT_GT(auc_bhm, auc_octo);
  EXPECT_GT(auc_bhm, auc_grid);
  EXPECT_GT(auc_fused, auc_octo);
  EXPECT_GT(auc_fused, auc_grid);
  RecordProperty("auc_bhm", std::to_string(auc_bhm));
  RecordProperty("auc_fused_map", std::to_string(auc_fused));
  RecordProperty("auc_octomap", std::to_string(auc_octo));
  RecordProperty("auc_log_odds", std::to_string(auc_grid));
}
