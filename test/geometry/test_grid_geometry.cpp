// gridCovering: the grid covers the box and its margin, on the lattice of its cell size, for random
// boxes (property test); impossible sizes are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hilbert_explorer/geometry/grid_geometry.h"

namespace he = hilbert_explorer;

namespace {
constexpr double kTol = 1e-9;  // round-off of origin / resolution
}  // namespace

TEST(GridCovering, CoversTheBoxAndItsMarginOnTheLattice) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-50.0, 50.0), size(0.0, 30.0), res(0.01, 0.5), margin(0.0, 2.0);
  for (int trial = 0; trial < 500; ++trial) {
    const he::Point2 lo{coord(rng), coord(rng)};
    const he::Point2 hi{lo.x_m + size(rng), lo.y_m + size(rng)};
    const double r = res(rng), m = margin(rng);
    const he::GridGeometry g = he::gridCovering(lo, hi, r, m);
    EXPECT_EQ(g.resolution_m, r);
    EXPECT_LE(g.origin_x_m, lo.x_m - m + kTol);
    EXPECT_LE(g.origin_y_m, lo.y_m - m + kTol);
    EXPECT_GE(g.origin_x_m + g.widthM(), hi.x_m + m - kTol);
    EXPECT_GE(g.origin_y_m + g.heightM(), hi.y_m + m - kTol);
    // No more than one cell of slack on each side, and the origin on the lattice of r.
    EXPECT_GT(g.origin_x_m, lo.x_m - m - r - kTol);
    EXPECT_LT(g.origin_x_m + g.widthM(), hi.x_m + m + 2.0 * r + kTol);
    EXPECT_NEAR(g.origin_x_m / r, std::round(g.origin_x_m / r), 1e-6);
  }
}

TEST(GridCovering, RefusesBadResolutionsAndHugeGrids) {
  EXPECT_THROW(he::gridCovering({0, 0}, {1, 1}, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(he::gridCovering({0, 0}, {1, 1}, std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(he::gridCovering({0, 0}, {1e6, 1e6}, 0.05, 0.0), std::invalid_argument);  // 4e14 cells
  EXPECT_NO_THROW(he::gridCovering({0, 0}, {100, 100}, 0.05, 1.0));
}
