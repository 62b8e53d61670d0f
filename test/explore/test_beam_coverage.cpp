// Beam coverage (beam_coverage.h) against a brute-force oracle (the union of the scan's triangles),
// and what it does to the map view: behind a pillar, where the map's smoothing reads free although
// no beam looked, the view holds unknown space and a frontier, and nowhere else does anything change.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/beam_coverage.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/planning/rng.h"

namespace he = hilbert_explorer;

namespace {

constexpr double kRes = 0.1;
constexpr double kMaxRangeM = 8.0;

// Whether p lies in the triangle (a, b, c), within `tol_m` of it.
bool inTriangle(const he::Point2& p, const he::Point2& a, const he::Point2& b, const he::Point2& c, double tol_m) {
  const auto side = [](const he::Point2& u, const he::Point2& v, const he::Point2& q) {
    const double len = std::hypot(v.x_m - u.x_m, v.y_m - u.y_m);
    const double cross = (v.x_m - u.x_m) * (q.y_m - u.y_m) - (v.y_m - u.y_m) * (q.x_m - u.x_m);
    return len > 0.0 ? cross / len : 0.0;  // signed distance from the line u-v
  };
  const double s = side(a, b, c) >= 0.0 ? 1.0 : -1.0;  // orientation
  return s * side(a, b, p) >= -tol_m && s * side(b, c, p) >= -tol_m && s * side(c, a, p) >= -tol_m;
}

TEST(BeamCoverage, CoversTheScansTrianglesAndNothingFarFromThem) {
  he::Rng rng(3);
  he::LaserScan s;
  s.T_map_sensor = {1.23, -0.71, 0.4};
  s.angle_min_rad = -he::kPi;
  s.angle_increment_rad = 2.0 * he::kPi / 90.0;
  s.range_max_m = kMaxRangeM;
  // Single invalid beams (bridged by their neighbours) and a run of four (a gap left open).
  for (int i = 0; i < 90; ++i) s.ranges_m.push_back(i % 17 == 5 || (i >= 60 && i < 64) ? std::nan("") : 0.5 + 6.0 * rng.uniform01());
  s.ranges_m[40] = kMaxRangeM;  // no return: ends at the no-return length
  he::BeamCoverage cov(kRes, 16);
  cov.addScan(s, kMaxRangeM, 3.0, 0.0);
  std::vector<he::Point2> ends(90);
  std::vector<bool> valid(90);
  for (int i = 0; i < 90; ++i) {
    valid[i] = std::isfinite(s.ranges_m[i]);
    const double r = i == 40 ? 3.0 : s.ranges_m[i];
    const double a = s.beamAngleInMapRad(i);
    ends[i] = {s.T_map_sensor.x_m + r * std::cos(a), s.T_map_sensor.y_m + r * std::sin(a)};
  }
  std::size_t inside = 0;
  for (int iy = -100; iy <= 100; ++iy) {
    for (int ix = -100; ix <= 100; ++ix) {
      const he::Point2 c{(ix + 0.5) * kRes, (iy + 0.5) * kRes};
      bool strictly = false, near = false;
      for (int i = 0; i < 90; ++i) {
        if (!valid[i]) continue;
        int j = (i + 1) % 90;
        while (!valid[j]) j = (j + 1) % 90;
        if ((j + 90 - i) % 90 > 3) continue;  // more than two invalid beams between: not bridged
        strictly = strictly || inTriangle(c, s.T_map_sensor.position(), ends[i], ends[j], -0.01);
        near = near || inTriangle(c, s.T_map_sensor.position(), ends[i], ends[j], kRes * std::sqrt(2.0));
      }
      inside += strictly ? 1 : 0;
      if (strictly) {
        EXPECT_TRUE(cov.covered(c)) << c.x_m << ", " << c.y_m;
      }
      if (!near) {
        EXPECT_FALSE(cov.covered(c)) << c.x_m << ", " << c.y_m;
      }
    }
  }
  EXPECT_GT(inside, 1000u);
  // The footprint disc is covered; a scan with only invalid beams adds nothing else.
  he::BeamCoverage disc(kRes, 16);
  he::LaserScan blind = s;
  for (double& r : blind.ranges_m) r = std::nan("");
  disc.addScan(blind, kMaxRangeM, 3.0, 0.2);
  EXPECT_TRUE(disc.covered({1.23 + 0.15, -0.71}));
  EXPECT_FALSE(disc.covered({1.23 + 0.35, -0.71}));
  EXPECT_LE(disc.coveredCells(), 16u);
}

// A 0.2 m pillar 1.2 m in front of the sensor in a small closed room (the TurtleBot3 world's
// arena and pillars): the shadow behind it is under 0.5 m wide up to the wall, and the map's
// smoothing closes it. Without the coverage the view reads it free and no frontier shows there;
// with it the shadow is unknown, a frontier runs along it, and nothing else in the room changes.
TEST(BeamCoverage, TheShadowBehindAPillarIsUnknownInTheView) {
  const he::Point2 pillar{2.8, 3.0};
  const auto world = he::explore_test::paintWorld(6.0, 6.0, {{0.5, 1.0, 4.5, 5.0}}, {{2.7, 2.9, 2.9, 3.1}});
  const he::Pose2 pose{1.6, 3.0, 0.0};
  const he::RealTimeHilbertMap map = he::explore_test::scannedMap(*world, {pose});
  he::LaserScanner laser;
  he::BeamCoverage cov(he::Explorer::Config().map.map.resolution_m, 32);
  cov.addScan(laser.scan(*world, pose), kMaxRangeM, kMaxRangeM, 0.2);
  const he::MapViewConfig config;
  const he::MapView with(map.map(), nullptr, config, 1.0, {}, &cov);
  const he::MapView without(map.map(), nullptr, config, 1.0, {});
  // The pillar and its shadow, grown by the kernel's reach (0.25 m): where the two may differ.
  const auto nearTheShadow = [&](const he::Point2& c) {
    const double dx = c.x_m - pose.x_m, dy = c.y_m - pose.y_m, len = std::hypot(dx, dy);
    const double t = std::clamp(((pillar.x_m - pose.x_m) * dx + (pillar.y_m - pose.y_m) * dy) / (len * len), 0.0, 1.0);
    return c.x_m > pillar.x_m - 0.4 && std::hypot(pose.x_m + t * dx - pillar.x_m, pose.y_m + t * dy - pillar.y_m) < 0.1 + 0.25;
  };
  std::size_t hidden_free = 0, changed_elsewhere = 0;
  for (int iy = 0; iy < with.geometry().size_y; ++iy) {
    for (int ix = 0; ix < with.geometry().size_x; ++ix) {
      const he::Point2 c = with.geometry().cellCentre(ix, iy);
      // The frontiers' classes (map_view.h): motion keeps the map's own.
      const auto cls = [&](const he::MapView& v) {
        return static_cast<he::CellClass>(v.frontierClasses().at<std::uint8_t>(v.geometry().cellY(c.y_m), v.geometry().cellX(c.x_m)));
      };
      const he::CellClass a = cls(with), b = cls(without);
      EXPECT_EQ(with.classAt(c), without.classAt(c));
      const bool inside = c.x_m > 0.6 && c.x_m < 4.4 && c.y_m > 1.1 && c.y_m < 4.9;
      if (!inside) continue;
      if (nearTheShadow(c)) {
        hidden_free += b == he::CellClass::kFree && a == he::CellClass::kUnknown ? 1 : 0;
      } else {
        changed_elsewhere += a != b ? 1 : 0;
      }
    }
  }
  EXPECT_GT(hidden_free, 5u) << "the smoothing read free where no beam was";
  EXPECT_EQ(changed_elsewhere, 0u) << "the coverage changes the shadow, not the room";
  const auto behindThePillar = [&](const he::MapView& v) {
    for (const he::Frontier& fr : he::detectFrontiers(v).frontiers) {
      for (const std::int32_t cell : fr.cells) {
        const he::Point2 c = v.geometry().cellCentre(cell % v.geometry().size_x, cell / v.geometry().size_x);
        if (nearTheShadow(c) && c.x_m > pillar.x_m) return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(behindThePillar(with));
  EXPECT_FALSE(behindThePillar(without));
}

}  // namespace
