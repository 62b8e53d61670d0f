// The explorer loop's sensor handling (explorer.h): a beam that did not return is free space up
// to the sensor's range, except through a wall the view already knows; two rooms apart behind a
// wall, the second must stay unknown when dropped-out beams from the first cross the wall.
#include <gtest/gtest.h>

#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/explorer.h"
#include "hilbert_explorer/explore/planners.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;

namespace {

constexpr double kUnknownTolP = 0.05;  // "unknown": p within this of 0.5

struct TwoRoomsBehindAWall : ::testing::Test {
  // Two 4 m rooms with a 0.2 m wall between them (x 4.4 - 4.6) and no door.
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(9.0, 6.0, {{0.5, 1.0, 4.4, 5.0}, {4.6, 1.0, 8.5, 5.0}});
  const he::Point2 behind_wall{6.5, 3.0};

  // Room A scanned for real, a planning cycle (the view knows the wall), then a scan from 0.5 m
  // further on in which every beam dropped out.
  double pBehindTheWallAfterADroppedOutScan(bool stop_at_walls, std::size_t* dropped) const {
    he::Explorer::Config c;
    c.no_return_stops_at_known_walls = stop_at_walls;
    he::Explorer ex(c, he::makePlanner("nearest-frontier", he::PlannerSettings(), c.limits));
    he::LaserScanner laser;
    const he::Pose2 a{2.5, 3.0, 0.0}, b{3.0, 3.0, 0.0};
    ex.addScan(laser.scan(*world, a, 0.0));
    ex.update(a, 0.0);
    he::LaserScan blind = laser.scan(*world, b, 0.1);
    for (std::size_t i = 0; i < blind.ranges_m.size(); ++i) {
      blind.ranges_m[i] = blind.range_max_m;
      blind.no_return[i] = 1;
    }
    EXPECT_TRUE(ex.addScan(blind));
    *dropped = ex.noReturnBeamsDropped();
    return ex.map().map().at(behind_wall.x_m, behind_wall.y_m).p_occupied;
  }
};

TEST_F(TwoRoomsBehindAWall, DroppedOutBeamsDoNotClearTheRoomBehindAKnownWall) {
  std::size_t dropped = 0;
  const double p = pBehindTheWallAfterADroppedOutScan(true, &dropped);
  EXPECT_NEAR(p, 0.5, kUnknownTolP) << "the room behind the wall was never seen";
  EXPECT_GT(dropped, 0u);
  // Without the rule the same beams clear a fan through the wall: the room reads free.
  std::size_t none = 0;
  const double p_free = pBehindTheWallAfterADroppedOutScan(false, &none);
  EXPECT_EQ(none, 0u);
  EXPECT_LT(p_free, he::MapViewConfig().free_max_p);
}

}  // namespace
