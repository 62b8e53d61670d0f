// Point algebra (types.h): a property test over seeded random points that distance is symmetric,
// zero on a point, obeys the triangle inequality, and equals norm(a - b) to the bit, and that the
// operators compose as vectors do.
#include <gtest/gtest.h>

#include "hilbert_explorer/planning/rng.h"
#include "hilbert_explorer/types.h"

namespace he = hilbert_explorer;

TEST(Point2, DistanceIsAMetricAndTheNormOfTheDifference) {
  he::Rng rng(9);
  const auto uniform = [&rng](double lo, double hi) { return lo + (hi - lo) * rng.uniform01(); };
  constexpr double kTol = 1e-12;  // relative rounding of a few operations on coordinates of 1e3
  for (int n = 0; n < 2000; ++n) {
    const he::Point2 a{uniform(-1e3, 1e3), uniform(-1e3, 1e3)}, b{uniform(-1e3, 1e3), uniform(-1e3, 1e3)},
        c{uniform(-1e3, 1e3), uniform(-1e3, 1e3)};
    ASSERT_EQ(he::distance(a, b), he::norm(a - b));
    ASSERT_EQ(he::distance(a, b), he::distance(b, a));
    ASSERT_EQ(he::distance(a, a), 0.0);
    ASSERT_LE(he::distance(a, c), he::distance(a, b) + he::distance(b, c) + kTol * 3e3);
    const he::Point2 back = (a + b) - b;
    ASSERT_NEAR(back.x_m, a.x_m, kTol * 2e3);
    ASSERT_NEAR(back.y_m, a.y_m, kTol * 2e3);
    ASSERT_NEAR(he::norm(2.0 * a), 2.0 * he::norm(a), kTol * 3e3);
  }
}
