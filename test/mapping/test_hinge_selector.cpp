// HingeSelector: hull / box / all modes against brute-force oracles (an independent convex hull,
// exact distances, crossing-number point-in-polygon), rigid-motion invariance, degenerate scans.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hilbert_explorer/mapping/hinge_selector.h"
#include "mapping/room_world.h"

namespace he = hilbert_explorer;
using he::kPi;
using he::rt_test::RoomWorld;

namespace {

// Hinges / sample points closer than this to a region's boundary are not judged: the selector and
// the oracle may legitimately round them to different sides.
constexpr double kBoundaryTolM = 1e-6;
// Relative tolerance on region areas after a rigid motion: OpenCV's hull is computed in float, so
// a vertex with a tiny turn may be kept in one pose and dropped in the other (the selector then
// widens the margin by the measured excess, ~1e-6 m).
constexpr double kAreaRelTol = 1e-6;

// ---- oracles (independent of the library) --------------------------------------------------------

double cross(const he::Point2& o, const he::Point2& a, const he::Point2& b) {
  return (a.x_m - o.x_m) * (b.y_m - o.y_m) - (a.y_m - o.y_m) * (b.x_m - o.x_m);
}

// Andrew's monotone chain, CCW, collinear points dropped.
std::vector<he::Point2> oracleHull(std::vector<he::Point2> p) {
  std::sort(p.begin(), p.end(), [](const he::Point2& a, const he::Point2& b) {
    return a.x_m < b.x_m || (a.x_m == b.x_m && a.y_m < b.y_m);
  });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const he::Point2& a, const he::Point2& b) { return a.x_m == b.x_m && a.y_m == b.y_m; }),
          p.end());
  if (p.size() < 3) return p;
  std::vector<he::Point2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double segDist(const he::Point2& q, const he::Point2& a, const he::Point2& b) {
  const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m, l2 = ex * ex + ey * ey;
  const double t = l2 > 0 ? std::clamp(((q.x_m - a.x_m) * ex + (q.y_m - a.y_m) * ey) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(q.x_m - a.x_m - t * ex, q.y_m - a.y_m - t * ey);
}

double boundaryDist(const he::Point2& q, const std::vector<he::Point2>& poly) {
  if (poly.size() == 1) return std::hypot(q.x_m - poly[0].x_m, q.y_m - poly[0].y_m);
  double d = 1e300;
  for (std::size_t k = 0; k < poly.size(); ++k) d = std::min(d, segDist(q, poly[k], poly[(k + 1) % poly.size()]));
  return d;
}

// Crossing-number point-in-polygon (works for any simple polygon).
bool insidePolygon(const he::Point2& q, const std::vector<he::Point2>& poly) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const he::Point2 &a = poly[i], &b = poly[j];
    if ((a.y_m > q.y_m) != (b.y_m > q.y_m) &&
        q.x_m < (b.x_m - a.x_m) * (q.y_m - a.y_m) / (b.y_m - a.y_m) + a.x_m) {
      in = !in;
    }
  }
  return in;
}

// Exact distance from q to the convex hull (0 inside).
double hullDist(const he::Point2& q, const std::vector<he::Point2>& hull) {
  if (hull.size() >= 3 && insidePolygon(q, hull)) return 0.0;
  return boundaryDist(q, hull);
}

std::vector<he::Point2> positions(const std::vector<he::LabelledPoint>& pts) {
  std::vector<he::Point2> out;
  for (const auto& p : pts) out.push_back({p.x_m, p.y_m});
  return out;
}

he::SparseBhm::Config bhmConfig() { return he::SparseBhm::Config{}; }

he::HingeSelector selector(he::HingeSelectionMode mode, double margin_m = -1.0) {
  he::HingeSelector::Config c;
  c.mode = mode;
  if (margin_m >= 0.0) c.hull_margin_m = margin_m;
  return he::HingeSelector(c, bhmConfig());
}

// A 180-degree scan in a room with two boxes, from a pose that sees walls and boxes.
struct ScanFixture {
  RoomWorld world{12.0, 8.0, {{6.0, 2.0, 7.5, 5.0}, {2.0, 5.5, 3.0, 6.5}}};
  he::Pose2 pose{3.1, 2.7, 0.4};
  std::vector<he::LabelledPoint> points = he::rt_test::trainingPoints(world.scan(pose, 181, kPi, 10.0));
  he::Point2 origin{pose.x_m, pose.y_m};
};

