// Explorable area, start-pose rules and the footprint test, against brute-force oracles built from
// GroundTruthGrid::diskCollides, plus the shared maps (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <random>
#include <string>

#include "test_support.h"
#include "hilbert_explorer/sim/coverage.h"

using namespace hilbert_explorer;

namespace {

GridGeometry grid(int nx, int ny, double res) {
  GridGeometry g;
  g.resolution_m = res;
  g.size_x = nx;
  g.size_y = ny;
  return g;
}

template <class F>
GroundTruthGrid world(const GridGeometry& g, F&& solid) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(g.size_x) * static_cast<std::size_t>(g.size_y));
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      const Point2 c = g.cellCentre(ix, iy);
      mask[g.index(ix, iy)] = solid(c.x_m, c.y_m, ix, iy) ? 1 : 0;
    }
  }
  return GroundTruthGrid(g, mask);
}

using hilbert_explorer::test::errorOf;

}  // namespace

TEST(ExplorableArea, MatchesBruteForceOracle) {
  // Random blobs in a walled room; robot radius 0.17 m on a 0.05 m grid.
  const GridGeometry g = grid(80, 60, 0.05);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 4.0), uy(0.0, 3.0), ur(0.05, 0.3);
  std::vector<std::array<double, 3>> blobs;
  for (int i = 0; i < 25; ++i) blobs.push_back({ux(rng), uy(rng), ur(rng)});
  const GroundTruthGrid w = world(g, [&](double x, double y, int ix, int iy) {
    if (ix < 2 || iy < 2 || ix >= 78 || iy >= 58) return true;
    for (const auto& b : blobs) {
      if (std::hypot(x - b[0], y - b[1]) < b[2]) return true;
    }
    return false;
  });
  const double r = 0.17;
  const Pose2 start = defaultStartPose(w, r);
  const ExplorableArea area = computeExplorableArea(w, start, r);

  // Oracle: the robot fits at a cell centre iff the disk test says so; BFS (4-connected).
  std::vector<std::uint8_t> fits(g.size_x * g.size_y), reach(g.size_x * g.size_y, 0);
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) fits[g.index(ix, iy)] = !w.diskCollides(g.cellCentre(ix, iy), r);
  }
  const int sx = g.cellX(start.x_m), sy = g.cellY(start.y_m);
  ASSERT_TRUE(fits[g.index(sx, sy)]);
  std::deque<std::pair<int, int>> q = {{sx, sy}};
  reach[g.index(sx, sy)] = 1;
  while (!q.empty()) {
    auto [x, y] = q.front();
    q.pop_front();
    const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& d : nb) {
      const int nx = x + d[0], ny = y + d[1];
      if (g.contains(nx, ny) && fits[g.index(nx, ny)] && !reach[g.index(nx, ny)]) {
        reach[g.index(nx, ny)] = 1;
        q.push_back({nx, ny});
      }
    }
  }
  EXPECT_EQ(area.reachable, reach);
  // Explorable: free cells whose square a disk at some reachable cell centre overlaps.
  const auto offsets = w.footprintOffsets(r);
  std::vector<std::uint8_t> expl(g.size_x * g.size_y, 0);
  for (int iy = 0; iy < g.size_y; ++iy) {
    for (int ix = 0; ix < g.size_x; ++ix) {
      if (!reach[g.index(ix, iy)]) continue;
      for (const auto& o : offsets) {
        const int x = ix + o.first, y = iy + o.second;
        if (g.contains(x, y) && w.isFree(x, y)) expl[g.index(x, y)] = 1;
      }
    }
  }
  EXPECT_EQ(area.explorable, expl);
  EXPECT_FALSE(area.open_world);
  EXPECT_NEAR(area.explorable_area_m2, area.explorable_cells * 0.0025, 1e-9);
}

TEST(ExplorableArea, DefaultStartPrefersTheLargestEnclosedRoomAndItsMiddle) {
  // Left: an enclosed 3 x 2 m room. Right: a larger area open to the map border.
  const GridGeometry g = grid(200, 60, 0.05);
  const GroundTruthGrid w = world(g, [](double x, double y, int, int) {
    const bool room = x > 0.5 && x < 3.5 && y > 0.5 && y < 2.5;
    const bool open_area = x > 4.0;
    return !(room || open_area);
  });
  const Pose2 s = defaultStartPose(w, 0.2);
  EXPECT_NEAR(s.x_m, 2.0, 0.051);
  EXPECT_NEAR(s.y_m, 1.5, 0.051);
  EXPECT_EQ(s.theta_rad, 0.0);
  EXPECT_FALSE(computeExplorableArea(w, s, 0.2).open_world);
  // Starting in the open part warns that the world is open.
  const ExplorableArea open = computeExplorableArea(w, {6.0, 1.5, 0.0}, 0.2);
  EXPECT_TRUE(open.open_world);
  ASSERT_EQ(open.warnings.size(), 1u);
  EXPECT_NE(open.warnings[0].find("the world is open"), std::string::npos);
  // Without an enclosed room the largest open component is chosen.
  const GroundTruthGrid only_open = world(g, [](double x, double, int, int) { return x < 4.0; });
  EXPECT_GT(defaultStartPose(only_open, 0.2).x_m, 4.0);
}

