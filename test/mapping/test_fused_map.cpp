// FusedMap (storage, refresh locality, frontier dynamics, entropy, exports) and RealTimeHilbertMap
// (hull / box / all modes against each other and against the plain BHM) on analytic room worlds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "hilbert_explorer/mapping/fused_map.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "mapping/room_world.h"

namespace he = hilbert_explorer;
using he::kPi;
namespace fs = std::filesystem;
using he::rt_test::RoomWorld;

namespace {

constexpr double kLn2 = 0.69314718055994530942;
// Probabilities are stored as float: values computed from the same double agree to this.
constexpr double kFloatProbTol = 1e-6;
// Hull vs all-hinges mode on a map larger than one scan's hull, default config (no global bias):
// all mode's CG stops earlier (its relative tolerance is taken over every hinge). With a tight CG
// the modes agree exactly (FusedMapPipeline.HullEqualsAllOnALargerMapWithATightCg). With the
// opt-in bias, hull mode also keeps outside the hull the value of a cell's last re-prediction
// while the bias moves (measured about 4e-3 here).
constexpr double kLargeMapProbTol = 1e-2;
// The first repeat of an identical scan must change the map much less than the scan itself did
// (measured 0.30 with the default shifted free points, which reach the walls, whose edge keeps
// sharpening; 0.19 with the strata centres).
constexpr double kRepeatShrink = 0.4;

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

he::FusedMap::CellPredictor constantPredictor(double p, double v) {
  return [p, v](double, double) { return he::BhmPrediction{p, v}; };
}

// p varies smoothly over the plane, covering (0, 1).
he::BhmPrediction wave(double x, double y) {
  return {0.5 + 0.45 * std::sin(1.3 * x) * std::cos(0.7 * y), 1.0 + 0.1 * x * x};
}

he::ConvexRegion square(double x0, double y0, double side) {
  return he::ConvexRegion({{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}});
}

he::RealTimeHilbertMap::Config rtConfig(he::HingeSelectionMode mode, double max_range_m) {
  he::RealTimeHilbertMap::Config c;
  c.selector.mode = mode;
  c.training.max_range_m = max_range_m;
  return c;
}

// A 20 m x 6 m hall with four boxes, swept there and back by a 180-degree, 6 m scanner: much
// larger than one scan's hull.
struct Hall {
  RoomWorld world{20.0, 6.0, {{4, 2, 5, 4}, {9, 0, 10, 2.5}, {13, 3.5, 14.5, 6}, {16, 2, 17, 3}}};
  static constexpr double kRange = 6.0;
  std::vector<he::LaserScan> scans() const {
    std::vector<he::LaserScan> out;
    for (int k = 0; k < 40; ++k) {
      const double x = 1.0 + 18.0 * (k < 20 ? k / 19.0 : (39 - k) / 19.0);
      he::Pose2 p{x, 1.0 + 0.15 * (k % 5) + (k < 20 ? 0.0 : 3.3), k < 20 ? 0.0 : kPi};
      if (std::abs(p.x_m - 4.5) < 0.9 && p.y_m > 1.8 && p.y_m < 4.2) p.y_m = 4.8;  // keep clear of the boxes
      if (std::abs(p.x_m - 9.5) < 0.9 && p.y_m < 2.7) p.y_m = 3.0;
      if (std::abs(p.x_m - 13.7) < 1.2 && p.y_m > 3.3) p.y_m = 2.8;
      if (std::abs(p.x_m - 16.5) < 0.9 && p.y_m > 1.8 && p.y_m < 3.2) p.y_m = 1.2;
      out.push_back(world.scan(p, 181, kPi, kRange));
    }
    return out;
  }
};

// Largest |p_a - p_b| over the cells of `g` that map a predicted; cells it never predicted must be
// exactly unknown (0.5) in b too.
double maxProbDiff(const he::FusedMap& a, const he::FusedMap& b, const he::GridGeometry& g, std::size_t* compared) {
  const he::FusedMapWindow wa = a.window(g), wb = b.window(g);
  double worst = 0.0;
  *compared = 0;
  for (int r = 0; r < g.size_y; ++r) {
    for (int c = 0; c < g.size_x; ++c) {
      if (wa.predicted.at<std::uint8_t>(r, c) == 0) {
        EXPECT_EQ(wb.p_occupied.at<float>(r, c), 0.5f) << "cell " << r << "," << c;
        continue;
      }
      ++*compared;
      worst = std::max(worst, static_cast<double>(std::abs(wa.p_occupied.at<float>(r, c) - wb.p_occupied.at<float>(r, c))));
    }
  }
  return worst;
}

}  // namespace

