// Geometry on a binary grid mask (geometry/grid_mask.h) against brute-force oracles: the disc's
// cell offsets against the exact disc-square test, the fit mask against a disc test at every
// cell, ray casting against fine sampling along the ray.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "hilbert_explorer/geometry/grid_mask.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kRayTolM = 2e-3;  // the sampling step of the ray oracle

he::GridGeometry grid(int nx, int ny, double res) {
  he::GridGeometry g;
  g.resolution_m = res;
  g.size_x = nx;
  g.size_y = ny;
  return g;
}

// Cells solid with probability `p`, drawn from `seed`.
std::vector<std::uint8_t> randomCells(const he::GridGeometry& g, double p, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution wall(p);
  std::vector<std::uint8_t> solid(g.numCells(), 0);
  for (auto& c : solid) c = wall(rng) ? 1 : 0;
  return solid;
}

}  // namespace

TEST(GridMask, FootprintOffsetsAgreeWithTheDiskTest) {
  const he::GridGeometry g = grid(41, 41, 0.05);
  for (double r : {0.02, 0.026, 0.1, 0.2, 0.33}) {  // no exact ties (r = k * res / 2)
    const auto off = he::footprintOffsets(g.resolution_m, r);
    for (int dy = -20; dy <= 20; ++dy) {
      for (int dx = -20; dx <= 20; ++dx) {
        // One solid cell at (20 + dx, 20 + dy); the disc sits at cell (20, 20).
        std::vector<std::uint8_t> solid(41 * 41, 0);
        solid[g.index(20 + dx, 20 + dy)] = 1;
        const he::GridMask mask{g, solid.data()};
        const bool in = std::find(off.begin(), off.end(), std::make_pair(dx, dy)) != off.end();
        ASSERT_EQ(in, he::diskCollides(mask, g.cellCentre(20, 20), r)) << "r " << r << " offset " << dx << "," << dy;
      }
    }
  }
}

TEST(GridMask, FitMaskIsTheDiskTestAtEveryCell) {
  const he::GridGeometry g = grid(37, 29, 0.1);
  const std::vector<std::uint8_t> solid = randomCells(g, 0.06, 7);
  const he::GridMask mask{g, solid.data()};
  for (double r : {0.07, 0.18, 0.31}) {
    const cv::Mat fit = he::fitMask(mask, r);
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        ASSERT_EQ(fit.at<std::uint8_t>(iy, ix) != 0, !he::diskCollides(mask, g.cellCentre(ix, iy), r))
            << "r " << r << " cell " << ix << "," << iy;
      }
    }
  }
}

TEST(GridMask, CastRayMatchesFineSampling) {
  const he::GridGeometry g = grid(50, 40, 0.1);
  std::vector<std::uint8_t> solid = randomCells(g, 0.04, 11);
  solid[g.index(25, 20)] = 0;
  const he::GridMask mask{g, solid.data()};
  const he::Point2 origin = g.cellCentre(25, 20);
  const double max_range_m = 3.0;
  for (int k = 0; k < 72; ++k) {
    const double a = 2.0 * he::kPi * k / 72.0 + 0.013;
    double oracle = -1.0;
    for (double s = 0.0; s <= max_range_m; s += 1e-4) {
      const double x = origin.x_m + s * std::cos(a), y = origin.y_m + s * std::sin(a);
      const int ix = g.cellX(x), iy = g.cellY(y);
      if (!g.contains(ix, iy)) break;
      if (mask.solid(ix, iy)) {
        oracle = s;
        break;
      }
    }
    const std::optional<double> got = he::castRay(mask, origin, a, max_range_m);
    if (oracle < 0.0) {
      EXPECT_FALSE(got.has_value()) << "angle " << a;
    } else {
      ASSERT_TRUE(got.has_value()) << "angle " << a;
      EXPECT_NEAR(*got, oracle, kRayTolM) << "angle " << a;
    }
  }
}