// Every lattice hinge in the (grown) bounding box of a region.
template <typename F>
void forLatticeAround(const he::ConvexRegion& r, double s, double grow_m, F&& f) {
  const auto i0 = static_cast<std::int32_t>(std::floor((r.minX() - grow_m) / s));
  const auto i1 = static_cast<std::int32_t>(std::ceil((r.maxX() + grow_m) / s));
  const auto j0 = static_cast<std::int32_t>(std::floor((r.minY() - grow_m) / s));
  const auto j1 = static_cast<std::int32_t>(std::ceil((r.maxY() + grow_m) / s));
  for (std::int32_t j = j0; j <= j1; ++j) {
    for (std::int32_t i = i0; i <= i1; ++i) f(he::HingeIndex{i, j}, he::Point2{i * s, j * s});
  }
}

}  // namespace

TEST(HingeSelector, ParsesAndNamesModes) {
  for (const auto m : {he::HingeSelectionMode::kHull, he::HingeSelectionMode::kBox, he::HingeSelectionMode::kAll}) {
    EXPECT_EQ(he::parseHingeSelectionMode(he::toString(m)), m);
  }
  try {
    he::parseHingeSelectionMode("convex");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'convex'"), std::string::npos) << e.what();
  }
}

TEST(HingeSelector, ConfigValidationNamesTheField) {
  const auto expectField = [](he::HingeSelector::Config c, const std::string& field) {
    try {
      he::HingeSelector(c, bhmConfig());
      FAIL() << "expected std::invalid_argument for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  he::HingeSelector::Config c;
  c.hull_margin_m = -0.1;
  expectField(c, "HingeSelector::Config::hull_margin_m");
  c = {};
  c.sensing_radius_m = 0.0;
  expectField(c, "HingeSelector::Config::sensing_radius_m");
  c = {};
  c.max_arc_step_rad = 2.0;
  expectField(c, "HingeSelector::Config::max_arc_step_rad");
}

TEST(HingeSelector, DefaultMarginIsTheKernelRadius) {
  const auto sel = selector(he::HingeSelectionMode::kHull);
  EXPECT_DOUBLE_EQ(sel.marginM(), bhmConfig().cutoffRadius());
  EXPECT_DOUBLE_EQ(selector(he::HingeSelectionMode::kHull, 0.8).marginM(), 0.8);
}

TEST(HingeSelector, HullSelectionMatchesPointInPolygonOracle) {
  const ScanFixture f;
  ASSERT_GT(f.points.size(), 100u);
  const auto s = selector(he::HingeSelectionMode::kHull);
  const he::HingeSelection sel = s.select(f.points, f.origin);
  const auto& poly = sel.selection_region.vertices();
  ASSERT_GE(poly.size(), 3u);
  std::size_t inside = 0, judged = 0;
  forLatticeAround(sel.selection_region, bhmConfig().hinge_spacing_m, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
    if (boundaryDist(p, poly) < kBoundaryTolM) return;
    const bool oracle = insidePolygon(p, poly);
    EXPECT_EQ(sel.isSelected(h), oracle) << "hinge " << h.i << "," << h.j;
    inside += oracle ? 1 : 0;
    ++judged;
  });
  EXPECT_GT(inside, 100u);
  EXPECT_GT(judged, inside);
  EXPECT_EQ(sel.hinges.size(), inside);  // no hinge on the boundary here
}

TEST(HingeSelector, HullRegionBracketsTheExactEnlargedHull) {
  const ScanFixture f;
  const auto s = selector(he::HingeSelectionMode::kHull);
  const he::HingeSelection sel = s.select(f.points, f.origin);
  const std::vector<he::Point2> hull = oracleHull(positions(f.points));
  const double m = s.marginM();
  const double outer = m / std::cos(0.5 * s.config().max_arc_step_rad);  // circumscribed polygon's reach
  const double rc = bhmConfig().cutoffRadius();
  std::size_t reached = 0;
  forLatticeAround(sel.selection_region, bhmConfig().hinge_spacing_m, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
    const double d = hullDist(p, hull);
    if (d <= m - kBoundaryTolM) {
      EXPECT_TRUE(sel.isSelected(h)) << "inside the enlarged hull: " << h.i << "," << h.j;
    }
    if (d > outer + kBoundaryTolM) {
      EXPECT_FALSE(sel.isSelected(h)) << "beyond it: " << h.i << "," << h.j;
    }
    // Every hinge whose kernel reaches a training point is selected.
    for (const auto& q : f.points) {
      if (std::hypot(q.x_m - p.x_m, q.y_m - p.y_m) <= rc) {
        EXPECT_TRUE(sel.isSelected(h)) << "reached hinge not selected: " << h.i << "," << h.j;
        ++reached;
        break;
      }
    }
  });
  EXPECT_GT(reached, 100u);
}