// ---- FusedMap on its own ------------------------------------------------------------------------------

TEST(FusedMap, ConfigValidationNamesTheField) {
  he::FusedMap::Config c;
  c.resolution_m = 0.0;
  try {
    he::FusedMap m(c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("FusedMap::Config::resolution_m"), std::string::npos) << e.what();
  }
  c = {};
  c.block_size_cells = 0;
  EXPECT_THROW(he::FusedMap{c}, std::invalid_argument);
  he::RealTimeHilbertMap::Config rc;
  rc.map.resolution_m = 0.5;  // coarser than the 0.25 m hinges
  try {
    he::RealTimeHilbertMap m(rc);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("map.resolution_m"), std::string::npos) << e.what();
  }
}

TEST(FusedMap, NeverPredictedCellsReadAsUnknown) {
  he::FusedMap::Config c;
  c.unknown_variance = 7.5;
  he::FusedMap m(c);
  const auto check = [&](const he::FusedCell& cell) {
    EXPECT_EQ(cell.p_occupied, 0.5f);
    EXPECT_FLOAT_EQ(cell.entropy, static_cast<float>(kLn2));
    EXPECT_EQ(cell.variance, 7.5f);
    EXPECT_EQ(cell.frontier_dynamics, 0.0f);
    EXPECT_FALSE(cell.predicted);
  };
  check(m.at(1.0, 2.0));                      // no block at all
  EXPECT_EQ(m.allocate(square(0.0, 0.0, 1.0)), 1u);
  EXPECT_EQ(m.numBlocks(), 1u);
  check(m.at(0.55, 0.55));                    // allocated, never predicted
  check(m.at(3.0, 3.0));                      // same block, outside the region
  EXPECT_EQ(m.numPredictedCells(), 0u);
  check(m.at(NAN, 0.0));
}

TEST(FusedMap, EntropyPeaksAtOneHalf) {
  double best_p = -1.0, best_h = -1.0;
  for (int k = 0; k <= 1000; ++k) {
    const double p = k / 1000.0;
    const double h = he::binaryEntropy(p);
    EXPECT_NEAR(h, he::binaryEntropy(1.0 - p), 1e-12);
    if (h > best_h) {
      best_h = h;
      best_p = p;
    }
  }
  EXPECT_DOUBLE_EQ(best_p, 0.5);
  EXPECT_DOUBLE_EQ(best_h, kLn2);
  EXPECT_EQ(he::binaryEntropy(0.0), 0.0);
  EXPECT_EQ(he::binaryEntropy(1.0), 0.0);
  // The stored layer is H of the stored p, and its maximum sits where p is closest to 0.5.
  he::FusedMap m;
  m.refresh(square(-2.0, -2.0, 4.0), wave);
  const he::FusedMapWindow w = m.window(m.cellWindow(-2.0, -2.0, 2.0, 2.0));
  double max_h = -1.0, p_at_max = 0.0, closest = 1.0;
  for (int r = 0; r < w.geometry.size_y; ++r) {
    for (int c = 0; c < w.geometry.size_x; ++c) {
      if (w.predicted.at<std::uint8_t>(r, c) == 0) continue;
      const float p = w.p_occupied.at<float>(r, c), h = w.entropy.at<float>(r, c);
      EXPECT_NEAR(h, he::binaryEntropy(p), kFloatProbTol);
      closest = std::min(closest, std::abs(p - 0.5));
      if (h > max_h) {
        max_h = h;
        p_at_max = p;
      }
    }
  }
  EXPECT_NEAR(std::abs(p_at_max - 0.5), closest, kFloatProbTol);
  EXPECT_LE(max_h, kLn2 + kFloatProbTol);
}

