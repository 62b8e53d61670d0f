// Footprint path search on scanned worlds: paths stay in the configuration space, are not shorter
// than the straight line, unreachable cells give no path, a start within the margin of a wall is
// recovered; frontier goals are reachable approach cells near their frontier; a doorway too narrow
// for the safety disc is passed through its middle with the passage disc.
#include <gtest/gtest.h>

#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/path_search.h"
#include "hilbert_explorer/geometry/grid_traversal.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;
using he::explore_test::scannedMap;

namespace {

constexpr double kLengthTol = 1e-6;

double polylineLength(const std::vector<he::Point2>& p) {
  double s = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) s += std::hypot(p[i].x_m - p[i - 1].x_m, p[i].y_m - p[i - 1].y_m);
  return s;
}

// An L-shaped corridor (1.2 m wide) from (1, 1) east then north, scanned along its length.
struct LCorridor : ::testing::Test {
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(10.0, 10.0, {{0.4, 0.4, 8.0, 1.6}, {6.8, 0.4, 8.0, 9.0}});
  he::RealTimeHilbertMap map = scannedMap(*world, {{1.0, 1.0, 0.0}, {4.0, 1.0, 0.0}, {7.4, 1.0, 0.0}, {7.4, 4.0, 1.57},
                                                   {7.4, 7.5, 1.57}});
  he::MapView view{map.map(), nullptr, he::MapViewConfig()};
};

TEST_F(LCorridor, PathsStayInTheConfigurationSpace) {
  const he::PathSearch search(view, {1.0, 1.0});
  ASSERT_TRUE(search.hasStart());
  const std::int32_t goal = search.cellOf({7.4, 7.5});
  ASSERT_TRUE(search.reachable(goal));
  const std::vector<he::Point2> path = search.pathTo(goal);
  ASSERT_GE(path.size(), 3u);  // it has to turn the corner
  const he::GridGeometry& g = view.geometry();
  const cv::Mat& cs = search.configurationSpace();
  for (std::size_t i = 2; i < path.size(); ++i) {  // (the first leg starts at the robot itself)
    he::traverseGrid(g, path[i - 1], path[i], [&](int ix, int iy, double, double) {
      EXPECT_NE(cs.at<std::uint8_t>(iy, ix), 0) << "leg " << i << " leaves the configuration space";
    });
  }
  // Not shorter than going round the corner's inside, not much longer than the L.
  const double inside = std::hypot(7.4 - 1.0, 0.0) + (7.5 - 1.0);
  EXPECT_GT(polylineLength(path), std::hypot(6.4, 6.5) - kLengthTol);
  EXPECT_LT(polylineLength(path), inside + 0.5);
  EXPECT_NEAR(search.lengthTo(goal), polylineLength(path), 1.0);  // the grid length vs the shortened one
}

TEST_F(LCorridor, UnreachableAndOffSpaceStarts) {
  const he::PathSearch search(view, {1.0, 1.0});
  EXPECT_FALSE(search.reachable(search.cellOf({3.0, 5.0})));  // inside the solid block
  EXPECT_TRUE(search.pathTo(search.cellOf({3.0, 5.0})).empty());
  // A start 0.15 m from the corridor's south wall is within the margin: the search starts next to it.
  const he::PathSearch near_wall(view, {3.0, 0.62});
  EXPECT_TRUE(near_wall.hasStart());
  EXPECT_TRUE(near_wall.reachable(near_wall.cellOf({7.4, 7.5})));
  // A start inside the wall finds nothing.
  EXPECT_FALSE(he::PathSearch(view, {3.0, 0.1}).hasStart());
}

