// The explore_lite port (explore_lite.h). The frontier search against a brute-force oracle on
// random class grids (which clusters it finds, their cells, size and the centroid quirk), the
// quirks one by one on hand-made grids, and the planner's loop (timer ticks, same goal, progress
// timeout, abort, stop for good) on a corridor scanned from one end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/explore_lite.h"
#include "hilbert_explorer/explore/frontiers.h"

namespace he = hilbert_explorer;
using he::CellClass;
using he::explore_test::paintWorld;
using he::explore_test::scannedMap;

namespace {

constexpr double kTolM = 1e-9;

cv::Mat grid(int sx, int sy, CellClass fill) { return cv::Mat(sy, sx, CV_8U, cv::Scalar(static_cast<int>(fill))); }
void set(cv::Mat& m, int x, int y, CellClass c) { m.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(c); }
CellClass at(const cv::Mat& m, int x, int y) { return static_cast<CellClass>(m.at<std::uint8_t>(y, x)); }

// Oracle: the 8-connected components of frontier cells (unknown, with a free 4-neighbour) that
// touch, through a 4-neighbour, a free cell 4-connected to `start` through free cells.
std::vector<std::set<std::int32_t>> oracle(const cv::Mat& cls, const he::GridGeometry& g, int sx0, int sy0) {
  const int sx = g.size_x, sy = g.size_y;
  const auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < sx && y < sy; };
  const auto isFrontier = [&](int x, int y) {
    if (at(cls, x, y) != CellClass::kUnknown) return false;
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& v : d) {
      if (in(x + v[0], y + v[1]) && at(cls, x + v[0], y + v[1]) == CellClass::kFree) return true;
    }
    return false;
  };
  std::vector<int> reach(g.numCells(), 0);
  std::vector<std::pair<int, int>> stack{{sx0, sy0}};
  reach[g.index(sx0, sy0)] = 1;
  while (!stack.empty()) {
    auto [x, y] = stack.back();
    stack.pop_back();
    const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& v : d) {
      const int nx = x + v[0], ny = y + v[1];
      if (in(nx, ny) && !reach[g.index(nx, ny)] && at(cls, nx, ny) == CellClass::kFree) {
        reach[g.index(nx, ny)] = 1;
        stack.push_back({nx, ny});
      }
    }
  }
  std::vector<int> comp(g.numCells(), -1);
  std::vector<std::set<std::int32_t>> comps;
  for (int y = 0; y < sy; ++y) {
    for (int x = 0; x < sx; ++x) {
      if (!isFrontier(x, y) || comp[g.index(x, y)] >= 0) continue;
      std::set<std::int32_t> c;
      std::vector<std::pair<int, int>> st{{x, y}};
      comp[g.index(x, y)] = static_cast<int>(comps.size());
      while (!st.empty()) {
        auto [cx, cy] = st.back();
        st.pop_back();
        c.insert(static_cast<std::int32_t>(g.index(cx, cy)));
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = cx + dx, ny = cy + dy;
            if (in(nx, ny) && comp[g.index(nx, ny)] < 0 && isFrontier(nx, ny)) {
              comp[g.index(nx, ny)] = static_cast<int>(comps.size());
              st.push_back({nx, ny});
            }
          }
        }
      }
      bool touches = false;
      for (const std::int32_t i : c) {
        const int cx = i % sx, cy = i / sx;
        const int d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        for (const auto& v : d) {
          if (in(cx + v[0], cy + v[1]) && reach[g.index(cx + v[0], cy + v[1])]) touches = true;
        }
      }
      if (touches) comps.push_back(std::move(c));
      else comps.push_back({});  // keeps the index of comp[] valid; dropped below
    }
  }
  comps.erase(std::remove_if(comps.begin(), comps.end(), [](const auto& c) { return c.empty(); }), comps.end());
  return comps;
}