TEST(FusedMap, RefreshRewritesOnlyCellsInsideTheRegion) {
  he::FusedMap m;
  m.refresh(square(-3.0, -3.0, 6.0), wave);
  const he::GridGeometry g = m.cellWindow(-4.0, -4.0, 4.0, 4.0);
  const he::FusedMapWindow before = m.window(g);
  // A triangle inside the square, predicted with something else (vertices off the cell grid, so
  // that no cell centre falls on an edge, where round-off decides).
  const he::ConvexRegion tri({{-1.0123, -1.5071}, {2.2037, -0.3011}, {0.1049, 2.4017}});
  const auto st = m.refresh(tri, constantPredictor(0.9, 0.25));
  const he::FusedMapWindow after = m.window(g);
  std::size_t in = 0, out = 0;
  for (int r = 0; r < g.size_y; ++r) {
    for (int c = 0; c < g.size_x; ++c) {
      const double x = g.cellCentreX(c), y = g.cellCentreY(r);
      if (tri.contains(x, y)) {
        ++in;
        EXPECT_EQ(after.p_occupied.at<float>(r, c), 0.9f);
        EXPECT_EQ(after.variance.at<float>(r, c), 0.25f);
        EXPECT_FLOAT_EQ(after.frontier_dynamics.at<float>(r, c),
                        std::abs(0.9f - before.p_occupied.at<float>(r, c)));
      } else {
        ++out;
        EXPECT_TRUE(sameBits(after.p_occupied.at<float>(r, c), before.p_occupied.at<float>(r, c)));
        EXPECT_TRUE(sameBits(after.variance.at<float>(r, c), before.variance.at<float>(r, c)));
        EXPECT_TRUE(sameBits(after.entropy.at<float>(r, c), before.entropy.at<float>(r, c)));
        EXPECT_EQ(after.predicted.at<std::uint8_t>(r, c), before.predicted.at<std::uint8_t>(r, c));
        EXPECT_EQ(after.frontier_dynamics.at<float>(r, c), 0.0f);  // per step: 0 outside the region
      }
    }
  }
  EXPECT_EQ(st.cells, in);
  EXPECT_GT(in, 300u);
  EXPECT_GT(out, in);
  EXPECT_EQ(m.step(), 2u);
}

TEST(FusedMap, FrontierDynamicsArePerStep) {
  he::FusedMap m;
  const auto a = square(0.0, 0.0, 1.0), b = square(5.0, 5.0, 1.0);
  m.refresh(a, constantPredictor(0.8, 1.0));
  EXPECT_FLOAT_EQ(m.at(0.5, 0.5).frontier_dynamics, 0.3f);  // first sight: from the unknown 0.5
  m.refresh(a, constantPredictor(0.7, 1.0));
  EXPECT_NEAR(m.at(0.5, 0.5).frontier_dynamics, 0.1, kFloatProbTol);
  m.refresh(a, constantPredictor(0.7, 1.0));  // the same map again: no change at all
  EXPECT_EQ(m.at(0.5, 0.5).frontier_dynamics, 0.0f);
  m.refresh(a, constantPredictor(0.2, 1.0));
  m.refresh(b, constantPredictor(0.9, 1.0));  // a later step elsewhere: a's dynamics read 0
  EXPECT_EQ(m.at(0.5, 0.5).frontier_dynamics, 0.0f);
  EXPECT_FLOAT_EQ(m.at(0.5, 0.5).p_occupied, 0.2f);
  EXPECT_FLOAT_EQ(m.at(5.5, 5.5).frontier_dynamics, 0.4f);
}

TEST(FusedMap, BlocksGrowWithTheExploredAreaNotItsBoundingBox) {
  he::FusedMap m;  // 0.1 m cells, 32-cell (3.2 m) blocks
  m.refresh(square(0.1, 0.1, 1.0), constantPredictor(0.3, 1.0));
  EXPECT_EQ(m.numBlocks(), 1u);
  m.refresh(square(1000.1, -505.0, 1.0), constantPredictor(0.3, 1.0));
  EXPECT_EQ(m.numBlocks(), 2u);  // a bounding-box grid would need ~ 300 x 150 blocks
  EXPECT_EQ(m.numCells(), 2u * 32u * 32u);
  EXPECT_LT(m.memoryBytes(), 100000u);
  const he::GridGeometry e = m.extent();
  EXPECT_LE(e.origin_x_m, 0.1);
  EXPECT_GE(e.origin_x_m + e.size_x * e.resolution_m, 1001.1);
}

