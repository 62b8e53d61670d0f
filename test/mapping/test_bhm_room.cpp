// Mapping a simulated ground-truth room: held-out AUC of the BHM above a named bound and above the
// discrete baselines; the map agrees with the ground truth in the middle of free space and on walls.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hilbert_explorer/mapping/baselines.h"
#include "hilbert_explorer/mapping/evaluation.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "mapping/room_world.h"

namespace he = hilbert_explorer;

namespace {
// BHM held-out AUC in the noisy room on the random-point protocol (measured 0.9935; 0.99999 on
// the easier stratified points, which never come near a wall).
constexpr double kMinRoomAuc = 0.99;
constexpr double kMinGroundTruthAgreement = 0.95;
constexpr unsigned kSeed = 2024;
constexpr double kRangeNoiseM = 0.02;
// Unseen space must read unknown: p within this of 0.5 and entropy at least this share of ln 2
// (the bounds), with no jump behind a wall: p changes by at most kMaxStepPerCm per
// centimetre there (measured at most 0.023 without the bias; with it, a 0.22 jump).
constexpr double kUnknownProbTol = 0.05;
constexpr double kUnknownEntropyShare = 0.95;
constexpr double kMaxStepPerCm = 0.05;
constexpr double kLn2 = 0.69314718055994530942;
}  // namespace

// A 10 x 8 m room with a box [6, 7.5] x [2, 5]; the sensor tours an ellipse left of the box, at
// least 0.5 m from every wall, with 360-degree scans and 2 cm range noise.
class RoomMapping : public ::testing::Test {
 protected:
  void SetUp() override {
    std::mt19937 rng(kSeed);
    constexpr int kPoses = 60;
    for (int k = 0; k < kPoses; ++k) {
      const double a = 2.0 * M_PI * k / kPoses;
      const he::Pose2 T{3.5 + 2.0 * std::cos(a), 4.0 + 2.4 * std::sin(a), a + M_PI / 2};
      scans_.push_back(room_.scan(T, 180, 2.0 * M_PI, 8.0, kRangeNoiseM, &rng));
    }
  }
  // Free space at least `margin_m` from every wall and from the box.
  static bool clearOfWalls(double x, double y, double margin_m) {
    const bool in_room = x > margin_m && x < 10.0 - margin_m && y > margin_m && y < 8.0 - margin_m;
    const bool near_box = x > 6.0 - margin_m && x < 7.5 + margin_m && y > 2.0 - margin_m && y < 5.0 + margin_m;
    return in_room && !near_box;
  }
  he::rt_test::RoomWorld room_{10.0, 8.0, {{6.0, 2.0, 7.5, 5.0}}};
  std::vector<he::LaserScan> scans_;
};

TEST_F(RoomMapping, HeldOutAucAboveBoundAndBaselines) {
  he::ScanToTrainingData::Config tc;
  tc.max_range_m = 8.0;
  tc.free_sample_spacing_m = 1.0;
  const he::ScanToTrainingData train(tc);
  const he::HeldOutPoints test;  // the Hilbert-map protocol: random free points, seeded
  he::SparseBhm bhm;
  he::LogOddsGrid::Config gc;
  gc.geometry = {-1.0, -1.0, 0.05, 240, 200};
  he::LogOddsGrid grid(gc);
  const auto held = he::holdoutEveryK(scans_.size(), 5);
  std::vector<he::LabelledPoint> test_points;
  for (std::size_t k = 0; k < scans_.size(); ++k) {
    if (held[k]) {
      const auto tp = test(train.usableBeams(scans_[k]), k);
      test_points.insert(test_points.end(), tp.begin(), tp.end());
    } else {
      bhm.update(train(scans_[k]).points);
      grid.insert(train.usableBeams(scans_[k]));
    }
  }
  std::vector<double> s_bhm, s_grid;
  std::vector<std::uint8_t> y;
  for (const auto& p : test_points) {
    s_bhm.push_back(bhm.predict(p.x_m, p.y_m).p_occupied);
    s_grid.push_back(grid.probability(p.x_m, p.y_m));
    y.push_back(p.occupied);
  }
  const double auc_bhm = he::rocAuc(s_bhm, y), auc_grid = he::rocAuc(s_grid, y);
  EXPECT_GT(auc_bhm, kMinRoomAuc);
  EXPECT_GT(auc_bhm, auc_grid);
  RecordProperty("auc_bhm", std::to_string(auc_bhm));
  RecordProperty("auc_log_odds", std::to_string(auc_grid));
}

