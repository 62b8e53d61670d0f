// Unicycle kinematics (control/unicycle.h): exact arcs that compose, the straight-line limit,
// and the angle wrap of types.h.
#include <gtest/gtest.h>

#include <cmath>

#include "hilbert_explorer/control/unicycle.h"

using namespace hilbert_explorer;

namespace {
constexpr double kPoseTol = 1e-9;
}  // namespace

TEST(Unicycle, StraightLine) {
  const Pose2 p = integrateUnicycle({1.0, 2.0, kPi / 4}, 2.0, 0.0, 1.5);
  EXPECT_NEAR(p.x_m, 1.0 + 3.0 / std::sqrt(2.0), kPoseTol);
  EXPECT_NEAR(p.y_m, 2.0 + 3.0 / std::sqrt(2.0), kPoseTol);
  EXPECT_NEAR(p.theta_rad, kPi / 4, kPoseTol);
}

TEST(Unicycle, ArcIsExactAndComposes) {
  // Quarter circle of radius 2 (v = 1, omega = 0.5, dt = pi): from (0,0,0) to (2, 2, pi/2).
  const Pose2 q = integrateUnicycle({0, 0, 0}, 1.0, 0.5, kPi);
  EXPECT_NEAR(q.x_m, 2.0, kPoseTol);
  EXPECT_NEAR(q.y_m, 2.0, kPoseTol);
  EXPECT_NEAR(q.theta_rad, kPi / 2, kPoseTol);
  Pose2 p{0, 0, 0};
  for (int i = 0; i < 1000; ++i) p = integrateUnicycle(p, 1.0, 0.5, kPi / 1000);
  EXPECT_NEAR(p.x_m, q.x_m, kPoseTol);
  EXPECT_NEAR(p.y_m, q.y_m, kPoseTol);
  // Tiny yaw rates take the series branch and agree with the straight line.
  const Pose2 t = integrateUnicycle({0, 0, 0}, 1.0, 1e-12, 1.0);
  EXPECT_NEAR(t.x_m, 1.0, 1e-12);
  EXPECT_NEAR(t.y_m, 0.5e-12, 1e-15);
}

TEST(Unicycle, WrapAngle) {
  EXPECT_NEAR(wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.5), -0.5, 1e-15);
  EXPECT_NEAR(wrapAngle(7.0), 7.0 - 2 * kPi, 1e-12);
}