TEST(FusedMap, WindowsAreCopiesOfTheCells) {
  he::FusedMap m;
  m.refresh(square(-1.0, -1.0, 3.0), wave);
  const he::GridGeometry g = m.cellWindow(-1.5, -1.5, 2.5, 2.5);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.1);
  he::FusedMapWindow w = m.window(g);
  for (int r = 0; r < g.size_y; r += 3) {
    for (int c = 0; c < g.size_x; c += 3) {
      const he::FusedCell cell = m.at(g.cellCentreX(c), g.cellCentreY(r));
      EXPECT_TRUE(sameBits(cell.p_occupied, w.p_occupied.at<float>(r, c)));
      EXPECT_TRUE(sameBits(cell.entropy, w.entropy.at<float>(r, c)));
    }
  }
  w.p_occupied.setTo(0.0f);  // a copy: the map is unchanged
  EXPECT_NE(m.at(0.0, 0.0).p_occupied, 0.0f);
  // The cell (r, c) of the window is map cell (origin / res + c), centred like the GridGeometry says.
  EXPECT_NEAR(m.at(g.cellCentreX(7), g.cellCentreY(9)).p_occupied, wave(g.cellCentreX(7), g.cellCentreY(9)).p_occupied,
              kFloatProbTol);
}

// The block-copy path of window() (a window on the map's own lattice) against at() on every cell:
// several blocks, negative cells, cells outside every block, a block whose frontier dynamics are
// of an older step, and windows sticking out of the map on every side.
TEST(FusedMap, AlignedWindowsEqualCellByCellLookups) {
  he::FusedMap m;
  m.refresh(square(-4.0, -3.5, 3.0), wave);
  m.refresh(square(1.1, 0.2, 2.0), constantPredictor(0.2, 0.3));  // the first region's dynamics now stale
  const he::GridGeometry aligned = m.cellWindow(-6.0, -5.0, 4.5, 3.3);
  he::GridGeometry unaligned = aligned;
  unaligned.origin_x_m += 0.5 * unaligned.resolution_m;  // same cells, sampled through at()
  for (const he::GridGeometry& g : {aligned, m.extent(), m.cellWindow(0.0, 0.0, 0.05, 0.05)}) {
    const he::FusedMapWindow w = m.window(g);
    for (int r = 0; r < g.size_y; ++r) {
      for (int c = 0; c < g.size_x; ++c) {
        const he::FusedCell cell = m.at(g.cellCentreX(c), g.cellCentreY(r));
        ASSERT_TRUE(sameBits(cell.p_occupied, w.p_occupied.at<float>(r, c))) << r << " " << c;
        ASSERT_TRUE(sameBits(cell.variance, w.variance.at<float>(r, c)));
        ASSERT_TRUE(sameBits(cell.entropy, w.entropy.at<float>(r, c)));
        ASSERT_TRUE(sameBits(cell.frontier_dynamics, w.frontier_dynamics.at<float>(r, c)));
        ASSERT_EQ(cell.predicted ? 1 : 0, w.predicted.at<std::uint8_t>(r, c));
      }
    }
  }
  // The unaligned window samples at() at shifted centres: still the cell containing each centre.
  const he::FusedMapWindow wu = m.window(unaligned);
  const he::FusedCell probe = m.at(unaligned.cellCentreX(20), unaligned.cellCentreY(15));
  EXPECT_TRUE(sameBits(probe.p_occupied, wu.p_occupied.at<float>(15, 20)));
}

