// MapView (cell classes, the exact disc check against a brute-force oracle), the frontier-dynamics
// memory, and frontier detection, on worlds scanned by the simulated laser.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;
using he::explore_test::Rect;
using he::explore_test::scannedMap;

namespace {

constexpr std::uint64_t kSeed = 7;
constexpr int kOracleSamples = 4000;
constexpr float kFloatTol = 1e-6f;

// An 8 m x 6 m room (walls 0.3 m thick) scanned from two poses.
struct ClosedRoom : ::testing::Test {
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(8.6, 6.6, {{0.3, 0.3, 8.3, 6.3}});
  he::RealTimeHilbertMap map = scannedMap(*world, {{2.5, 3.3, 0.0}, {6.0, 3.3, 1.0}});
  he::MapView view{map.map(), nullptr, he::MapViewConfig()};
};

TEST_F(ClosedRoom, ClassesFollowTheGroundTruth) {
  // Well inside the room: free; on the walls: occupied (or the uncertain band); far outside: unknown.
  for (const he::Point2 p : {he::Point2{1.0, 1.0}, {4.0, 3.0}, {7.5, 5.5}, {4.0, 0.8}}) {
    EXPECT_EQ(view.classAt(p), he::CellClass::kFree) << p.x_m << " " << p.y_m;
  }
  for (const he::Point2 p : {he::Point2{4.0, 0.25}, {0.25, 3.0}, {8.35, 3.0}}) {
    const he::CellClass c = view.classAt(p);
    EXPECT_TRUE(c == he::CellClass::kOccupied || c == he::CellClass::kUncertain) << p.x_m << " " << p.y_m;
  }
  EXPECT_EQ(view.classAt({-3.0, 3.0}), he::CellClass::kUnknown);  // outside the view
  EXPECT_GT(view.countOf(he::CellClass::kFree), 3000u);           // most of the 48 m^2 room
  // A closed, fully scanned room has no frontier: its walls make none.
  EXPECT_TRUE(he::detectFrontiers(view).frontiers.empty());
}

// An obstacle mark (a point of seen_obstacles) makes the cells within the wall band of its cell
// occupied, whatever the map says, and no others (map_view.cpp: a mark is a hit on something of
// unknown extent); with no band, its own cell only.
TEST_F(ClosedRoom, AnObstacleMarkBlocksItsWallBand) {
  const he::Point2 mark{4.05, 3.05};
  const he::MapViewConfig config;
  const he::MapView marked(map.map(), nullptr, config, 1.0, {mark});
  const he::GridGeometry& g = marked.geometry();
  const int mx = g.cellX(mark.x_m), my = g.cellY(mark.y_m);
  const auto band = he::footprintOffsets(g.resolution_m, config.wall_band_m + 0.5 * g.resolution_m);
  const auto inBand = [&](int ix, int iy) {
    return std::any_of(band.begin(), band.end(), [&](const std::pair<int, int>& o) { return ix == mx + o.first && iy == my + o.second; });
  };
  std::size_t changed = 0;
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const auto a = view.classes().at<std::uint8_t>(iy, ix), b = marked.classes().at<std::uint8_t>(iy, ix);
      if (inBand(ix, iy)) {
        EXPECT_EQ(b, static_cast<std::uint8_t>(he::CellClass::kOccupied)) << "cell " << ix << ", " << iy;
      } else if (a != b) {
        ++changed;
      }
    }
  }
  EXPECT_EQ(changed, 0u) << "cells beyond the mark's band changed class";
  EXPECT_EQ(marked.classAt({mark.x_m + config.wall_band_m + 0.15, mark.y_m}), he::CellClass::kFree);
  he::MapViewConfig no_band;
  no_band.wall_band_m = 0.0;
  const he::MapView single(map.map(), nullptr, no_band, 1.0, {mark});
  EXPECT_EQ(single.classAt(mark), he::CellClass::kOccupied);
  EXPECT_EQ(single.classAt({mark.x_m + 0.1, mark.y_m}), he::CellClass::kFree);
}

TEST_F(ClosedRoom, DiscCheckEqualsTheBruteForceOracle) {
  const he::GridGeometry& g = view.geometry();
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> ux(g.origin_x_m - 0.5, g.origin_x_m + g.widthM() + 0.5);
  std::uniform_real_distribution<double> uy(g.origin_y_m - 0.5, g.origin_y_m + g.heightM() + 0.5);
  std::size_t safe = 0;
  for (const double r : {0.05, 0.2, 0.3, 0.55}) {
    for (int k = 0; k < kOracleSamples; ++k) {
      const he::Point2 c{ux(rng), uy(rng)};
      const bool oracle = !he::diskCollides(view.blockedMask(), c, r);
      ASSERT_EQ(view.isSafe(c, r), oracle) << c.x_m << " " << c.y_m << " r " << r;
      safe += oracle ? 1 : 0;
    }
  }
  EXPECT_GT(safe, 1000u);  // both answers are exercised
}

