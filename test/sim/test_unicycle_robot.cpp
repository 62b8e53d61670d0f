// The simulated unicycle robot (sim/unicycle_robot.h): limits, contact with the ground truth, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "hilbert_explorer/sim/unicycle_robot.h"

using namespace hilbert_explorer;

namespace {

constexpr double kPoseTol = 1e-9;

// A 10 m x 4 m world at 0.05 m, solid where wall_x <= x < wall_x + wall_thickness (cell centres).
std::shared_ptr<const GroundTruthGrid> wallWorld(double wall_x, double wall_thickness = 100.0) {
  GridGeometry g;
  g.resolution_m = 0.05;
  g.size_x = 200;
  g.size_y = 80;
  std::vector<std::uint8_t> solid(static_cast<std::size_t>(g.size_x * g.size_y), 0);
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const double x = g.cellCentre(ix, iy).x_m;
      solid[g.index(ix, iy)] = (x >= wall_x && x < wall_x + wall_thickness) ? 1 : 0;
    }
  }
  return std::make_shared<const GroundTruthGrid>(g, solid);
}

}  // namespace

TEST(UnicycleRobot, FullCircleReturnsToTheStart) {
  UnicycleRobot::Config c;
  c.limits.max_angular_speed_radps = 10.0;
  UnicycleRobot r(nullptr, {3.0, -1.0, 0.4}, c);
  const int steps = 400;
  for (int i = 0; i < steps; ++i) r.step({0.8, 0.5}, 2.0 * kPi / 0.5 / steps);
  EXPECT_NEAR(r.pose().x_m, 3.0, kPoseTol);
  EXPECT_NEAR(r.pose().y_m, -1.0, kPoseTol);
  EXPECT_NEAR(wrapAngle(r.pose().theta_rad - 0.4), 0.0, kPoseTol);
  EXPECT_NEAR(r.pathLengthM(), 2.0 * kPi * 0.8 / 0.5, 1e-9);
  EXPECT_NEAR(r.timeS(), 4.0 * kPi, 1e-9);
}

TEST(UnicycleRobot, ZeroCommandKeepsThePose) {
  UnicycleRobot r(wallWorld(8.0), {2.0, 2.0, 1.0});
  for (int i = 0; i < 10; ++i) {
    const auto s = r.step({0.0, 0.0}, 0.1);
    EXPECT_FALSE(s.blocked);
  }
  EXPECT_DOUBLE_EQ(r.pose().x_m, 2.0);
  EXPECT_DOUBLE_EQ(r.pose().y_m, 2.0);
  EXPECT_DOUBLE_EQ(r.pose().theta_rad, 1.0);
  EXPECT_EQ(r.pathLengthM(), 0.0);
}

TEST(UnicycleRobot, LimitsClamp) {
  UnicycleRobot::Config c;
  c.limits.max_linear_speed_mps = 1.0;
  c.limits.max_reverse_speed_mps = 0.25;
  c.limits.max_angular_speed_radps = 2.0;
  UnicycleRobot r(nullptr, {0, 0, 0}, c);
  auto s = r.step({5.0, -9.0}, 0.1);
  EXPECT_DOUBLE_EQ(s.applied.v_mps, 1.0);
  EXPECT_DOUBLE_EQ(s.applied.omega_radps, -2.0);
  EXPECT_NEAR(s.distance_m, 0.1, 1e-12);
  s = r.step({-3.0, 0.5}, 0.1);
  EXPECT_DOUBLE_EQ(s.applied.v_mps, -0.25);
  EXPECT_DOUBLE_EQ(s.applied.omega_radps, 0.5);
  EXPECT_NEAR(s.distance_m, 0.025, 1e-12);
}

TEST(UnicycleRobot, DriveIntoAWallStopsAtContact) {
  UnicycleRobot::Config c;
  c.radius_m = 0.2;
  UnicycleRobot r(wallWorld(5.0), {2.0, 2.0, 0.0}, c);
  std::size_t blocked = 0;
  for (int i = 0; i < 100; ++i) blocked += r.step({1.0, 0.0}, 0.1).blocked;
  // The wall's face is the boundary x = 5.0 (cells from 5.0 on are solid).
  EXPECT_LE(r.pose().x_m, 5.0 - c.radius_m);
  EXPECT_GE(r.pose().x_m, 5.0 - c.radius_m - c.contact_tolerance_m);
  EXPECT_EQ(r.collisionCount(), 1u);  // one event, however long it pushes
  EXPECT_EQ(r.blockedSteps(), blocked);
  EXPECT_GT(blocked, 50u);
  EXPECT_NEAR(r.pathLengthM(), r.pose().x_m - 2.0, 1e-9);
  // It can still turn away and leave: a new contact later is a second event.
  r.step({0.0, 1.5}, kPi / 1.5);
  EXPECT_FALSE(r.step({1.0, 0.0}, 0.5).blocked);
  EXPECT_LT(r.pose().x_m, 4.5);
  r.step({0.0, 1.5}, kPi / 1.5);
  for (int i = 0; i < 20; ++i) r.step({1.0, 0.0}, 0.1);
  EXPECT_EQ(r.collisionCount(), 2u);
}