TEST(FusedMap, OccupancyGridConversion) {
  he::FusedMapWindow w;
  w.geometry.size_x = 6;
  w.geometry.size_y = 1;
  w.p_occupied = (cv::Mat_<float>(1, 6) << 0.0f, 0.1f, 0.5f, 0.7f, 1.0f, 0.3f);
  w.variance = (cv::Mat_<float>(1, 6) << 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 9.0f);
  w.predicted = (cv::Mat_<std::uint8_t>(1, 6) << 1, 1, 1, 1, 1, 1);
  he::OccupancyGrid g = he::toOccupancyGrid(w);
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{0, 10, -1, 70, 100, 30}));  // exactly 0.5: no data reached it
  w.predicted.at<std::uint8_t>(0, 1) = 0;
  he::OccupancyGridConfig c;
  c.max_known_variance = 5.0;
  g = he::toOccupancyGrid(w, c);
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{0, -1, -1, 70, 100, -1}));
  c = {};
  c.trinary = true;
  g = he::toOccupancyGrid(w, c);
  EXPECT_EQ(g.data, (std::vector<std::int8_t>{0, -1, -1, 100, 100, -1}));
  c.free_threshold = 0.8;  // >= occupied_threshold
  EXPECT_THROW(he::toOccupancyGrid(w, c), std::invalid_argument);
  w.variance = cv::Mat_<float>(1, 5);
  EXPECT_THROW(he::toOccupancyGrid(w), std::invalid_argument);
  // From a map: row 0 = lowest y, unknown cells -1.
  he::FusedMap m;
  m.refresh(square(0.0, 0.0, 0.5), constantPredictor(0.8, 1.0));
  const he::OccupancyGrid r = m.toOccupancyGrid(m.cellWindow(0.0, 0.0, 0.95, 0.95));
  ASSERT_EQ(r.data.size(), 100u);
  EXPECT_EQ(r.data[0], 80);
  EXPECT_EQ(r.data[99], -1);
}


// ---- RealTimeHilbertMap ---------------------------------------------------------------------------------

TEST(FusedMapPipeline, HullModePosteriorIsBitIdenticalToTheUnrestrictedUpdate) {
  const Hall hall;
  const auto scans = hall.scans();
  he::RealTimeHilbertMap rt(rtConfig(he::HingeSelectionMode::kHull, Hall::kRange));
  he::RealTimeHilbertMap box(rtConfig(he::HingeSelectionMode::kBox, Hall::kRange));
  he::SparseBhm plain;
  const he::ScanToTrainingData to_points(rt.config().training);
  for (std::size_t k = 0; k < 15; ++k) {
    rt.integrate(scans[k]);
    box.integrate(scans[k]);
    plain.update(to_points(scans[k]).points);
  }
  ASSERT_EQ(rt.bhm().numHinges(), plain.numHinges());
  std::size_t compared = 0;
  for (const he::SparseBhm* other : std::vector<const he::SparseBhm*>{&plain, &box.bhm()}) {
    rt.bhm().forEachHinge([&](const he::HingeIndex& h, double mean, double var) {
      double m2 = 0, v2 = 0;
      ASSERT_TRUE(other->hingePosterior(h, &m2, &v2));
      EXPECT_EQ(std::memcmp(&mean, &m2, sizeof(double)), 0) << h.i << "," << h.j;
      EXPECT_EQ(std::memcmp(&var, &v2, sizeof(double)), 0) << h.i << "," << h.j;
      ++compared;
    });
    EXPECT_EQ(rt.bhm().biasMean(), other->biasMean());
    EXPECT_EQ(rt.bhm().biasVariance(), other->biasVariance());
  }
  EXPECT_GT(compared, 1000u);
}

TEST(FusedMapPipeline, HullEqualsAllOnASmallMap) {
  // A bare 3 m room, 360-degree scans: every scan's hull covers the whole room, so hull mode
  // re-predicts every cell the data informs, like all mode.
  const RoomWorld room(3.0, 3.0);
  he::RealTimeHilbertMap hull(rtConfig(he::HingeSelectionMode::kHull, 10.0));
  he::RealTimeHilbertMap all(rtConfig(he::HingeSelectionMode::kAll, 10.0));
  const std::vector<he::Pose2> poses{{1.0, 1.5, 0.0}, {1.4, 2.2, 1.0}, {0.8, 0.7, 2.0}, {2.2, 2.0, -1.0}, {1.2, 1.2, 0.5}};
  for (const auto& p : poses) {
    const he::LaserScan s = room.scan(p, 720, 2.0 * kPi, 10.0);
    const auto sh = hull.integrate(s);
    const auto sa = all.integrate(s);
    EXPECT_LT(sh.repredicted_cells, sa.repredicted_cells);  // all mode re-predicts whole blocks
    std::size_t compared = 0;
    EXPECT_LE(maxProbDiff(hull.map(), all.map(), hull.map().cellWindow(-2.0, -2.0, 5.0, 5.0), &compared),
              kFloatProbTol);
    EXPECT_GT(compared, 1500u);
  }
}