// Clouds whose points lie mostly inside the hull (left out before OpenCV's hull is taken), all on
// it (a circle), on a lattice (ties in every extreme direction), or in a thin sliver: the region
// still brackets the oracle's exact enlarged hull of all the points.
TEST(HingeSelector, ManyPointCloudsOfEveryShapeGiveTheOraclesHull) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<he::LabelledPoint>> clouds(4);
  for (int k = 0; k < 400; ++k) clouds[0].push_back({3.0 + 2.5 * u(rng), -1.0 + 1.5 * u(rng), k % 2 == 0});
  for (int k = 0; k < 300; ++k) {
    const double a = 2.0 * kPi * k / 300.0;
    clouds[1].push_back({1.0 + 2.0 * std::cos(a), 2.0 + 2.0 * std::sin(a), true});
  }
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 12; ++j) clouds[2].push_back({-2.0 + 0.25 * i, 0.5 + 0.25 * j, false});
  }
  for (int k = 0; k < 200; ++k) {
    const double t = 0.5 * (u(rng) + 1.0);
    clouds[3].push_back({-3.0 + 6.0 * t, 1.0 + 0.7 * t + 1e-3 * u(rng), true});
  }
  const auto s = selector(he::HingeSelectionMode::kHull);
  const double m = s.marginM(), outer = m / std::cos(0.5 * s.config().max_arc_step_rad);
  for (std::size_t c = 0; c < clouds.size(); ++c) {
    const he::HingeSelection sel = s.select(clouds[c], {0.0, 0.0});
    const std::vector<he::Point2> hull = oracleHull(positions(clouds[c]));
    EXPECT_LT(sel.margin_m - m, 1e-5) << "cloud " << c;  // the round-off excess stays tiny
    std::size_t inside = 0;
    forLatticeAround(sel.selection_region, bhmConfig().hinge_spacing_m, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
      const double d = hullDist(p, hull);
      if (d <= m - kBoundaryTolM) {
        EXPECT_TRUE(sel.isSelected(h)) << "cloud " << c << ": inside the enlarged hull: " << h.i << "," << h.j;
        ++inside;
      }
      if (d > outer + kBoundaryTolM) {
        EXPECT_FALSE(sel.isSelected(h)) << "cloud " << c << ": beyond it: " << h.i << "," << h.j;
      }
    });
    EXPECT_GT(inside, 20u) << "cloud " << c;
  }
}

TEST(HingeSelector, RepredictionRegionCoversEveryInfluencedCell) {
  // A cell's prediction can change if it lies within r_c of a hinge within r_c of a point: within
  // 2 r_c of a point. Every such cell centre must be in the re-prediction region.
  const ScanFixture f;
  const auto s = selector(he::HingeSelectionMode::kHull);
  const he::HingeSelection sel = s.select(f.points, f.origin);
  const double rc = bhmConfig().cutoffRadius();
  const double cell = 0.1;
  std::size_t influenced = 0;
  const he::ConvexRegion& r = sel.reprediction_region;
  for (double y = std::floor(r.minY()) - 1.0; y < r.maxY() + 1.0; y += cell) {
    for (double x = std::floor(r.minX()) - 1.0; x < r.maxX() + 1.0; x += cell) {
      bool near = false;
      for (const auto& q : f.points) near = near || std::hypot(q.x_m - x, q.y_m - y) <= 2.0 * rc;
      if (!near) continue;
      ++influenced;
      EXPECT_TRUE(r.contains(x, y)) << x << "," << y;
    }
  }
  EXPECT_GT(influenced, 1000u);
  // And it is the hull grown by 2 r_c (not much more).
  const std::vector<he::Point2> hull = oracleHull(positions(f.points));
  for (const auto& v : r.vertices()) EXPECT_LE(hullDist(v, hull), 2.0 * rc / std::cos(kPi / 16) + kBoundaryTolM);
}

