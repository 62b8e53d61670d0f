// The stall watch (stall_watch.h): a command held without motion is a stall at the timeout, once;
// a robot that moves, a slow command, or a timeout of 0 never is.
#include <gtest/gtest.h>

#include "hilbert_explorer/explore/stall_watch.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kDtS = 0.05;

// Steps of `dt` with command `cmd`; the robot moves `motion_per_step_m` a step. Returns the times
// of the stalls seen within `duration_s`.
std::vector<double> watch(he::StallWatch& w, const he::VelocityCommand& cmd, double motion_per_step_m, double duration_s) {
  std::vector<double> stalls;
  he::Pose2 pose{0.0, 0.0, 0.0};
  for (int k = 0; k * kDtS <= duration_s + 1e-9; ++k) {
    if (w.stalled(pose, k * kDtS, cmd)) stalls.push_back(k * kDtS);
    pose.x_m += motion_per_step_m;
  }
  return stalls;
}

TEST(StallWatch, AHeldCommandWithoutMotionIsAStallAtTheTimeout) {
  he::StallWatch w{he::StallWatch::Config()};  // 1 s, 0.05 m/s, 0.02 m
  const std::vector<double> s = watch(w, {0.3, 0.0}, 0.0, 2.5);
  ASSERT_EQ(s.size(), 2u);  // at 1 s, and again 1 s after the watch started afresh
  EXPECT_NEAR(s[0], 1.0, 1e-9);
  EXPECT_NEAR(s[1], 2.05, 1e-9);
  he::StallWatch back{he::StallWatch::Config()};
  EXPECT_EQ(watch(back, {-0.3, 0.0}, 0.0, 1.2).size(), 1u);  // backwards too
}

TEST(StallWatch, MotionSlowCommandsAndATimeoutOfZeroAreNever) {
  he::StallWatch moving{he::StallWatch::Config()};
  EXPECT_TRUE(watch(moving, {0.3, 0.0}, 0.015, 5.0).empty());  // 0.3 m/s x 0.05 s
  he::StallWatch slow{he::StallWatch::Config()};
  EXPECT_TRUE(watch(slow, {0.04, 1.0}, 0.0, 5.0).empty());  // turning on the spot is not watched
  he::StallWatch::Config c;
  c.timeout_s = 0.0;
  he::StallWatch off(c);
  EXPECT_TRUE(watch(off, {0.3, 0.0}, 0.0, 5.0).empty());
  c.timeout_s = -1.0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

}  // namespace