TEST(FusedMapPipeline, HullStaysCloseToAllOnALargerMap) {
  const Hall hall;
  for (const bool bias : {false, true}) {
  auto hc = rtConfig(he::HingeSelectionMode::kHull, Hall::kRange);
  hc.bhm.use_bias = bias;
  auto ac = hc;
  ac.selector.mode = he::HingeSelectionMode::kAll;
  he::RealTimeHilbertMap hull(hc);
  he::RealTimeHilbertMap all(ac);
  std::size_t cells_hull = 0, cells_all = 0;
  for (const auto& s : hall.scans()) {
    cells_hull += hull.integrate(s).repredicted_cells;
    cells_all += all.integrate(s).repredicted_cells;
  }
  std::size_t compared = 0;
  const double d = maxProbDiff(hull.map(), all.map(), hull.map().cellWindow(-2.0, -2.0, 22.0, 8.0), &compared);
  EXPECT_LE(d, kLargeMapProbTol) << "bias " << bias;
  EXPECT_GT(compared, 13000u);
  EXPECT_LT(3 * cells_hull, cells_all);  // and it did much less work
  }
}

TEST(FusedMapPipeline, HullEqualsAllOnALargerMapWithATightCg) {
  // Without the global bias weight (the default) nothing outside the hull can change, and with a
  // tight CG both modes solve the same system: the re-prediction region then provably suffices.
  const Hall hall;
  auto c = rtConfig(he::HingeSelectionMode::kHull, Hall::kRange);
  c.bhm.cg_relative_tolerance = 1e-13;
  c.bhm.cg_max_iterations = 500;
  he::RealTimeHilbertMap hull(c);
  c.selector.mode = he::HingeSelectionMode::kAll;
  he::RealTimeHilbertMap all(c);
  for (const auto& s : hall.scans()) {
    hull.integrate(s);
    all.integrate(s);
  }
  std::size_t compared = 0;
  EXPECT_LE(maxProbDiff(hull.map(), all.map(), hull.map().cellWindow(-2.0, -2.0, 22.0, 8.0), &compared), kFloatProbTol);
  EXPECT_GT(compared, 13000u);
}

TEST(FusedMapPipeline, FusedMapEqualsAFreshPrediction) {
  const Hall hall;
  const auto c = rtConfig(he::HingeSelectionMode::kHull, Hall::kRange);  // default: no global bias
  he::RealTimeHilbertMap rt(c);
  const auto scans = hall.scans();
  for (std::size_t k = 0; k < scans.size(); k += 3) {
    rt.integrate(scans[k]);
    const he::GridGeometry g = rt.map().cellWindow(-1.5, -1.5, 21.5, 7.5);
    const he::FusedMapWindow w = rt.map().window(g);
    const he::GridPrediction fresh = rt.bhm().predictGrid(g);
    for (int r = 0; r < g.size_y; ++r) {
      for (int col = 0; col < g.size_x; ++col) {
        const float f = fresh.p_occupied.at<float>(r, col);
        if (w.predicted.at<std::uint8_t>(r, col) != 0) {
          ASSERT_NEAR(w.p_occupied.at<float>(r, col), f, kFloatProbTol) << "scan " << k << " cell " << r << "," << col;
        } else {
          ASSERT_EQ(f, 0.5f) << "a cell with data was never re-predicted: scan " << k << " cell " << r << "," << col;
        }
      }
    }
  }
}