TEST(ExploreLiteSearch, FindsTheOraclesClustersOnRandomGrids) {
  std::mt19937 rng(20261222);
  const he::GridGeometry g{-1.0, 2.0, 0.1, 30, 24};
  he::ExploreLiteCost cost;
  cost.min_frontier_size_m = 0.0;  // every cluster, for the oracle
  for (int trial = 0; trial < 40; ++trial) {
    cv::Mat cls = grid(g.size_x, g.size_y, CellClass::kUnknown);
    std::uniform_int_distribution<int> pick(0, 9);
    for (int y = 0; y < g.size_y; ++y) {
      for (int x = 0; x < g.size_x; ++x) {
        const int v = pick(rng);
        set(cls, x, y, v < 5 ? CellClass::kFree : v < 7 ? CellClass::kUnknown : v < 9 ? CellClass::kOccupied : CellClass::kUncertain);
      }
    }
    set(cls, 15, 12, CellClass::kFree);
    const he::Point2 robot = g.cellCentre(15, 12);
    const auto found = he::exploreLiteSearch(cls, g, robot, cost);
    const auto want = oracle(cls, g, 15, 12);
    ASSERT_EQ(found.size(), want.size()) << "trial " << trial;
    std::set<std::set<std::int32_t>> want_set(want.begin(), want.end()), got_set;
    for (const auto& f : found) {
      ASSERT_EQ(f.size, f.cells.size());
      got_set.insert(std::set<std::int32_t>(f.cells.begin(), f.cells.end()));
      // The centroid quirk: size x centroid + the initial cell's centre = the sum of all centres.
      double sx = 0.0, sy = 0.0;
      for (const std::int32_t c : f.cells) {
        sx += g.cellCentreX(c % g.size_x);
        sy += g.cellCentreY(c / g.size_x);
      }
      const he::Point2 first = g.cellCentre(f.cells[0] % g.size_x, f.cells[0] / g.size_x);
      EXPECT_NEAR(f.centroid.x_m * f.size + first.x_m, sx, 1e-6);
      EXPECT_NEAR(f.centroid.y_m * f.size + first.y_m, sy, 1e-6);
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 1; i < f.cells.size(); ++i) {
        d = std::min(d, he::distance(robot, g.cellCentre(f.cells[i] % g.size_x, f.cells[i] / g.size_x)));
      }
      EXPECT_EQ(f.min_distance_m, d);
      const double want_cost = (cost.potential_scale * f.min_distance_m - cost.gain_scale * f.size) * g.resolution_m;
      if (std::isfinite(want_cost)) {
        EXPECT_NEAR(f.cost, want_cost, kTolM);
      } else {
        EXPECT_EQ(f.cost, want_cost) << "a one-cell cluster: no other cell, +inf distance";
      }
    }
    EXPECT_EQ(got_set, want_set) << "trial " << trial;
    EXPECT_TRUE(std::is_sorted(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.cost < b.cost; }));
  }
}

// A 3 m x 1.2 m grid at 0.1 m: a free room of 20 x 10 cells walled in, its east wall (column 21)
// open to unknown over rows 1 to `gap`.
struct Room {
  he::GridGeometry g{0.0, 0.0, 0.1, 30, 12};
  cv::Mat cls = grid(30, 12, CellClass::kOccupied);
  explicit Room(int gap) {
    for (int y = 1; y < 11; ++y) {
      for (int x = 1; x < 21; ++x) set(cls, x, y, CellClass::kFree);
    }
    for (int y = 1; y < 1 + gap; ++y) {
      for (int x = 21; x < 30; ++x) set(cls, x, y, CellClass::kUnknown);
    }
  }
};

TEST(ExploreLiteSearch, KeepsClustersOfTheMinimumSizeInMetres) {
  he::ExploreLiteCost cost;  // 0.75 m: 8 cells at 0.1 m (size counts the first cell)
  EXPECT_TRUE(he::exploreLiteSearch(Room(7).cls, Room(7).g, {0.55, 0.55}, cost).empty());
  const auto eight = he::exploreLiteSearch(Room(8).cls, Room(8).g, {0.55, 0.55}, cost);
  ASSERT_EQ(eight.size(), 1u);
  EXPECT_EQ(eight[0].size, 8u);
}

TEST(ExploreLiteSearch, CostWeighsTheCellCountAndTheMetreDistanceByTheResolution) {
  Room room(10);
  const auto f = he::exploreLiteSearch(room.cls, room.g, {0.55, 0.55}, he::ExploreLiteCost());
  ASSERT_EQ(f.size(), 1u);
  // The frontier is the column x = 21 (centres x 2.15 m, y 0.15-1.05 m); the robot's cell centre
  // (0.55, 0.55). The search meets the frontier first at row 5, the nearest cell, which the
  // distance leaves out: the nearest other is one row off.
  EXPECT_EQ(f[0].cells[0], static_cast<std::int32_t>(room.g.index(21, 5)));
  const double d = std::hypot(1.6, 0.1);
  EXPECT_NEAR(f[0].min_distance_m, d, 1e-9);
  EXPECT_NEAR(f[0].cost, 3.0 * d * 0.1 - 1.0 * 10 * 0.1, 1e-9);
  // The centroid: 9 of the 10 centres summed, divided by 10 (pulled towards the frame's origin).
  EXPECT_NEAR(f[0].centroid.x_m, 9 * 2.15 / 10, 1e-9);
  EXPECT_NEAR(f[0].centroid.y_m, (6.0 - 0.55) / 10, 1e-9);
}