TEST(HingeSelector, InvariantUnderRotationAndTranslation) {
  const ScanFixture f;
  const auto s = selector(he::HingeSelectionMode::kHull);
  const he::HingeSelection a = s.select(f.points, f.origin);
  const double th = 0.7, tx = 12.3, ty = -4.1;
  const auto T = [&](const he::Point2& p) {
    return he::Point2{std::cos(th) * p.x_m - std::sin(th) * p.y_m + tx, std::sin(th) * p.x_m + std::cos(th) * p.y_m + ty};
  };
  std::vector<he::LabelledPoint> moved = f.points;
  for (auto& p : moved) {
    const he::Point2 q = T({p.x_m, p.y_m});
    p.x_m = q.x_m;
    p.y_m = q.y_m;
  }
  const he::HingeSelection b = s.select(moved, T(f.origin));
  EXPECT_NEAR(b.selection_region.area(), a.selection_region.area(), kAreaRelTol * a.selection_region.area());
  EXPECT_NEAR(b.reprediction_region.area(), a.reprediction_region.area(), kAreaRelTol * a.reprediction_region.area());
  std::mt19937 rng(7);
  const auto& ra = a.reprediction_region;
  std::uniform_real_distribution<double> ux(ra.minX() - 1.0, ra.maxX() + 1.0), uy(ra.minY() - 1.0, ra.maxY() + 1.0);
  std::size_t judged = 0;
  for (int k = 0; k < 4000; ++k) {
    const he::Point2 q{ux(rng), uy(rng)};
    const he::Point2 tq = T(q);
    if (boundaryDist(q, a.selection_region.vertices()) >= kBoundaryTolM) {
      EXPECT_EQ(a.selection_region.contains(q.x_m, q.y_m), b.selection_region.contains(tq.x_m, tq.y_m));
      ++judged;
    }
    if (boundaryDist(q, ra.vertices()) >= kBoundaryTolM) {
      EXPECT_EQ(ra.contains(q.x_m, q.y_m), b.reprediction_region.contains(tq.x_m, tq.y_m));
    }
  }
  EXPECT_GT(judged, 3900u);

  // A translation by whole lattice steps shifts the selected hinges by exactly those steps.
  const double sp = bhmConfig().hinge_spacing_m;
  const int di = 40, dj = -12;
  std::vector<he::LabelledPoint> shifted = f.points;
  for (auto& p : shifted) {
    p.x_m += di * sp;
    p.y_m += dj * sp;
  }
  const he::HingeSelection c = s.select(shifted, {f.origin.x_m + di * sp, f.origin.y_m + dj * sp});
  EXPECT_EQ(c.hinges.size(), a.hinges.size());
  a.hinges.forEach([&](const he::HingeIndex& h) {
    const he::Point2 p{h.i * sp, h.j * sp};
    if (boundaryDist(p, a.selection_region.vertices()) < kBoundaryTolM) return;
    EXPECT_TRUE(c.isSelected({h.i + di, h.j + dj})) << h.i << "," << h.j;
  });
}

TEST(HingeSelector, EmptyScanSelectsNothing) {
  for (const auto mode : {he::HingeSelectionMode::kHull, he::HingeSelectionMode::kBox}) {
    const he::HingeSelection sel = selector(mode).select({}, {1.0, 2.0});
    EXPECT_TRUE(sel.selection_region.empty());
    EXPECT_TRUE(sel.reprediction_region.empty());
    EXPECT_EQ(sel.hinges.size(), 0u);
    EXPECT_FALSE(sel.isSelected({4, 8}));
    EXPECT_FALSE(sel.reprediction_region.contains(1.0, 2.0));
    EXPECT_EQ(sel.hull_points, 0u);
  }
  const he::HingeSelection all = selector(he::HingeSelectionMode::kAll).select({}, {1.0, 2.0});
  EXPECT_TRUE(all.isSelected({4, 8}));
  EXPECT_TRUE(all.repredictEverything());
  EXPECT_TRUE(all.reprediction_region.empty());
}

TEST(HingeSelector, SinglePointGivesADiscOfHinges) {
  const auto s = selector(he::HingeSelectionMode::kHull);
  const double m = s.marginM(), outer = m / std::cos(kPi / 16), sp = bhmConfig().hinge_spacing_m;
  for (const std::size_t copies : {std::size_t{1}, std::size_t{5}}) {  // one point, or one point repeated
    const std::vector<he::LabelledPoint> pts(copies, he::LabelledPoint{3.13, -1.07, true});
    const he::HingeSelection sel = s.select(pts, {0.0, 0.0});
    EXPECT_GE(sel.selection_region.area(), kPi * m * m);
    EXPECT_LE(sel.selection_region.area(), kPi * outer * outer);
    std::size_t within = 0;
    forLatticeAround(sel.selection_region, sp, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
      const double d = std::hypot(p.x_m - 3.13, p.y_m + 1.07);
      if (d <= m) {
        EXPECT_TRUE(sel.isSelected(h));
        ++within;
      }
      if (d > outer) {
        EXPECT_FALSE(sel.isSelected(h));
      }
    });
    EXPECT_GE(within, static_cast<std::size_t>(std::floor(0.8 * kPi * m * m / (sp * sp))));  // not vacuous
  }
}

