// Driven space: the cells the robot's centre passed through are recorded along each segment (not
// across a jump); in the map view they let paths through a doorway whose uncertain bands leave
// less than the passage disc, unless something occupied is within the robot's own disc there.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/driven_space.h"
#include "hilbert_explorer/explore/path_search.h"
#include "hilbert_explorer/explore/safety_governor.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kRes = 0.1;
constexpr int kBlock = 16;

TEST(DrivenSpace, MarksEveryCellOfASegment) {
  he::DrivenSpace d(kRes, kBlock);
  d.add({0.05, 0.05}, {0.45, 0.05});
  EXPECT_EQ(d.cells(), 5u);
  for (int i = 0; i <= 4; ++i) EXPECT_TRUE(d.driven({0.05 + kRes * i, 0.05})) << i;
  EXPECT_FALSE(d.driven({0.05, 0.15}));
  EXPECT_FALSE(d.driven({0.55, 0.05}));
  d.add({0.45, 0.05}, {0.45, 0.05});  // standing still: nothing new
  EXPECT_EQ(d.cells(), 5u);
}

// Property: random segments (diagonals and through cell corners among them) leave one
// 4-connected run of cells holding both end cells: the path search's diagonal steps need both
// side cells, so a trace that stepped across a corner would close the way the robot came.
TEST(DrivenSpace, EverySegmentLeavesOneFourConnectedTrace) {
  const he::GridGeometry g{-1.0, -1.0, kRes, 20, 20};
  const auto check = [&](const he::Point2& a, const he::Point2& b) {
    he::DrivenSpace d(kRes, kBlock);
    d.add(a, b);
    const cv::Mat w = d.window(g);
    ASSERT_EQ(static_cast<std::size_t>(cv::countNonZero(w)), d.cells());
    EXPECT_NE(w.at<std::uint8_t>(g.cellY(a.y_m), g.cellX(a.x_m)), 0);
    EXPECT_NE(w.at<std::uint8_t>(g.cellY(b.y_m), g.cellX(b.x_m)), 0);
    cv::Mat labels;
    EXPECT_EQ(cv::connectedComponents(w, labels, 4), 2)
        << "one 4-connected run (and the background) from " << a.x_m << ", " << a.y_m << " to " << b.x_m << ", " << b.y_m;
  };
  check({-0.23, -0.21}, {0.12, 0.09});
  check({0.05, 0.05}, {0.15, 0.15});  // through a corner exactly: cell centre to cell centre
  check({0.35, 0.55}, {0.45, 0.45});
  unsigned state = 7;
  const auto uniform = [&state](double lo, double hi) {
    state = state * 1103515245u + 12345u;
    return lo + (hi - lo) * ((state >> 8) & 0xffff) / 65536.0;
  };
  for (int n = 0; n < 300; ++n) {
    const he::Point2 a{uniform(-0.4, 0.4), uniform(-0.4, 0.4)};
    const double heading = uniform(-3.14159, 3.14159), len = uniform(0.0, he::DrivenSpace::kMaxStepM);
    check(a, {a.x_m + len * std::cos(heading), a.y_m + len * std::sin(heading)});
  }
}

TEST(DrivenSpace, AJumpMarksOnlyWhereTheRobotLanded) {
  he::DrivenSpace d(kRes, kBlock);
  d.add({0.05, 0.05}, {0.05 + 2.0 * he::DrivenSpace::kMaxStepM, 0.05});
  EXPECT_EQ(d.cells(), 1u);
  EXPECT_TRUE(d.driven({0.05 + 2.0 * he::DrivenSpace::kMaxStepM, 0.05}));
  d.add({std::nan(""), 0.0}, {3.05, 3.05});  // no previous pose
  EXPECT_EQ(d.cells(), 2u);
  d.add({3.05, 3.05}, {std::nan(""), 3.05});  // a bad pose marks nothing
  EXPECT_EQ(d.cells(), 2u);
  EXPECT_THROW(he::DrivenSpace(0.0, kBlock), std::invalid_argument);
  EXPECT_THROW(he::DrivenSpace(kRes, 0), std::invalid_argument);
}

// Two rooms joined by a doorway of kDoorWidthM in a 0.2 m wall at x = kWallX: wide enough for the
// robot's 0.4 m disc, too narrow for the passage disc once the map's smooth walls are classed.
struct NarrowDoor : ::testing::Test, he::explore_test::TwoRoomsWithADoor {
  static constexpr double kDoorWidthM = 0.6;
  NarrowDoor() : TwoRoomsWithADoor(kDoorWidthM) {}
  he::DrivenSpace driven{map.map().config().resolution_m, map.map().config().block_size_cells};
  void driveThrough() {
    he::Point2 last{2.5, kDoorY};
    for (double x = 2.5; x <= 6.5 + 1e-9; x += 0.025) {  // one 0.05 s step at 0.5 m/s
      driven.add(last, {x, kDoorY});
      last = {x, kDoorY};
    }
  }
};

