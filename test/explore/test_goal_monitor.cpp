// The explorer's progress checker (goal_monitor.h): progress restarts a goal's clock, a goal with
// none for the timeout is blacklisted, and neither replanning to the same goal nor swinging
// between two goals counts as progress.
#include <gtest/gtest.h>

#include "hilbert_explorer/explore/goal_monitor.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kTimeoutS = 30.0;

he::GoalMonitor monitor() {
  he::GoalMonitor::Config c;
  c.progress_timeout_s = kTimeoutS;
  c.progress_min_m = 0.25;
  c.blacklist_radius_m = 0.75;
  return he::GoalMonitor(c);
}

TEST(GoalMonitor, ProgressKeepsAGoalAndNoneBlacklistsItAfterTheTimeout) {
  he::GoalMonitor m = monitor();
  const he::Point2 goal{5.0, 0.0};
  m.adopted(goal, 10.0, 0.0);
  EXPECT_FALSE(m.timedOut(goal, 9.0, 20.0));   // 1 m nearer: progress at 20 s
  EXPECT_FALSE(m.timedOut(goal, 8.9, 49.0));   // 0.1 m is not progress; 29 s since the last
  EXPECT_TRUE(m.timedOut(goal, 8.9, 50.5));    // 30.5 s without
  ASSERT_EQ(m.blacklist().points.size(), 1u);
  EXPECT_TRUE(m.blacklist().contains({5.5, 0.3}));
  EXPECT_FALSE(m.blacklist().contains({6.0, 0.0}));
}

TEST(GoalMonitor, ReplanningToTheSameGoalIsNotProgress) {
  he::GoalMonitor m = monitor();
  m.adopted({5.0, 0.0}, 10.0, 0.0);
  m.adopted({5.3, 0.2}, 10.0, 15.0);  // a new plan to (nearly) the same goal: its clock runs on
  EXPECT_TRUE(m.timedOut({5.0, 0.0}, 10.0, 30.5));
}

TEST(GoalMonitor, SwingingBetweenTwoGoalsIsNotProgress) {
  he::GoalMonitor m = monitor();
  const he::Point2 a{5.0, 0.0}, b{-5.0, 0.0};
  bool blacklisted = false;
  // Each choice undoes the other: the path to go swings between 4 and 6 m for either goal.
  for (int k = 0; k < 40 && !blacklisted; ++k) {
    const double t = 2.0 * k;
    const he::Point2& g = (k % 2 == 0) ? a : b;
    if (k < 2) m.adopted(g, 6.0, t);
    blacklisted = m.timedOut(g, k % 4 < 2 ? 6.0 : 4.0, t);
  }
  EXPECT_TRUE(blacklisted);
  ASSERT_FALSE(m.blacklist().points.empty());
  EXPECT_LE(m.blacklist().points.size(), 1u);
}

TEST(GoalMonitor, AGoalNotCurrentForTheTimeoutStartsAfresh) {
  he::GoalMonitor m = monitor();
  m.adopted({5.0, 0.0}, 10.0, 0.0);
  EXPECT_FALSE(m.timedOut({5.0, 0.0}, 10.0, 100.0));  // not current since 0 s: a fresh record
  EXPECT_TRUE(m.blacklist().points.empty());
}

TEST(GoalMonitor, AGoalReachedAgainFromTheSameSpotAfterAFreshScanIsGivenUp) {
  he::GoalMonitor m = monitor();
  const he::Point2 goal{5.0, 0.0}, here{4.9, 0.0};
  EXPECT_FALSE(m.reachedUnresolved(goal, here, 10, 0.0));    // the first arrival
  EXPECT_FALSE(m.reachedUnresolved(goal, here, 10, 1.5));    // again, but no scan integrated since
  EXPECT_FALSE(m.reachedUnresolved(goal, here, 11, 0.5));    // a fresh scan, but within the dwell
  EXPECT_TRUE(m.reachedUnresolved({5.1, 0.1}, {4.95, 0.05}, 11, 1.0));  // the same goal and spot, a fresh scan, 1 s on
  ASSERT_EQ(m.blacklist().points.size(), 1u);
  EXPECT_TRUE(m.blacklist().contains(goal));
  EXPECT_FALSE(m.reachedUnresolved(goal, here, 12, 2.0));    // a fresh record after giving up
}

TEST(GoalMonitor, ReachingANewGoalOrTheSameFromElsewhereIsNotUnresolved) {
  he::GoalMonitor m = monitor();
  EXPECT_FALSE(m.reachedUnresolved({5.0, 0.0}, {4.9, 0.0}, 10, 0.0));
  EXPECT_FALSE(m.reachedUnresolved({8.0, 0.0}, {4.95, 0.0}, 11, 2.0));  // a frontier that receded: another goal
  EXPECT_FALSE(m.reachedUnresolved({8.0, 0.0}, {7.5, 0.0}, 12, 4.0));   // the same goal from 2.5 m farther on
  EXPECT_TRUE(m.blacklist().points.empty());
}

}  // namespace
