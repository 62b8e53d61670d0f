// The explorer's obstacle memory (obstacle_memory.h) against a room scanned into the explorer's
// map: a hit in open free space becomes a mark, a hit on a known wall does not; marks renew with
// hits and expire without; hit marks are never renewed; contacts are kept like new obstacles.
#include <gtest/gtest.h>

#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/explore/obstacle_memory.h"

namespace he = hilbert_explorer;

namespace {

struct ScannedRoom : ::testing::Test, he::explore_test::ScannedRoom {
  // An 8 m x 4 m room, scanned from two poses along its middle.
  he::ObstacleMemory::Config config;

  // One beam from (3, 3) heading `bearing_rad`, hitting at `range_m`, stamped `t_s`.
  static he::LaserScan beam(double range_m, double bearing_rad, double t_s) {
    he::LaserScan s;
    s.T_map_sensor = {3.0, 3.0, 0.0};
    s.angle_min_rad = bearing_rad;
    s.angle_increment_rad = 0.01;
    s.range_max_m = 8.0;
    s.ranges_m = {range_m};
    s.stamp_s = t_s;
    return s;
  }
};

TEST_F(ScannedRoom, AHitInOpenFreeSpaceIsMarkedAndRenewedAndThenExpires) {
  config.new_obstacle_memory_s = 10.0;
  he::ObstacleMemory memory(config);
  EXPECT_EQ(memory.markNewObstacles(beam(1.0, 0.0, 0.0), view), 1u);  // at (4, 3): the middle of the room
  ASSERT_EQ(memory.centres().size(), 1u);
  EXPECT_NEAR(memory.centres()[0].x_m, 4.05, 1e-9);  // the centre of its 0.1 m cell
  EXPECT_NEAR(memory.centres()[0].y_m, 3.05, 1e-9);
  EXPECT_EQ(memory.markNewObstacles(beam(1.0, 0.0, 8.0), view), 0u);  // the same cell: renewed, not new
  memory.expire(17.0);  // 9 s after the renewal
  EXPECT_EQ(memory.size(), 1u);
  memory.expire(18.5);
  EXPECT_EQ(memory.size(), 0u);
}

TEST_F(ScannedRoom, AHitOnAKnownWallOrBeyondTheRangeIsNotMarked) {
  he::ObstacleMemory memory(config);
  EXPECT_EQ(memory.markNewObstacles(beam(2.0, he::kPi / 2.0, 0.0), view), 0u);  // the north wall at y 5
  EXPECT_EQ(memory.markNewObstacles(beam(2.5, 0.0, 0.0), view), 0u);          // free, but beyond 2 m
  config.new_obstacle_range_m = 0.0;  // never
  he::ObstacleMemory off(config);
  EXPECT_EQ(off.markNewObstacles(beam(1.0, 0.0, 0.0), view), 0u);
  EXPECT_EQ(off.size(), 0u);
}

TEST_F(ScannedRoom, HitMarksAreShortLivedAndNeverRenewed) {
  config.hit_mark_memory_s = 3.0;
  he::ObstacleMemory memory(config);
  memory.markHits({{4.0, 3.0}, {4.02, 3.03}}, 0.0);  // one cell
  EXPECT_EQ(memory.size(), 1u);
  memory.markHits({{4.0, 3.0}}, 2.0);  // again: keeps its first stamp
  memory.expire(3.5);
  EXPECT_EQ(memory.size(), 0u);
  EXPECT_TRUE(memory.markContact({5.0, 3.0}, 0.0));
  EXPECT_FALSE(memory.markContact({5.01, 3.01}, 1.0));  // already marked
  memory.expire(9.0);
  EXPECT_EQ(memory.size(), 1u);  // a contact lives as long as a new obstacle
}

TEST(ObstacleMemoryConfig, NamesTheBadField) {
  he::ObstacleMemory::Config c;
  c.new_obstacle_memory_s = 0.0;
  try {
    c.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("new_obstacle_memory_s"), std::string::npos) << e.what();
  }
}

}  // namespace
