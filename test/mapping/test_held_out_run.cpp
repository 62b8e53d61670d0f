// runHeldOut (held_out_run.h): the held-out protocol on a simulated log of a room with two boxes,
// against the protocol written out by hand (the oracle: map the kept scans in order, score the
// held-out scans' test points), plus the split, determinism and bad configs.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hilbert_explorer/mapping/held_out_run.h"
#include "mapping/room_world.h"

namespace he = hilbert_explorer;
using he::rt_test::RoomWorld;

namespace {

constexpr double kRangeM = 8.0;
constexpr double kMinAuc = 0.9;  // a clean room seen from everywhere: maps should score well above it

// A robot driving round the room, one 181-beam half-circle scan every 0.25 m.
std::vector<he::LaserScan> roomLog() {
  const RoomWorld world{10.0, 6.0, {{3.0, 2.0, 4.0, 3.5}, {6.5, 3.5, 7.5, 5.0}}};
  std::vector<he::LaserScan> scans;
  for (int k = 0; k < 30; ++k) {
    const double x = 1.0 + 0.25 * k;
    scans.push_back(world.scan({x, 1.0 + 0.1 * (k % 5), 0.05 * k}, 181, he::kPi, kRangeM));
  }
  return scans;
}

he::HeldOutRunConfig everyFifth() {
  he::HeldOutRunConfig c;
  c.holdout_every = 5;
  c.map.training.max_range_m = kRangeM;
  return c;
}

}  // namespace

TEST(HeldOutRun, MatchesTheProtocolWrittenOut) {
  const std::vector<he::LaserScan> scans = roomLog();
  const he::HeldOutRunConfig cfg = everyFifth();
  const he::HeldOutRunResult r = he::runHeldOut(scans, cfg);

  // The oracle: the kept scans mapped in order, the held-out ones' test points predicted.
  const std::vector<bool> held = he::holdoutEveryK(scans.size(), cfg.holdout_every);
  he::RealTimeHilbertMap rt(cfg.map);
  const he::ScanToTrainingData to_points(cfg.map.training);
  const he::HeldOutPoints to_test(cfg.points);
  std::vector<he::LabelledPoint> test;
  std::size_t mapped = 0;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    if (held[k]) {
      const auto t = to_test(to_points.usableBeams(scans[k]), k);
      test.insert(test.end(), t.begin(), t.end());
    } else {
      rt.integrate(to_points(scans[k]).points, {scans[k].T_map_sensor.x_m, scans[k].T_map_sensor.y_m});
      ++mapped;
    }
  }
  EXPECT_EQ(r.scans, scans.size());
  EXPECT_EQ(r.scans_mapped, mapped);
  EXPECT_EQ(mapped, 24u);  // 30 scans, every 5th held out
  ASSERT_EQ(r.test_points.size(), test.size());
  ASSERT_EQ(r.p_bhm.size(), test.size());
  ASSERT_EQ(r.test_end_distance_m.size(), test.size());
  std::vector<double> p_bhm, p_fused;
  std::vector<std::uint8_t> labels;
  for (std::size_t i = 0; i < test.size(); ++i) {
    EXPECT_EQ(r.test_points[i].x_m, test[i].x_m);
    EXPECT_EQ(r.labels[i], test[i].occupied ? 1 : 0);
    p_bhm.push_back(rt.bhm().predict(test[i].x_m, test[i].y_m).p_occupied);
    p_fused.push_back(rt.map().at(test[i].x_m, test[i].y_m).p_occupied);
    EXPECT_EQ(r.p_bhm[i], p_bhm.back()) << "point " << i;
    EXPECT_EQ(r.p_fused[i], p_fused.back()) << "point " << i;
    EXPECT_GE(r.test_end_distance_m[i], 0.0);
    EXPECT_LE(r.test_end_distance_m[i], kRangeM);
    if (test[i].occupied) {
      EXPECT_EQ(r.test_end_distance_m[i], 0.0);
    }
    labels.push_back(test[i].occupied ? 1 : 0);
  }
  EXPECT_EQ(r.auc_bhm, he::rocAuc(p_bhm, labels));
  EXPECT_EQ(r.auc_fused, he::rocAuc(p_fused, labels));
  EXPECT_GT(r.auc_bhm, kMinAuc);
  EXPECT_GT(r.auc_fused, kMinAuc);
  EXPECT_FALSE(r.auc_octomap.has_value());
  EXPECT_EQ(r.total_ms.size(), mapped);
  // The data box holds every sensor position.
  for (const auto& s : scans) {
    EXPECT_LE(r.data_min.x_m, s.T_map_sensor.x_m);
    EXPECT_GE(r.data_max.y_m, s.T_map_sensor.y_m);
  }
}

TEST(HeldOutRun, IsDeterministicAndScoresTheBaselines) {
  const std::vector<he::LaserScan> scans = roomLog();
  he::HeldOutRunConfig cfg = everyFifth();
  cfg.baselines = true;
  std::size_t calls = 0;
  const he::HeldOutRunResult a = he::runHeldOut(scans, cfg, [&](std::size_t done, std::size_t all, double) {
    ++calls;
    EXPECT_EQ(done, calls);
    EXPECT_EQ(all, scans.size());
  });
  const he::HeldOutRunResult b = he::runHeldOut(scans, cfg);
  EXPECT_EQ(calls, scans.size());
  EXPECT_EQ(a.p_bhm, b.p_bhm);
  EXPECT_EQ(a.p_octomap, b.p_octomap);
  ASSERT_TRUE(a.auc_octomap && a.auc_log_odds);
  EXPECT_GT(*a.auc_octomap, 0.5);
  EXPECT_GT(*a.auc_log_odds, 0.5);
  EXPECT_EQ(a.octomap_ms.size(), a.scans_mapped);
}

TEST(HeldOutRun, WithoutASplitMapsEveryScanAndScoresNothing) {
  const std::vector<he::LaserScan> scans = roomLog();
  he::HeldOutRunConfig cfg = everyFifth();
  cfg.holdout_every = 0;
  const he::HeldOutRunResult r = he::runHeldOut(scans, cfg);
  EXPECT_EQ(r.scans_mapped, scans.size());
  EXPECT_TRUE(r.test_points.empty());
  EXPECT_TRUE(r.p_bhm.empty());
}

TEST(HeldOutRun, RefusesBadConfigsAndAnEmptyLog) {
  const std::vector<he::LaserScan> scans = roomLog();
  he::HeldOutRunConfig one = everyFifth();
  one.holdout_every = 1;
  EXPECT_THROW(he::runHeldOut(scans, one), std::invalid_argument);
  he::HeldOutRunConfig both = everyFifth();
  both.holdout_fraction = 0.1;
  EXPECT_THROW(he::runHeldOut(scans, both), std::invalid_argument);
  he::HeldOutRunConfig fraction = everyFifth();
  fraction.holdout_every = 0;
  fraction.holdout_fraction = 1.0;
  EXPECT_THROW(he::runHeldOut(scans, fraction), std::invalid_argument);
  he::HeldOutRunConfig res = everyFifth();
  res.baselines = true;
  res.baseline_resolution_m = std::nan("");
  EXPECT_THROW(he::runHeldOut(scans, res), std::invalid_argument);
  EXPECT_THROW(he::runHeldOut({}, everyFifth()), std::invalid_argument);
}