TEST(UnicycleRobot, NeverPassesThroughAThinWall) {
  // One cell thick wall, one huge step that would jump over it.
  UnicycleRobot r(wallWorld(5.0, 0.05), {2.0, 2.0, 0.0});
  const auto s = r.step({1.0, 0.0}, 6.0);
  EXPECT_TRUE(s.blocked);
  EXPECT_LT(r.pose().x_m, 5.0 - 0.2 + 1e-12);
  // Along an arc too.
  UnicycleRobot arc(wallWorld(5.0, 0.05), {4.0, 1.0, 0.0});
  arc.step({1.0, 0.3}, 4.0);
  EXPECT_LT(arc.pose().x_m, 5.0 - 0.2 + 1e-12);
}

TEST(UnicycleRobot, AStepOfAnyLengthNeverTunnels) {
  // Steps so long that a per-sample cast to int would overflow (found in review: the robot ended
  // in the next room): the check covers the map's diagonal, so the wall still stops it.
  for (const double dt : {1e3, 4e8, 1e300}) {
    UnicycleRobot r(wallWorld(5.0, 0.05), {2.0, 2.0, 0.0});
    const auto s = r.step({1.0, 0.0}, dt);
    EXPECT_TRUE(s.blocked) << dt;
    EXPECT_LT(r.pose().x_m, 5.0 - 0.2 + 1e-9) << dt;
  }
  // A long step on a circle that fits in free space: one full circle is checked, the pose is the
  // exact arc end, and it takes no time.
  UnicycleRobot circle(wallWorld(100.0), {2.0, 2.0, 0.0});
  const double dt = 1e6 * 2.0 * kPi + 0.5 * kPi;  // a million turns and a quarter
  const auto s = circle.step({0.5, 1.0}, dt);      // radius 0.5 m
  EXPECT_FALSE(s.blocked);
  const Pose2 exact = integrateUnicycle({2.0, 2.0, 0.0}, 0.5, 1.0, dt);
  EXPECT_NEAR(circle.pose().x_m, exact.x_m, kPoseTol);
  EXPECT_NEAR(circle.pose().y_m, exact.y_m, kPoseTol);
}

TEST(UnicycleRobot, TinyContactToleranceStillTerminates) {
  UnicycleRobot::Config c;
  c.contact_tolerance_m = 1e-18;  // below double resolution at these coordinates
  UnicycleRobot r(wallWorld(5.0), {2.513, 2.0, 0.0}, c);
  const auto s = r.step({1.0, 0.0}, 5.0);
  EXPECT_TRUE(s.blocked);
  EXPECT_NEAR(r.pose().x_m, 4.8, 1e-9);
}

TEST(UnicycleRobot, TheMapBorderIsAWallForTheRobot) {
  UnicycleRobot r(wallWorld(100.0), {1.0, 2.0, kPi});
  r.step({1.0, 0.0}, 5.0);
  EXPECT_NEAR(r.pose().x_m, 0.2, 2e-4);
  EXPECT_EQ(r.collisionCount(), 1u);
}

TEST(UnicycleRobot, BadInputThrows) {
  EXPECT_THROW(UnicycleRobot(wallWorld(5.0), {5.1, 2.0, 0.0}), std::invalid_argument);  // in the wall
  try {
    UnicycleRobot(wallWorld(5.0), {4.9, 2.0, 0.0});  // overlaps the wall
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x=4.900"), std::string::npos) << e.what();
  }
  EXPECT_THROW(UnicycleRobot(wallWorld(5.0), {-3.0, 2.0, 0.0}), std::invalid_argument);  // outside
  UnicycleRobot r(nullptr, {0, 0, 0});
  EXPECT_THROW(r.step({std::nan(""), 0.0}, 0.1), std::invalid_argument);
  EXPECT_THROW(r.step({1.0, 0.0}, 0.0), std::invalid_argument);
  UnicycleRobot::Config c;
  c.radius_m = 0.0;
  try {
    UnicycleRobot bad(nullptr, {0, 0, 0}, c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("UnicycleRobot::Config::radius_m"), std::string::npos);
  }
}