TEST_F(NarrowDoor, TheMapClosesTheDoorForThePassageDisc) {
  const he::MapView view(map.map(), nullptr, he::MapViewConfig());
  const he::PathSearch search(view, {2.5, kDoorY});
  EXPECT_FALSE(search.reachable(search.cellOf({6.5, kDoorY})));
  EXPECT_FALSE(view.isPassable({kWallX, kDoorY}));
}

TEST_F(NarrowDoor, TheWayTheRobotCameStaysOpen) {
  driveThrough();
  const he::MapView view(map.map(), nullptr, he::MapViewConfig(), 1.0, {}, nullptr, &driven);
  EXPECT_TRUE(view.isPassable({kWallX, kDoorY}));
  const he::PathSearch search(view, {6.5, kDoorY});
  const std::int32_t goal = search.cellOf({2.5, kDoorY});
  ASSERT_TRUE(search.reachable(goal));
  // Through the doorway the path keeps to the driven cells; nowhere does the robot's disc overlap
  // an occupied cell of the view.
  const std::vector<he::Point2> path = search.pathTo(goal);
  const he::GridGeometry& g = view.geometry();
  const auto offsets = he::footprintOffsets(g.resolution_m, view.config().robot_radius_m);
  for (const he::Point2& p : path) {
    if (std::abs(p.x_m - kWallX) < 0.3) {
      EXPECT_TRUE(driven.driven(p)) << p.x_m << ", " << p.y_m;
    }
    for (const auto& [dx, dy] : offsets) {
      EXPECT_NE(view.classes().at<std::uint8_t>(g.cellY(p.y_m) + dy, g.cellX(p.x_m) + dx), static_cast<std::uint8_t>(he::CellClass::kOccupied))
          << p.x_m << ", " << p.y_m;
    }
  }
  // Off: the door is closed again.
  he::MapViewConfig off;
  off.driven_space_passable = false;
  const he::MapView off_view(map.map(), nullptr, off, 1.0, {}, nullptr, &driven);
  EXPECT_FALSE(off_view.isPassable({kWallX, kDoorY}));
}

// Shortcuts by line of sight stay where the safety disc fits: the driven cells join the
// configuration space, never the wide space (also when the passage disc is the safety disc).
TEST_F(NarrowDoor, DrivenCellsGiveNoShortcutSpace) {
  driveThrough();
  he::MapViewConfig same;
  same.passage_margin_m = same.clearance_margin_m;
  const he::MapView view(map.map(), nullptr, same, 1.0, {}, nullptr, &driven);
  const he::PathSearch search(view, {6.5, kDoorY});
  const std::int32_t door = search.cellOf({kWallX, kDoorY});
  ASSERT_GE(door, 0);
  EXPECT_NE(search.configurationSpace().ptr<std::uint8_t>(0)[door], 0);
  EXPECT_EQ(search.wideSpace().ptr<std::uint8_t>(0)[door], 0);
  EXPECT_TRUE(search.reachable(search.cellOf({2.5, kDoorY})));
}

TEST_F(NarrowDoor, SomethingOccupiedInTheDoorwayClosesItAgain) {
  driveThrough();
  // An obstacle mark (something that appeared since the robot passed) in the doorway.
  const he::MapView view(map.map(), nullptr, he::MapViewConfig(), 1.0, {{kWallX, kDoorY}}, nullptr, &driven);
  EXPECT_FALSE(view.isPassable({kWallX, kDoorY}));
  const he::PathSearch search(view, {6.5, kDoorY});
  EXPECT_FALSE(search.reachable(search.cellOf({2.5, kDoorY})));
}

// The safety governor holds the way the robot came as the path search does: towards the door,
// whose bands the robot's disc overlaps there, the command passes untouched on the driven cells
// and is slowed or stopped without them (a path the governor would not follow is a stuck robot:
// willow with noise, nearest frontier seed 2: 101 back-outs, "no_frontiers" at 73.5 %).
TEST_F(NarrowDoor, TheGovernorLetsTheRobotDriveTheWayItCame) {
  driveThrough();
  const he::MapView with(map.map(), nullptr, he::MapViewConfig(), 1.0, {}, nullptr, &driven);
  const he::MapView without(map.map(), nullptr, he::MapViewConfig());
  const he::SafetyGovernor governor{he::SafetyGovernor::Config()};
  const he::Pose2 pose{kWallX - 0.2, kDoorY, 0.0};
  const he::VelocityCommand cmd{0.5, 0.0};
  const he::Pose2 ahead = he::integrateUnicycle(pose, cmd.v_mps, cmd.omega_radps, governor.config().lookahead_s);
  ASSERT_FALSE(without.isSafe(ahead.position(), governor.config().robot_radius_m)) << "the bands close the door for the disc";
  ASSERT_TRUE(with.isDrivenPassable(ahead.position()));
  const he::SafetyGovernor::Verdict on = governor.govern(pose, cmd, with);
  EXPECT_FALSE(on.intervened);
  EXPECT_EQ(on.command.v_mps, cmd.v_mps);
  EXPECT_TRUE(governor.govern(pose, cmd, without).intervened);
}

}  // namespace