// A SLAM map whose building reaches the image border (the free space runs to its edge) and which
// holds a small closed pocket elsewhere (the warehouse's 0.35 m^2 cupboards): the pocket is not the
// building, so the default start lies in the main region, not in the pocket.
TEST(ExplorableArea, DefaultStartIsNeverInAPocket) {
  const GridGeometry g = grid(100, 60, 0.1);
  const GroundTruthGrid w = world(g, [](double x, double y, int, int) {
    const bool pocket = x > 8.0 && x < 9.0 && y > 4.0 && y < 5.0;  // 1 m^2, closed
    const bool pocket_walls = x > 7.8 && x < 9.2 && y > 3.8 && y < 5.2;
    const bool main = x < 7.0;                                        // 7 m x 6 m, reaching the border
    return pocket ? false : (pocket_walls || !main);
  });
  const Pose2 s = defaultStartPose(w, 0.2);
  EXPECT_LT(s.x_m, 7.0) << formatPose(s);
  const ExplorableArea a = computeExplorableArea(w, s, 0.2);
  EXPECT_GT(a.explorable_area_m2, 30.0);
  // A closed room of its own size (not a pocket) is still preferred to the open region.
  const GroundTruthGrid w2 = world(g, [](double x, double y, int, int) {
    const bool room = x > 7.5 && x < 9.5 && y > 1.0 && y < 5.0;  // 8 m^2: over 5 % of 42 m^2
    return !(room || x < 7.0);
  });
  EXPECT_GT(defaultStartPose(w2, 0.2).x_m, 7.5);
}

// The shared warehouse: the demo's robot spawns at the map origin (0, 0), inside the main region;
// the default start must lie in that region too (the start's region and the origin's are one).
TEST(ExplorableArea, SharedWarehouseStartsInItsMainRegion) {
  const std::string path = std::string(HE_SHARED_DATA_DIR) + "/maps/real/warehouse.yaml";
  HE_SKIP_UNLESS_SHARED_DATA(path);
  const GroundTruthGrid w(loadMap(path));
  const Pose2 s = defaultStartPose(w, 0.2);
  const ExplorableArea from_default = computeExplorableArea(w, s, 0.2);
  const ExplorableArea from_spawn = computeExplorableArea(w, Pose2{0.0, 0.0, 0.0}, 0.2);
  EXPECT_GT(from_default.explorable_area_m2, 1000.0) << formatPose(s);
  EXPECT_EQ(from_default.explorable, from_spawn.explorable) << formatPose(s);
}

TEST(ExplorableArea, StartPoseRules) {
  LoadedMap m;
  m.geometry = grid(40, 40, 0.1);
  m.data.assign(1600, kOccupancyFree);
  for (int i = 0; i < 40; ++i) m.data[m.geometry.index(20, i)] = kOccupancyOccupied;  // wall at x in [2.0, 2.1)
  m.start = Pose2{1.0, 1.0, 0.5};
  const GroundTruthGrid w(m);
  EXPECT_DOUBLE_EQ(resolveStartPose(w, std::nullopt, 0.2).theta_rad, 0.5);  // the map's own start
  EXPECT_DOUBLE_EQ(resolveStartPose(w, Pose2{3.0, 3.0, 0.1}, 0.2).x_m, 3.0);  // an explicit one wins
  std::string err = errorOf([&] { resolveStartPose(w, Pose2{2.05, 1.0, 0.0}, 0.2); });
  EXPECT_NE(err.find("(x=2.050, y=1.000, theta=0.000) is inside a wall"), std::string::npos) << err;
  err = errorOf([&] { resolveStartPose(w, Pose2{-1.0, 1.0, 0.0}, 0.2); });
  EXPECT_NE(err.find("is outside the map"), std::string::npos) << err;
  err = errorOf([&] { resolveStartPose(w, Pose2{0.1, 1.0, 0.0}, 0.2); });  // footprint leaves the map
  EXPECT_NE(err.find("inside a wall"), std::string::npos) << err;
  EXPECT_THROW(resolveStartPose(w, Pose2{1.0, 1.0, 0.0}, -0.2), std::invalid_argument);
  m.start.reset();
  const GroundTruthGrid no_start(m);
  const Pose2 d = resolveStartPose(no_start, std::nullopt, 0.2);
  EXPECT_TRUE(d.x_m < 2.0 - 0.2 || d.x_m > 2.1 + 0.2);
}