TEST_F(RoomMapping, AgreesWithGroundTruthAwayFromBoundaries) {
  he::ScanToTrainingData::Config tc;
  tc.max_range_m = 8.0;
  tc.free_sample_spacing_m = 1.0;
  const he::ScanToTrainingData train(tc);
  he::SparseBhm bhm;
  for (const auto& s : scans_) bhm.update(train(s).points);
  int agree = 0, total = 0;
  // Free cells well inside the room (> 0.4 m from any wall) and points on the walls seen by the tour.
  for (double x = 0.5; x < 5.5; x += 0.2) {
    for (double y = 0.5; y < 7.5; y += 0.2) {
      if (!clearOfWalls(x, y, 0.4)) continue;
      agree += bhm.predict(x, y).p_occupied < 0.5;
      ++total;
    }
  }
  for (double y = 0.5; y < 7.5; y += 0.2) {
    agree += bhm.predict(0.0, y).p_occupied > 0.5;  // left wall
    ++total;
  }
  for (double y = 2.2; y < 4.9; y += 0.2) {
    agree += bhm.predict(6.0, y).p_occupied > 0.5;  // the box face the tour looks at
    ++total;
  }
  EXPECT_GT(static_cast<double>(agree) / total, kMinGroundTruthAgreement);
}

// Space behind the walls, which no beam reaches, reads unknown. A wall's occupied blur reaches two
// kernel radii r_c beyond its hits (hinges up to r_c behind them learnt "occupied", and their
// kernels reach r_c further); beyond that, plus
// three sigma of range noise, "behind the wall" must be p = 0.5 within kUnknownProbTol, and on the
// way there p may never dip towards "free" nor jump (a learnt global bias once made it 0.26 just
// behind the wall, then 0.5 one kernel radius further out). Checked on the BHM and on the
// real-time map's fused cells.
TEST_F(RoomMapping, UnseenSpaceBehindTheWallsReadsUnknown) {
  he::ScanToTrainingData::Config tc;
  tc.max_range_m = 8.0;
  const he::ScanToTrainingData train(tc);
  he::SparseBhm bhm;
  he::RealTimeHilbertMap::Config rc;
  rc.training = tc;
  he::RealTimeHilbertMap rt(rc);
  for (const auto& s : scans_) {
    bhm.update(train(s).points);
    rt.integrate(s);
  }
  const double behind_m = 2.0 * bhm.config().cutoffRadius() + 3.0 * kRangeNoiseM;
  struct Line {
    double x, y, nx, ny;  // a point on the wall and the outward normal
  };
  const std::vector<Line> lines{{0.0, 2.0, -1, 0}, {0.0, 4.0, -1, 0}, {0.0, 6.0, -1, 0}, {2.0, 0.0, 0, -1},
                                {4.0, 0.0, 0, -1}, {2.0, 8.0, 0, 1},  {4.0, 8.0, 0, 1}};
  std::size_t checked = 0;
  for (const Line& l : lines) {
    double prev = 0.0;
    // From 0.3 m inside the room to 2 m behind the wall, every centimetre.
    for (int k = -30; k <= 200; ++k) {
      const double d = 0.01 * k, x = l.x + d * l.nx, y = l.y + d * l.ny;
      const double p = bhm.predict(x, y).p_occupied;
      if (d > 0.0) {  // behind the wall line (in front of it the wall's own edge is rightly steep)
        EXPECT_LE(std::abs(p - prev), kMaxStepPerCm) << "jump at " << x << "," << y;
        EXPECT_GE(p, 0.5 - kUnknownProbTol) << "behind the wall reads free at " << x << "," << y;
      }
      prev = p;
      if (d > behind_m) {
        EXPECT_NEAR(p, 0.5, kUnknownProbTol) << x << "," << y;
        EXPECT_GE(he::binaryEntropy(p), kUnknownEntropyShare * kLn2) << x << "," << y;
        ++checked;
      }
    }
    // The fused map's cells (0.1 m), judged by their centres.
    const double res = rt.map().config().resolution_m;
    for (int k = 0; k < 20; ++k) {
      const double d = behind_m + 0.5 * res + k * res;
      const he::FusedCell c = rt.map().at(l.x + d * l.nx, l.y + d * l.ny);
      EXPECT_NEAR(c.p_occupied, 0.5, kUnknownProbTol) << l.x + d * l.nx << "," << l.y + d * l.ny;
      EXPECT_GE(c.entropy, kUnknownEntropyShare * kLn2);
    }
  }
  EXPECT_GT(checked, 900u);
  // The room itself was mapped: the walls read occupied, the middle free.
  EXPECT_GT(bhm.predict(0.0, 4.0).p_occupied, 0.8);
  EXPECT_LT(bhm.predict(3.5, 4.0).p_occupied, 0.2);
}