TEST(ExploreLiteSearch, StartsFromTheNearestFreeCellAndOnlyInsideTheGrid) {
  Room room(10);
  EXPECT_EQ(he::exploreLiteSearch(room.cls, room.g, {0.05, 0.55}, {}).size(), 1u) << "from the wall cell";
  EXPECT_TRUE(he::exploreLiteSearch(room.cls, room.g, {-5.0, 5.0}, {}).empty()) << "outside the grid";
  // A frontier of a free region the robot's region does not reach is not found.
  cv::Mat split = room.cls.clone();
  for (int y = 1; y < 11; ++y) set(split, 10, y, CellClass::kOccupied);
  EXPECT_TRUE(he::exploreLiteSearch(split, room.g, {0.55, 5.05}, {}).empty());
}

TEST(ExploreLiteBlacklist, IsABoxOfTheToleranceInXAndY) {
  const std::vector<he::Point2> list{{1.0, 1.0}};
  EXPECT_TRUE(he::onExploreLiteBlacklist(list, {1.49, 0.51}, 0.5));
  EXPECT_FALSE(he::onExploreLiteBlacklist(list, {1.5, 1.0}, 0.5)) << "strictly within";
  EXPECT_FALSE(he::onExploreLiteBlacklist({}, {1.0, 1.0}, 0.5));
}