TEST(ExplorableArea, UnknownIsSolidByDefaultAndNeverExplorable) {
  LoadedMap m;
  m.geometry = grid(60, 20, 0.1);
  m.data.assign(1200, kOccupancyFree);
  for (int iy = 0; iy < 20; ++iy) {
    for (int ix = 30; ix < 60; ++ix) m.data[m.geometry.index(ix, iy)] = kOccupancyUnknown;
  }
  const GroundTruthGrid solid_unknown(m);
  EXPECT_TRUE(solid_unknown.isSolid(40, 5));
  const ExplorableArea a = computeExplorableArea(solid_unknown, {1.0, 1.0, 0.0}, 0.15);
  GroundTruthGrid::Config c;
  c.unknown_is_solid = false;
  const GroundTruthGrid see_through(m, c);
  EXPECT_FALSE(see_through.isSolid(40, 5));
  EXPECT_FALSE(see_through.isFree(40, 5));
  const ExplorableArea b = computeExplorableArea(see_through, {1.0, 1.0, 0.0}, 0.15);
  EXPECT_GT(b.reachable_cells, a.reachable_cells);  // the robot may drive into unknown space...
  EXPECT_GE(b.explorable_cells, a.explorable_cells);
  for (int ix = 30; ix < 60; ++ix) EXPECT_FALSE(b.explorable[m.geometry.index(ix, 5)]);  // ...never explore it
  EXPECT_TRUE(b.open_world);  // free cells at the border
}

TEST(ExplorableArea, ProjectMapsAreClosedWorlds) {
  for (const std::string name : {"office", "maze"}) {
    const LoadedMap m = loadMapYaml(std::string(HE_PROJECT_DATA_DIR) + "/maps/" + name + ".yaml");
    const GroundTruthGrid w(m);
    const Pose2 s = resolveStartPose(w, std::nullopt, 0.2);
    const ExplorableArea a = computeExplorableArea(w, s, 0.2);
    EXPECT_FALSE(a.open_world) << name;
    EXPECT_GT(a.explorable_area_m2, name == "office" ? 400.0 : 100.0) << name;
  }
}

TEST(ExplorableArea, SharedDungeonMapsStartOnTheirMarker) {
  const std::string dir = std::string(HE_SHARED_DATA_DIR) + "/maps/dungeon";
  HE_SKIP_UNLESS_SHARED_DATA(dir);
  for (const std::string name : {"easy_img_1.png", "medium_img_10.png", "complex_img_100.png"}) {
    MapImageOptions o;
    o.resolution_m = 0.1;
    const GroundTruthGrid w(loadMapImage(dir + "/" + name, o));
    ASSERT_EQ(w.mapStartSource(), "marker") << name;
    const Pose2 s = resolveStartPose(w, std::nullopt, 0.2);
    const ExplorableArea a = computeExplorableArea(w, s, 0.2);
    EXPECT_FALSE(a.open_world) << name;
    EXPECT_GT(a.explorable_area_m2, 100.0) << name;
  }
}

TEST(ExplorableArea, SharedWhiteOutsideFloorPlans) {
  const std::string dir = std::string(HE_SHARED_DATA_DIR) + "/maps/other";
  HE_SKIP_UNLESS_SHARED_DATA(dir);
  for (const std::string name : {"willow-full.pgm", "autolab.png", "cave.png", "hospital_section.png"}) {
    MapImageOptions o;
    o.resolution_m = 0.1;
    const GroundTruthGrid w(loadMapImage(dir + "/" + name, o));
    const Pose2 s = defaultStartPose(w, 0.2);
    const ExplorableArea a = computeExplorableArea(w, s, 0.2);
    EXPECT_GT(a.explorable_cells, 0u) << name;
    // The default start is in an enclosed component whenever one exists, so the warning only
    // appears for maps whose every fitting region reaches the border.
    EXPECT_EQ(a.open_world, !a.warnings.empty()) << name;
    std::printf("%s: start %s, explorable %.1f m^2, %s\n", name.c_str(), formatPose(s).c_str(), a.explorable_area_m2,
                a.open_world ? "open" : "closed");
    // The outside (a border cell that is free) is then not explorable.
    RecordProperty(name, a.open_world ? "open" : "closed");
  }
}