TEST(HingeSelector, CollinearPointsGiveAStadium) {
  const auto s = selector(he::HingeSelectionMode::kHull);
  const double m = s.marginM(), outer = m / std::cos(kPi / 16), sp = bhmConfig().hinge_spacing_m;
  // On a line (with irrational-ish slope, so round-off puts some points a hair off it), and two points.
  std::vector<std::vector<he::LabelledPoint>> cases(2);
  for (int k = 0; k <= 40; ++k) cases[0].push_back({1.0 + 0.173 * k, 2.0 + 0.311 * 0.173 * k, k % 3 == 0});
  cases[1] = {{-2.0, 5.0, true}, {4.0, 1.0, false}};
  for (const auto& pts : cases) {
    const he::HingeSelection sel = s.select(pts, {0.0, 0.0});
    const he::Point2 a{pts.front().x_m, pts.front().y_m}, b{pts.back().x_m, pts.back().y_m};
    std::size_t within = 0;
    forLatticeAround(sel.selection_region, sp, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
      const double d = segDist(p, a, b);
      if (d <= m - kBoundaryTolM) {
        EXPECT_TRUE(sel.isSelected(h)) << h.i << "," << h.j;
        ++within;
      }
      if (d > outer + kBoundaryTolM) {
        EXPECT_FALSE(sel.isSelected(h)) << h.i << "," << h.j;
      }
    });
    const double len = std::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    EXPECT_GT(within, static_cast<std::size_t>(0.8 * (2 * m * len + kPi * m * m) / (sp * sp)));
    EXPECT_NEAR(sel.selection_region.area(), 2 * m * len + kPi * m * m, 0.05 * (2 * m * len + kPi * m * m));
  }
}

TEST(HingeSelector, ZeroMarginSelectsTheHullItself) {
  const auto s = selector(he::HingeSelectionMode::kHull, 0.0);
  const double sp = bhmConfig().hinge_spacing_m;
  // A point exactly on a hinge selects just that hinge.
  const he::HingeSelection one = s.select({{4 * sp, -3 * sp, true}}, {0.0, 0.0});
  EXPECT_EQ(one.hinges.size(), 1u);
  EXPECT_TRUE(one.isSelected({4, -3}));
  // A triangle selects the hinges inside it (oracle: crossing number on the triangle).
  const std::vector<he::LabelledPoint> tri{{0.1, 0.1, true}, {3.05, 0.4, true}, {1.2, 2.7, false}};
  const he::HingeSelection sel = s.select(tri, {0.0, 0.0});
  const std::vector<he::Point2> poly{{0.1, 0.1}, {3.05, 0.4}, {1.2, 2.7}};
  std::size_t inside = 0;
  forLatticeAround(sel.selection_region, sp, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
    if (boundaryDist(p, poly) < kBoundaryTolM) return;
    EXPECT_EQ(sel.isSelected(h), insidePolygon(p, poly));
    inside += insidePolygon(p, poly) ? 1 : 0;
  });
  EXPECT_EQ(sel.hinges.size(), inside);
  EXPECT_GT(inside, 20u);
}

TEST(HingeSelector, BoxModeSelectsTheGrownBoundingBox) {
  const ScanFixture f;
  const auto s = selector(he::HingeSelectionMode::kBox);
  const he::HingeSelection sel = s.select(f.points, f.origin);
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : f.points) {
    x0 = std::min(x0, p.x_m);
    x1 = std::max(x1, p.x_m);
    y0 = std::min(y0, p.y_m);
    y1 = std::max(y1, p.y_m);
  }
  const double m = s.marginM(), sp = bhmConfig().hinge_spacing_m;
  std::size_t inside = 0;
  forLatticeAround(sel.selection_region, sp, 1.0, [&](const he::HingeIndex& h, const he::Point2& p) {
    const bool oracle = p.x_m >= x0 - m && p.x_m <= x1 + m && p.y_m >= y0 - m && p.y_m <= y1 + m;
    EXPECT_EQ(sel.isSelected(h), oracle) << h.i << "," << h.j;
    inside += oracle ? 1 : 0;
  });
  EXPECT_EQ(sel.hinges.size(), inside);
  // The box holds the hull's selection.
  const he::HingeSelection hull = selector(he::HingeSelectionMode::kHull).select(f.points, f.origin);
  hull.hinges.forEach([&](const he::HingeIndex& h) { EXPECT_TRUE(sel.isSelected(h)); });
  EXPECT_GT(sel.hinges.size(), hull.hinges.size());
}