// refresh(region, bhm) goes block by block through SparseBhm::predictBlock; it must store what the
// per-cell reference refresh(region, predict) stores, in every product (float storage: equal up
// to the round-off of another summation order). Also refreshAll.
TEST(FusedMapPipeline, BlockRefreshEqualsThePerCellReference) {
  const Hall hall;
  he::RealTimeHilbertMap rt(rtConfig(he::HingeSelectionMode::kHull, Hall::kRange));
  const auto scans = hall.scans();
  for (std::size_t k = 0; k < 20; ++k) rt.integrate(scans[k]);
  const he::SparseBhm& bhm = rt.bhm();
  const auto region = rt.lastSelection().reprediction_region;
  const he::ConvexRegion everything({{-1.5, -1.5}, {21.5, -1.5}, {21.5, 7.5}, {-1.5, 7.5}});
  for (const he::ConvexRegion* r : {&region, &everything}) {
    he::FusedMap fast, slow;
    fast.refresh(square(14.0, 1.0, 2.0), constantPredictor(0.3, 2.0));  // some history for the dynamics
    slow.refresh(square(14.0, 1.0, 2.0), constantPredictor(0.3, 2.0));
    const auto sf = fast.refresh(*r, bhm);
    const auto ss = slow.refresh(*r, [&bhm](double x, double y) { return bhm.predict(x, y); });
    EXPECT_EQ(sf.cells, ss.cells);
    EXPECT_EQ(sf.new_blocks, ss.new_blocks);
    EXPECT_NEAR(sf.max_change, ss.max_change, kFloatProbTol);
    for (int pass = 0; pass < 2; ++pass) {
      const he::GridGeometry g = slow.extent();
      const he::FusedMapWindow a = fast.window(g), b = slow.window(g);
      EXPECT_EQ(cv::norm(a.predicted, b.predicted, cv::NORM_INF), 0.0);
      EXPECT_LE(cv::norm(a.p_occupied, b.p_occupied, cv::NORM_INF), kFloatProbTol);
      EXPECT_LE(cv::norm(a.entropy, b.entropy, cv::NORM_INF), kFloatProbTol);
      EXPECT_LE(cv::norm(a.frontier_dynamics, b.frontier_dynamics, cv::NORM_INF), kFloatProbTol);
      EXPECT_LE(cv::norm(a.variance, b.variance, cv::NORM_INF | cv::NORM_RELATIVE), kFloatProbTol);
      EXPECT_GT(cv::countNonZero(a.predicted), 1800);
      fast.refreshAll(bhm);
      slow.refreshAll([&bhm](double x, double y) { return bhm.predict(x, y); });
    }
  }
}

TEST(FusedMapPipeline, CellsOutsideTheRegionAreBitIdentical) {
  const Hall hall;
  he::RealTimeHilbertMap rt(rtConfig(he::HingeSelectionMode::kHull, Hall::kRange));
  const auto scans = hall.scans();
  for (std::size_t k = 0; k < 12; ++k) rt.integrate(scans[k]);
  const he::GridGeometry g = rt.map().cellWindow(-2.0, -2.0, 22.0, 8.0);
  const he::FusedMapWindow before = rt.map().window(g);
  rt.integrate(scans[25]);  // the way back: overlaps part of the map
  const he::FusedMapWindow after = rt.map().window(g);
  const he::ConvexRegion& region = rt.lastSelection().reprediction_region;
  std::size_t outside = 0, inside_changed = 0;
  for (int r = 0; r < g.size_y; ++r) {
    for (int c = 0; c < g.size_x; ++c) {
      if (region.contains(g.cellCentreX(c), g.cellCentreY(r))) {
        inside_changed += after.p_occupied.at<float>(r, c) != before.p_occupied.at<float>(r, c) ? 1 : 0;
        continue;
      }
      ++outside;
      ASSERT_TRUE(sameBits(after.p_occupied.at<float>(r, c), before.p_occupied.at<float>(r, c)));
      ASSERT_TRUE(sameBits(after.variance.at<float>(r, c), before.variance.at<float>(r, c)));
      ASSERT_TRUE(sameBits(after.entropy.at<float>(r, c), before.entropy.at<float>(r, c)));
      ASSERT_EQ(after.frontier_dynamics.at<float>(r, c), 0.0f);
    }
  }
  EXPECT_GT(outside, 10000u);
  EXPECT_GT(inside_changed, 1000u);
}