// castRay on the estimated map against a dense-sampling oracle: the first occupied cell met when
// walking the ray in steps much finer than a cell (the entry distance agrees within a step).
TEST_F(ClosedRoom, CastRayMeetsTheFirstOccupiedCellAsDenseSamplingDoes) {
  constexpr double kStepM = 1e-3;
  constexpr double kRangeM = 6.0;
  const he::GridGeometry& g = view.geometry();
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> ux(1.0, 7.6), uy(1.0, 5.6), ua(-he::kPi, he::kPi);
  std::size_t hits = 0;
  for (int k = 0; k < 300; ++k) {
    const he::Point2 o{ux(rng), uy(rng)};
    const double a = ua(rng);
    std::optional<double> oracle;
    for (double t = 0.0; t <= kRangeM; t += kStepM) {
      const he::Point2 q{o.x_m + t * std::cos(a), o.y_m + t * std::sin(a)};
      const int ix = g.cellX(q.x_m), iy = g.cellY(q.y_m);
      if (!g.contains(ix, iy)) break;
      if (view.classes().at<std::uint8_t>(iy, ix) == static_cast<std::uint8_t>(he::CellClass::kOccupied)) {
        oracle = t;
        break;
      }
    }
    const std::optional<double> got = view.castRay(o, a, kRangeM);
    ASSERT_EQ(got.has_value(), oracle.has_value()) << o.x_m << " " << o.y_m << " a " << a;
    if (got) {
      EXPECT_NEAR(*got, *oracle, kStepM) << o.x_m << " " << o.y_m << " a " << a;
      ++hits;
    }
  }
  EXPECT_GT(hits, 200u);  // from inside a closed room within 6 m most rays meet a wall
  EXPECT_EQ(view.castRay({4.0, 3.0}, 0.0, 1.0), std::nullopt);  // open floor within 1 m
  EXPECT_THROW(view.castRay({4.0, 3.0}, std::nan(""), 1.0), std::invalid_argument);
  EXPECT_THROW(view.castRay({4.0, 3.0}, 0.0, -1.0), std::invalid_argument);
}

TEST(MapView, AnOpeningMakesOneFrontierAndWallsNone) {
  // A room with a 1.5 m door in its east wall to a corridor the laser cannot see round.
  const auto world = paintWorld(14.0, 8.0, {{0.3, 0.3, 6.0, 7.7}, {6.0, 3.0, 6.4, 4.5}, {6.4, 0.3, 7.8, 7.7}});
  const he::RealTimeHilbertMap map = scannedMap(*world, {{2.0, 4.0, 0.0}});
  const he::MapView view(map.map(), nullptr, he::MapViewConfig());
  const he::FrontierSet f = he::detectFrontiers(view);
  ASSERT_GE(f.frontiers.size(), 1u);
  // Every frontier lies at or beyond the door (x >= 5.5): the room's own walls make none.
  const he::GridGeometry& g = view.geometry();
  for (const he::Frontier& fr : f.frontiers) {
    for (const std::int32_t c : fr.cells) EXPECT_GE(g.cellCentreX(c % g.size_x), 5.5);
    EXPECT_GE(fr.size_m, he::FrontierConfig().min_size_m);
    EXPECT_EQ(f.labels.at<int>(fr.cells.front() / g.size_x, fr.cells.front() % g.size_x), fr.id);
  }
}

TEST(FrontierDynamicsMemory, DecaysAndTakesTheMaximum) {
  he::FusedMap map;
  const he::ConvexRegion a({{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}});
  const he::ConvexRegion b({{3.0, 0.0}, {4.0, 0.0}, {4.0, 1.0}, {3.0, 1.0}});
  constexpr double kDecay = 0.5;
  he::FrontierDynamicsMemory mem(map.config(), kDecay);
  map.refresh(a, [](double, double) { return he::BhmPrediction{0.1, 1.0}; });  // |0.1 - 0.5| = 0.4 at a
  mem.update(map, a);
  map.refresh(b, [](double, double) { return he::BhmPrediction{0.2, 1.0}; });  // 0.3 at b
  mem.update(map, b);
  const he::GridGeometry g = map.cellWindow(-1.0, -1.0, 5.0, 2.0);
  const cv::Mat w = mem.window(g);
  const auto at = [&](double x, double y) { return w.at<float>(g.cellY(y), g.cellX(x)); };
  EXPECT_NEAR(at(0.5, 0.5), 0.4 * kDecay, kFloatTol);  // one scan old
  EXPECT_NEAR(at(3.5, 0.5), 0.3, kFloatTol);           // this scan's
  EXPECT_EQ(at(2.0, 0.5), 0.0f);                        // never changed
  // A second, smaller change at a: the memory keeps the larger decayed value.
  map.refresh(a, [](double, double) { return he::BhmPrediction{0.15, 1.0}; });  // change 0.05
  mem.update(map, a);
  EXPECT_NEAR(mem.window(g).at<float>(g.cellY(0.5), g.cellX(0.5)), 0.4 * kDecay * kDecay, kFloatTol);
}

TEST(MapViewConfig, BadFieldsAreNamed) {
  he::MapViewConfig c;
  c.free_max_p = 0.7;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.robot_radius_m = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("MapViewConfig::robot_radius_m"), std::string::npos);
  }
}

}  // namespace