TEST(HingeSelector, AllModeSelectsEverythingAndStillReportsTheHull) {
  const ScanFixture f;
  const he::HingeSelection all = selector(he::HingeSelectionMode::kAll).select(f.points, f.origin);
  const he::HingeSelection hull = selector(he::HingeSelectionMode::kHull).select(f.points, f.origin);
  EXPECT_TRUE(all.repredictEverything());
  EXPECT_TRUE(all.isSelected({100000, -100000}));
  EXPECT_DOUBLE_EQ(all.reprediction_region.area(), hull.reprediction_region.area());
  EXPECT_FALSE(hull.isSelected({100000, -100000}));
}

TEST(HingeSelector, SensingRadiusLeavesFarPointsOutOfTheHull) {
  he::HingeSelector::Config c;
  c.sensing_radius_m = 3.0;
  const he::HingeSelector s(c, bhmConfig());
  const std::vector<he::LabelledPoint> pts{{1.0, 0.0, true}, {0.0, 2.0, true}, {-1.0, -1.0, false}, {9.0, 9.0, true}};
  const he::HingeSelection sel = s.select(pts, {0.0, 0.0});
  EXPECT_EQ(sel.hull_points, 3u);
  EXPECT_EQ(sel.excluded_points, 1u);
  EXPECT_FALSE(sel.selection_region.contains(9.0, 9.0));
  EXPECT_TRUE(sel.selection_region.contains(0.0, 0.0));
  // With a point left out, the changed hinges are bounded by the margin, not the kernel reach:
  // the re-prediction region is the hull grown by m + r_c (here both r_c).
  const double rc = bhmConfig().cutoffRadius();
  EXPECT_TRUE(sel.reprediction_region.contains(1.0 + 2.0 * rc - 1e-3, 0.0));
}

TEST(HingeSelector, RejectsNonFiniteInput) {
  const auto s = selector(he::HingeSelectionMode::kHull);
  EXPECT_THROW(s.select({{0.0, std::nan(""), true}}, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(s.select({{0.0, 0.0, true}}, {INFINITY, 0.0}), std::invalid_argument);
  EXPECT_THROW(he::ConvexRegion({{0.0, 0.0}, {NAN, 1.0}}), std::invalid_argument);
}

TEST(ConvexRegion, RowIntervalsOfASquareAndDegenerateShapes) {
  const he::ConvexRegion sq({{0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}, {0.0, 1.0}});
  double lo = 0, hi = 0;
  ASSERT_TRUE(sq.rowInterval(0.5, &lo, &hi));
  EXPECT_DOUBLE_EQ(lo, 0.0);
  EXPECT_DOUBLE_EQ(hi, 2.0);
  ASSERT_TRUE(sq.rowInterval(1.0, &lo, &hi));  // closed: the top edge belongs to it
  EXPECT_DOUBLE_EQ(hi, 2.0);
  EXPECT_FALSE(sq.rowInterval(1.0 + 1e-9, &lo, &hi));
  EXPECT_DOUBLE_EQ(sq.area(), 2.0);
  const he::ConvexRegion pt({{1.0, 1.0}});
  EXPECT_TRUE(pt.contains(1.0, 1.0));
  EXPECT_FALSE(pt.contains(1.0, 1.0 + 1e-12));
  const he::ConvexRegion seg({{0.0, 0.0}, {2.0, 2.0}});
  EXPECT_TRUE(seg.contains(1.0, 1.0));
  EXPECT_FALSE(seg.contains(1.2, 1.0));
  EXPECT_EQ(he::ConvexRegion::enlargedHull({}, 1.0, kPi / 8).empty(), true);
  EXPECT_THROW(he::ConvexRegion::enlargedHull({{0.0, 0.0}}, -1.0, kPi / 8), std::invalid_argument);
}