TEST(PathSearch, FrontierGoalsAreReachableCellsNearTheirFrontier) {
  // The corridor scanned only from its west end: its far part is a frontier.
  const auto world = paintWorld(20.0, 4.0, {{0.4, 0.4, 19.6, 2.0}});
  const he::RealTimeHilbertMap map = scannedMap(*world, {{1.0, 1.2, 0.0}});
  const he::MapView view(map.map(), nullptr, he::MapViewConfig());
  const he::FrontierSet f = he::detectFrontiers(view);
  ASSERT_FALSE(f.frontiers.empty());
  const he::PathSearch search(view, {1.0, 1.2});
  const he::PathSearchConfig cfg;
  const he::GridGeometry& g = view.geometry();
  for (const he::FrontierGoal& goal : search.frontierGoals(f)) {
    ASSERT_TRUE(goal.reachable());
    EXPECT_TRUE(search.reachable(goal.cell));
    double nearest = 1e9;
    for (const std::int32_t c : f.frontiers[static_cast<std::size_t>(goal.frontier_id)].cells) {
      const he::Point2 p = g.cellCentre(c % g.size_x, c / g.size_x);
      nearest = std::min(nearest, std::hypot(p.x_m - goal.position.x_m, p.y_m - goal.position.y_m));
    }
    EXPECT_LE(nearest, cfg.approach_radius_m + 1e-9);
    EXPECT_GT(goal.position.x_m, 5.0);  // towards the corridor's unseen end
  }
}

}  // namespace

// Two 4 m rooms joined through a 0.2 m wall by a 0.8 m doorway, scanned from both rooms and from
// either side of the door: the smooth walls leave the safety disc (0.3 m) no room in the doorway,
// the passage disc (0.22 m) a little.
struct Doorway : ::testing::Test, he::explore_test::TwoRoomsWithADoor {
  Doorway() : TwoRoomsWithADoor(0.8) {}
  he::MapView view{map.map(), nullptr, he::MapViewConfig()};
};

TEST_F(Doorway, PathsPassANarrowDoorwayThroughItsMiddleKeepingThePassageDisc) {
  const he::PathSearch search(view, {2.5, 3.0});
  const std::int32_t goal = search.cellOf({6.5, 3.0});
  ASSERT_TRUE(search.reachable(goal));
  const std::vector<he::Point2> path = search.pathTo(goal);
  ASSERT_GE(path.size(), 3u);
  const double passage = view.config().passageRadiusM();
  constexpr double kSampleM = 0.02, kMiddleTolM = 0.1;
  bool crossed = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double len = std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m);
    for (double s = 0.0; s <= len; s += kSampleM) {
      const double t = len > 0.0 ? s / len : 0.0;
      const he::Point2 p{path[i - 1].x_m + t * (path[i].x_m - path[i - 1].x_m), path[i - 1].y_m + t * (path[i].y_m - path[i - 1].y_m)};
      EXPECT_TRUE(view.isSafe(p, passage)) << "leg " << i << " at " << p.x_m << ", " << p.y_m;
      if (std::abs(p.x_m - kWallX) < kSampleM) {
        crossed = true;
        EXPECT_NEAR(p.y_m, kDoorY, kMiddleTolM) << "through the doorway's middle";
      }
    }
  }
  EXPECT_TRUE(crossed);
  // Shortcuts only where the safety disc fits: a leg longer than a cell diagonal lies in the wide space.
  const he::GridGeometry& g = view.geometry();
  for (std::size_t i = 2; i < path.size(); ++i) {
    if (std::hypot(path[i].x_m - path[i - 1].x_m, path[i].y_m - path[i - 1].y_m) <= std::sqrt(2.0) * g.resolution_m + 1e-9) continue;
    he::traverseGrid(g, path[i - 1], path[i], [&](int ix, int iy, double, double) {
      EXPECT_NE(search.wideSpace().at<std::uint8_t>(iy, ix), 0) << "shortcut " << i << " cuts a narrow passage";
    });
  }
}

TEST_F(Doorway, WithoutThePassageMarginTheDoorwayIsClosed) {
  he::MapViewConfig strict;
  strict.passage_margin_m = strict.clearance_margin_m;
  const he::MapView strict_view(map.map(), nullptr, strict);
  const he::PathSearch search(strict_view, {2.5, 3.0});
  EXPECT_FALSE(search.reachable(search.cellOf({6.5, 3.0})));
  he::MapViewConfig bad;
  bad.passage_margin_m = bad.clearance_margin_m + 0.01;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}
