// The spin watch (spin_watch.h): staying in one spot for the timeout is a spin, once; moving on
// is never one; the way back follows the trail the robot drove, newest point first.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hilbert_explorer/explore/spin_watch.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kDtS = 0.05;
constexpr double kTolM = 1e-9;

// Drives `steps` steps of `step_m` along x from `x0` (heading turning as on the spot when
// step_m = 0); returns the times of the spins seen.
std::vector<double> drive(he::SpinWatch& w, double& t, double x0, double step_m, int steps) {
  std::vector<double> spins;
  for (int k = 0; k < steps; ++k, t += kDtS) {
    const he::Pose2 pose{x0 + k * step_m, 0.0, 1.5 * t};
    if (w.spinning(pose, t)) spins.push_back(t);
  }
  return spins;
}

TEST(SpinWatch, TurningOnTheSpotIsASpinAtTheTimeoutOnce) {
  he::SpinWatch w{he::SpinWatch::Config()};  // 10 s, 0.15 m
  double t = 0.0;
  const std::vector<double> s = drive(w, t, 0.0, 0.0, 300);  // 15 s in one spot
  ASSERT_EQ(s.size(), 1u);  // the watch starts afresh after a spin
  EXPECT_NEAR(s[0], 10.0, 1e-6);
}

TEST(SpinWatch, ARobotThatMovesOnOrATimeoutOfZeroNeverSpins) {
  he::SpinWatch moving{he::SpinWatch::Config()};
  double t = 0.0;
  EXPECT_TRUE(drive(moving, t, 0.0, 0.005, 2000).empty());  // 0.1 m/s for 100 s
  he::SpinWatch::Config c;
  c.timeout_s = 0.0;
  he::SpinWatch never{c};
  t = 0.0;
  EXPECT_TRUE(drive(never, t, 0.0, 0.0, 1000).empty());
}

TEST(SpinWatch, TheWayBackFollowsTheTrailNewestFirstForBackOutMetres) {
  he::SpinWatch w{he::SpinWatch::Config()};  // points 0.1 m apart, 1 m back
  double t = 0.0;
  drive(w, t, 0.0, 0.025, 200);  // 0 .. 4.975 m along x
  const he::Point2 here{4.975, 0.0};
  const std::vector<he::Point2> back = w.backOutPath(here);
  ASSERT_GE(back.size(), 3u);
  EXPECT_NEAR(back.front().x_m, here.x_m, kTolM);
  double behind_m = 0.0;
  for (std::size_t i = 1; i < back.size(); ++i) {
    EXPECT_LT(back[i].x_m, back[i - 1].x_m);  // backwards along the trail
    behind_m += std::hypot(back[i].x_m - back[i - 1].x_m, back[i].y_m - back[i - 1].y_m);
  }
  EXPECT_GE(behind_m, 1.0 - kTolM);
  EXPECT_LE(behind_m, 1.0 + 0.1 + kTolM);  // one trail spacing past it at most
  // The trail keeps its last trail_length_m / trail_spacing_m + 1 points: at least 3 m of path.
  EXPECT_EQ(w.trail().size(), 31u);
  EXPECT_GE(w.trail().back().x_m - w.trail().front().x_m, 3.0 - kTolM);
}

TEST(SpinWatch, NoTrailNoWayBackAndBadSettingsAreNamed) {
  he::SpinWatch w{he::SpinWatch::Config()};
  EXPECT_TRUE(w.backOutPath({0.0, 0.0}).empty());
  double t = 0.0;
  drive(w, t, 0.0, 0.0, 10);  // the trail is the spot the robot is on
  EXPECT_TRUE(w.backOutPath({0.0, 0.0}).empty());
  he::SpinWatch::Config c;
  c.max_motion_m = 0.0;
  try {
    he::SpinWatch bad{c};
    FAIL() << "accepted spin_max_motion_m 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("spin_max_motion_m"), std::string::npos) << e.what();
  }
  c = he::SpinWatch::Config();
  c.back_out_m = 5.0;  // longer than the trail kept
  EXPECT_THROW(he::SpinWatch{c}, std::invalid_argument);
}

}  // namespace