TEST(ExploreLiteConfig, RejectsImpossibleValues) {
  he::ExploreLitePlanner::Config c;
  c.planner_frequency_hz = 0.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.cost.min_frontier_size_m = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c = {};
  c.blacklist_tolerance_cells = -1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// The corridor scanned from its west end (explore_worlds.h).
struct HalfSeenCorridorLite : ::testing::Test, he::explore_test::HalfSeenCorridorScene {
  he::ExploreLitePlanner::Config config;

  he::PlanOutcome plan(he::ExploreLitePlanner& p, const he::Pose2& robot, double t, const he::Plan* current,
                       bool blocked = false) {
    const he::PlanningContext context(view, frontiers, robot, t, paths, blacklist, current, 0.0, blocked);
    return p.plan(context);
  }
};

TEST_F(HalfSeenCorridorLite, PlansOnTicksAndKeepsTheSameGoal) {
  he::ExploreLitePlanner p(config);
  const double period_s = 1.0 / config.planner_frequency_hz;
  const he::PlanOutcome first = plan(p, {2.0, 2.0, 0.0}, 10.0, nullptr);
  ASSERT_EQ(first.kind, he::PlanOutcome::Kind::kNewPlan);
  ASSERT_TRUE(first.plan.goal.has_value());
  EXPECT_GT(first.plan.goal->x_m, 5.0) << "the frontier is east";
  // Between ticks: kept; on the next tick the same target (the map did not change): kept too.
  EXPECT_EQ(plan(p, {2.5, 2.0, 0.0}, 10.0 + 0.5 * period_s, &first.plan).kind, he::PlanOutcome::Kind::kKeepCurrent);
  EXPECT_EQ(plan(p, {3.0, 2.0, 0.0}, 10.0 + period_s, &first.plan).kind, he::PlanOutcome::Kind::kKeepCurrent);
  // A blocked path is sent again, to the same goal (move_base re-plans).
  const he::PlanOutcome again = plan(p, {3.0, 2.0, 0.0}, 10.0 + 1.2 * period_s, &first.plan, true);
  ASSERT_EQ(again.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_NEAR(he::distance(*again.plan.goal, *first.plan.goal), 0.0, 0.2);
  EXPECT_TRUE(p.blacklist().empty());
}

TEST_F(HalfSeenCorridorLite, NoProgressForTheTimeoutBlacklistsEachTargetThenStopsForGood) {
  // Two clusters: the corridor's east end and a patch along its south wall no beam reached.
  const std::size_t clusters = he::exploreLiteSearch(view.frontierClasses(), view.geometry(), {2.0, 2.0}, config.cost).size();
  ASSERT_EQ(clusters, 2u);
  he::ExploreLitePlanner p(config);
  const double period_s = 1.0 / config.planner_frequency_hz;
  he::PlanOutcome out = plan(p, {2.0, 2.0, 0.0}, 0.0, nullptr);
  ASSERT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
  // The robot stands where it was. A target is blacklisted at the first tick more than the
  // timeout after it was chosen; the next one is sent at once.
  he::Plan current = out.plan;
  double chosen_s = 0.0, t = 0.0;
  std::size_t sent = 1;
  while (out.kind != he::PlanOutcome::Kind::kStopped && t < 1000.0) {
    t += period_s;
    out = plan(p, {2.0, 2.0, 0.0}, t, &current);
    if (out.kind == he::PlanOutcome::Kind::kNewPlan) {
      EXPECT_GT(t - chosen_s, config.progress_timeout_s);
      EXPECT_LE(t - chosen_s, config.progress_timeout_s + period_s + 1e-9);
      EXPECT_GT(he::distance(*out.plan.goal, *current.goal), 0.5) << "another target";
      current = out.plan;
      chosen_s = t;
      ++sent;
    } else if (out.kind == he::PlanOutcome::Kind::kKeepCurrent) {
      EXPECT_LE(t - chosen_s, config.progress_timeout_s + 1e-9);
    }
  }
  EXPECT_EQ(out.kind, he::PlanOutcome::Kind::kStopped);
  EXPECT_EQ(sent, clusters);
  EXPECT_EQ(p.blacklist().size(), clusters);
  EXPECT_EQ(plan(p, {2.0, 2.0, 0.0}, t + 100.0, nullptr).kind, he::PlanOutcome::Kind::kStopped) << "for good";
}

TEST_F(HalfSeenCorridorLite, AGoalTheExplorerGaveUpOnIsAbortedAndBlacklisted) {
  he::ExploreLitePlanner p(config);
  const he::PlanOutcome first = plan(p, {2.0, 2.0, 0.0}, 0.0, nullptr);
  ASSERT_EQ(first.kind, he::PlanOutcome::Kind::kNewPlan);
  blacklist.points.push_back(*first.plan.goal);  // the explorer gave up on it: move_base's abort
  he::ExploreLitePlanner q(config);
  const he::PlanOutcome other = plan(q, {2.0, 2.0, 0.0}, 0.0, nullptr);
  ASSERT_EQ(other.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_GT(he::distance(*other.plan.goal, *first.plan.goal), 0.5);
  EXPECT_EQ(q.blacklist().size(), 1u);
}

TEST_F(HalfSeenCorridorLite, AClusterWithoutAReachableApproachSendsTheRobotTowardsItsCentroid) {
  // Approach cells only on the frontier cells themselves, never in the configuration space: no
  // cluster has a reachable approach. move_base would plan through unknown space to the
  // centroid; the port heads for the reachable cell nearest to it, and blacklists nothing.
  paths.approach_radius_m = 0.01;
  he::ExploreLitePlanner p(config);
  const he::PlanOutcome out = plan(p, {2.0, 2.0, 0.0}, 0.0, nullptr);
  ASSERT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
  const auto f = he::exploreLiteSearch(view.frontierClasses(), view.geometry(), {2.0, 2.0}, config.cost);
  ASSERT_FALSE(f.empty());
  EXPECT_LT(he::distance(*out.plan.goal, f.front().centroid), 1.0) << "as near the first target as known-free space goes";
  EXPECT_TRUE(p.blacklist().empty());
}

TEST_F(HalfSeenCorridorLite, ArrivingWithTheTargetUnchangedBlacklistsIt) {
  he::ExploreLitePlanner p(config);
  const he::PlanOutcome first = plan(p, {2.0, 2.0, 0.0}, 0.0, nullptr);
  ASSERT_EQ(first.kind, he::PlanOutcome::Kind::kNewPlan);
  // The path ended (no current plan) and the map is the same: explore_lite would stand until its
  // timeout; the port blacklists at once and sends the next target.
  const he::PlanOutcome next = plan(p, {2.0, 2.0, 0.0}, 1.0, nullptr);
  ASSERT_EQ(next.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_GT(he::distance(*next.plan.goal, *first.plan.goal), 0.5);
  EXPECT_EQ(p.blacklist().size(), 1u);
}

}  // namespace
