// The pure-pursuit follower on simple paths, driving the simulated unicycle on an empty plane.
#include <gtest/gtest.h>

#include <cmath>

#include "hilbert_explorer/control/pure_pursuit.h"
#include "hilbert_explorer/sim/unicycle_robot.h"

using namespace hilbert_explorer;

namespace {

constexpr double kDt = 0.05;

// Runs the follower on an obstacle-free plane; returns the robot.
UnicycleRobot follow(const std::vector<Point2>& path, const Pose2& start, double max_time_s, bool* done) {
  UnicycleRobot robot(nullptr, start);
  PurePursuit pp(path, PurePursuit::Config());
  while (!pp.done() && robot.timeS() < max_time_s) robot.step(pp.command(robot.pose()), kDt);
  *done = pp.done();
  return robot;
}

}  // namespace

TEST(PurePursuit, ReachesTheEndOfAnLShapedPath) {
  bool done = false;
  const UnicycleRobot r = follow({{0, 0}, {5, 0}, {5, 4}}, {0, 0, 0}, 60.0, &done);
  EXPECT_TRUE(done);
  EXPECT_NEAR(r.pose().x_m, 5.0, 0.1);
  EXPECT_NEAR(r.pose().y_m, 4.0, 0.1);
  EXPECT_LT(r.pathLengthM(), 9.5);
}

TEST(PurePursuit, TurnsAroundWhenFacingAway) {
  bool done = false;
  const UnicycleRobot r = follow({{0, 0}, {-3, 0}}, {0, 0, 0}, 60.0, &done);
  EXPECT_TRUE(done);
  EXPECT_NEAR(r.pose().x_m, -3.0, 0.1);
  EXPECT_NEAR(std::abs(r.pose().y_m), 0.0, 0.2);  // turned on the spot, not a wide loop
}

TEST(PurePursuit, FollowsALoopBackToItsStartInOrder) {
  // The goal equals the start: done only after going round.
  bool done = false;
  const UnicycleRobot r = follow({{0, 0}, {3, 0}, {3, 3}, {0, 3}, {0, 0}}, {0, 0, 0}, 120.0, &done);
  EXPECT_TRUE(done);
  EXPECT_GT(r.pathLengthM(), 10.0);
}

TEST(PurePursuit, CommandsRespectTheLimits) {
  PurePursuit::Config c;
  c.cruise_speed_mps = 0.7;
  c.max_angular_speed_radps = 0.8;
  PurePursuit pp({{0, 0}, {0.3, 1.0}, {5, 5}}, c);
  for (double th = -3.0; th <= 3.0; th += 0.25) {
    const VelocityCommand cmd = pp.command({0.0, 0.0, th});
    EXPECT_LE(std::abs(cmd.omega_radps), 0.8 + 1e-12);
    EXPECT_LE(cmd.v_mps, 0.7 + 1e-12);
    EXPECT_GE(cmd.v_mps, 0.0);
  }
}

TEST(PurePursuit, BadInput) {
  EXPECT_THROW(PurePursuit({}, PurePursuit::Config()), std::invalid_argument);
  PurePursuit::Config c;
  c.lookahead_m = 0.0;
  try {
    PurePursuit pp({{0, 0}}, c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("PurePursuit::Config::lookahead_m"), std::string::npos);
  }
}

namespace {
// Drives the L-shaped path (0,0) -> (2,0) -> (2,2) with the given look-ahead for every command
// (command() keeps the projection; commandWithLookahead steers); returns how close the robot came
// to the corner, and whether it arrived.
double cornerPass(double lookahead_m, bool* arrived) {
  UnicycleRobot robot(nullptr, {0.0, 0.0, 0.0});
  PurePursuit pp({{0, 0}, {2, 0}, {2, 2}}, PurePursuit::Config());
  double closest = 1e9;
  while (!pp.done() && robot.timeS() < 60.0) {
    const VelocityCommand usual = pp.command(robot.pose());
    robot.step(pp.done() ? usual : pp.commandWithLookahead(robot.pose(), lookahead_m), kDt);
    closest = std::min(closest, std::hypot(robot.pose().x_m - 2.0, robot.pose().y_m));
  }
  *arrived = pp.done();
  return closest;
}
}  // namespace

TEST(PurePursuit, AShorterLookaheadCutsTheCornerLess) {
  bool usual_done = false, tight_done = false;
  const double usual = cornerPass(PurePursuit::Config().lookahead_m, &usual_done);
  const double tight = cornerPass(0.2, &tight_done);
  EXPECT_TRUE(usual_done);
  EXPECT_TRUE(tight_done);
  EXPECT_LT(tight, 0.5 * usual) << "usual " << usual << " m, tight " << tight << " m from the corner";
  // The same look-ahead as the follower's own gives its own command.
  PurePursuit pp({{0, 0}, {2, 0}, {2, 2}}, PurePursuit::Config());
  const Pose2 at{1.5, 0.1, 0.3};
  const VelocityCommand a = pp.command(at);
  const VelocityCommand b = pp.commandWithLookahead(at, PurePursuit::Config().lookahead_m);
  EXPECT_DOUBLE_EQ(a.v_mps, b.v_mps);
  EXPECT_DOUBLE_EQ(a.omega_radps, b.omega_radps);
  EXPECT_DOUBLE_EQ(pp.commandWithLookahead(at, 0.0).v_mps, 0.0);  // no look-ahead, no command
}
