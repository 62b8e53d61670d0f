// The real-time map in its default set-up on the shared Intel Research Lab log, scored on the
// Hilbert-map accuracy protocol (every 10th scan held out, held-out free points drawn uniformly
// along the beams, seeded), against OctoMap and a log-odds grid fed the same beams. This is what
// the README's headline accuracy rests on; the timings are measured by hilbert-realtime-bench, not
// here. Skipped without ../shared/data (failing with -DHE_REQUIRE_SHARED_DATA=ON, as in CI).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hilbert_explorer/io/carmen_log.h"
#include "hilbert_explorer/mapping/held_out_run.h"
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

  he::HeldOutRunConfig cfg;  // defaults everywhere but the log's range protocol: what hilbert-map runs
  cfg.map.training.max_range_m = kIntelMaxRangeM;
  cfg.map.training.free_space_from_no_return = false;
  cfg.holdout_every = kHoldoutEvery;  // random placement, 2 m, seed 1
  cfg.baselines = true;
  cfg.baseline_resolution_m = kBaselineResolutionM;
  const he::HeldOutRunResult r = he::runHeldOut(log.scans, cfg);
  EXPECT_EQ(r.cg_capped, 0u) << "CG runs stopped at their iteration cap";
  EXPECT_GT(r.test_points.size(), 30000u);
  const double auc_bhm = r.auc_bhm, auc_fused = r.auc_fused;
  ASSERT_TRUE(r.auc_octomap && r.auc_log_odds);
  const double auc_octo = *r.auc_octomap, auc_grid = *r.auc_log_odds;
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