TEST(FusedMapPipeline, FrontierDynamicsOfRepeatedAndEmptyScans) {
  const RoomWorld room(6.0, 4.0, {{3.0, 1.0, 4.0, 2.0}});
  for (const auto mode : {he::HingeSelectionMode::kHull, he::HingeSelectionMode::kAll}) {
    he::RealTimeHilbertMap rt(rtConfig(mode, 8.0));
    const he::LaserScan s = room.scan({1.5, 2.0, 0.3}, 181, kPi, 8.0);
    std::vector<double> fd;
    for (int k = 0; k < 6; ++k) fd.push_back(rt.integrate(s).max_frontier_dynamics);
    // A Bayesian map is not idempotent: a repeated scan adds evidence, so the map still firms up,
    // but by less and less; the first sight is what stands out.
    EXPECT_GT(fd[0], 0.4);
    EXPECT_LT(fd[1], kRepeatShrink * fd[0]);
    for (std::size_t k = 2; k < fd.size(); ++k) EXPECT_LT(fd[k], fd[k - 1]);
    // A scan that changes nothing (no points: the BHM is untouched) has zero dynamics everywhere,
    // even where all mode re-predicts, and leaves the map bit-identical.
    const he::GridGeometry g = rt.map().cellWindow(-1.0, -1.0, 7.0, 5.0);
    const he::FusedMapWindow before = rt.map().window(g);
    const auto st = rt.integrate(std::vector<he::LabelledPoint>{}, {1.5, 2.0});
    EXPECT_EQ(st.max_frontier_dynamics, 0.0);
    const he::FusedMapWindow after = rt.map().window(g);
    EXPECT_EQ(cv::countNonZero(after.frontier_dynamics), 0);
    EXPECT_EQ(cv::norm(after.p_occupied, before.p_occupied, cv::NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(after.variance, before.variance, cv::NORM_INF), 0.0);
  }
}

TEST(FusedMapPipeline, StatsAndDegenerateInput) {
  he::RealTimeHilbertMap rt(rtConfig(he::HingeSelectionMode::kHull, 8.0));
  const RoomWorld room(6.0, 4.0);
  const auto st = rt.integrate(room.scan({2.0, 2.0, 0.0}, 181, kPi, 8.0));
  EXPECT_GT(st.points, 100u);
  EXPECT_EQ(st.hull_points, st.points);
  EXPECT_GT(st.selected_hinges, 100u);
  EXPECT_GT(st.active_hinges, 100u);
  EXPECT_GT(st.repredicted_cells, 1000u);
  EXPECT_GT(st.region_area_m2, 10.0);
  EXPECT_GE(st.totalMs(), 0.0);
  EXPECT_GT(rt.memoryBytes(), rt.bhm().memoryBytes());
  // One point: a small disc of the map changes.
  const auto one = rt.integrate(std::vector<he::LabelledPoint>{{1.0, 1.0, true}}, {0.0, 0.0});
  EXPECT_GT(one.repredicted_cells, 50u);
  EXPECT_LT(one.repredicted_cells, 800u);
  const std::size_t scans = rt.bhm().scansIntegrated();
  EXPECT_THROW(rt.integrate(std::vector<he::LabelledPoint>{{1.0, NAN, true}}, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(rt.bhm().scansIntegrated(), scans);  // nothing changed
  // Unknown cells read the BHM's prior predictive variance.
  const he::FusedCell far = rt.map().at(500.0, 500.0);
  EXPECT_FLOAT_EQ(far.variance, static_cast<float>(he::SparseBhm(rt.config().bhm).predict(0.0, 0.0).variance));
}

// Found in review: coordinates the BHM accepts but the fused map cannot index made integrate()
// update the BHM and then throw, leaving the two inconsistent; far points reached an int cast.
TEST(RealTimeHilbertMap, OutOfReachScansChangeNothing) {
  he::RealTimeHilbertMap rt;
  const std::vector<he::LabelledPoint> far = {{1.2e8, 0.0, true}, {1.2e8 - 1.0, 0.0, false}};
  EXPECT_THROW(rt.integrate(far, {1.2e8 - 2.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(rt.bhm().scansIntegrated(), 0u);
  EXPECT_EQ(rt.bhm().numUpdatedHinges(), 0u);
  EXPECT_EQ(rt.map().numPredictedCells(), 0u);
  const std::vector<he::LabelledPoint> beyond = {{1e12, 0.0, true}};
  EXPECT_THROW(rt.integrate(beyond, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(rt.bhm().scansIntegrated(), 0u);
  // A normal scan still works afterwards.
  rt.integrate({{1.0, 0.0, true}, {0.5, 0.0, false}}, {0.0, 0.0});
  EXPECT_EQ(rt.bhm().scansIntegrated(), 1u);
  EXPECT_GT(rt.map().numPredictedCells(), 0u);
}
