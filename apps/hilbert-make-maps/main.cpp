// hilbert-make-maps: regenerates the project's own maps in data/maps/ (deterministically):
//   office.pgm + office.yaml + office_tour.csv  an office floor (28 m x 18 m, 0.05 m/px): a corridor,
//                                              ten rooms with doors, furniture, pillars, a
//                                              diagonal cabinet; unknown (grey) outside the walls;
//                                              the tour visits every room;
//   maze.png + maze.yaml                       a 12 m x 12 m maze (0.1 m/px, 8 x 8 cells of 1.5 m),
//                                              recursive backtracker with a fixed seed;
//   rooms.png + rooms.yaml                     a small floor (12 m x 9 m, 0.1 m/px): a corridor and
//                                              five rooms, for end-to-end exploration tests;
//   fork.png + fork.yaml                       the seed paper's decision (26 m x 20 m, 0.1 m/px): from
//                                              the start, a small room with two alcoves lies close
//                                              to the west (the nearest frontiers), a corridor leads
//                                              east into a large hall.
//   pillars, house, aisles, wall_end (.png + .yaml)  the failure classes of realistic buildings (a
//                                              pillar arena, a thin-walled house with a 0.85 m
//                                              corridor, shelf aisles with a dead end, a wall that
//                                              ends at unmapped space), for the tests
// Usage: hilbert-make-maps [--out-dir data/maps] [--maze-seed 7]
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "hilbert_explorer/io/atomic_file.h"
#include "hilbert_explorer/io/console.h"
#include "hilbert_explorer/io/map_loader.h"

namespace he = hilbert_explorer;

namespace {

// A raster painted in world coordinates (metres, y up), cell values as in LoadedMap.
struct Canvas {
  he::LoadedMap map;
  Canvas(double x0, double y0, double x1, double y1, double res, std::int8_t fill) {
    map.geometry.origin_x_m = x0;
    map.geometry.origin_y_m = y0;
    map.geometry.resolution_m = res;
    map.geometry.size_x = static_cast<int>(std::lround((x1 - x0) / res));
    map.geometry.size_y = static_cast<int>(std::lround((y1 - y0) / res));
    map.data.assign(static_cast<std::size_t>(map.geometry.size_x) * static_cast<std::size_t>(map.geometry.size_y), fill);
  }
  // Sets every cell whose centre satisfies `inside`.
  void paint(const std::function<bool(double, double)>& inside, std::int8_t v) {
    const auto& g = map.geometry;
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        const he::Point2 c = g.cellCentre(ix, iy);
        if (inside(c.x_m, c.y_m)) map.data[g.index(ix, iy)] = v;
      }
    }
  }
  void rect(double x0, double y0, double x1, double y1, std::int8_t v) {
    paint([=](double x, double y) { return x >= x0 && x < x1 && y >= y0 && y < y1; }, v);
  }
  void disk(double cx, double cy, double r, std::int8_t v) {
    paint([=](double x, double y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) < r * r; }, v);
  }
  // A wall of thickness t along the segment a-b.
  void thickLine(double ax, double ay, double bx, double by, double t, std::int8_t v) {
    paint(
        [=](double x, double y) {
          const double ex = bx - ax, ey = by - ay;
          double u = ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey);
          u = std::fmin(1.0, std::fmax(0.0, u));
          const double dx = ax + u * ex - x, dy = ay + u * ey - y;
          return dx * dx + dy * dy < 0.25 * t * t;
        },
        v);
  }
  // Horizontal / vertical wall centred on a line, thickness t.
  void hwall(double x0, double x1, double y, double t) { rect(x0 - t / 2, y - t / 2, x1 + t / 2, y + t / 2, he::kOccupancyOccupied); }
  void vwall(double x, double y0, double y1, double t) { rect(x - t / 2, y0 - t / 2, x + t / 2, y1 + t / 2, he::kOccupancyOccupied); }
  // A free room [x0, x1] x [y0, y1] with walls of thickness t on its four sides.
  void room(double x0, double y0, double x1, double y1, double t) {
    rect(x0, y0, x1, y1, he::kOccupancyFree);
    hwall(x0, x1, y0, t);
    hwall(x0, x1, y1, t);
    vwall(x0, y0, y1, t);
    vwall(x1, y0, y1, t);
  }
};

constexpr double kOuterWallM = 0.2;
constexpr double kInnerWallM = 0.15;
constexpr double kDoorM = 1.0;
constexpr double kCorridorY0 = 7.5, kCorridorY1 = 10.0;
constexpr double kCorridorMidY = 0.5 * (kCorridorY0 + kCorridorY1);

struct Office {
  he::LoadedMap map;
  std::vector<he::Point2> tour;
};

Office makeOffice() {
  Canvas cv(-0.5, -0.5, 28.5, 18.5, 0.05, he::kOccupancyUnknown);
  cv.rect(0.0, 0.0, 28.0, 18.0, he::kOccupancyFree);
  // Outer walls.
  cv.hwall(0, 28, 0, kOuterWallM);
  cv.hwall(0, 28, 18, kOuterWallM);
  cv.vwall(0, 0, 18, kOuterWallM);
  cv.vwall(28, 0, 18, kOuterWallM);
  // Corridor walls, with a door per room.
  const std::vector<double> top_doors = {2.5, 8.0, 13.5, 19.5, 25.5};
  const std::vector<double> bottom_doors = {3.5, 9.0, 14.0, 19.5, 25.0};
  cv.hwall(0, 28, kCorridorY1, kInnerWallM);
  cv.hwall(0, 28, kCorridorY0, kInnerWallM);
  for (double d : top_doors) cv.rect(d - kDoorM / 2, kCorridorY1 - 0.2, d + kDoorM / 2, kCorridorY1 + 0.2, he::kOccupancyFree);
  for (double d : bottom_doors) cv.rect(d - kDoorM / 2, kCorridorY0 - 0.2, d + kDoorM / 2, kCorridorY0 + 0.2, he::kOccupancyFree);
  // Room partitions: top row x = 5, 11, 16, 23; bottom row x = 7, 11, 17, 22.
  for (double x : {5.0, 11.0, 16.0, 23.0}) cv.vwall(x, kCorridorY1, 18, kInnerWallM);
  for (double x : {7.0, 11.0, 17.0, 22.0}) cv.vwall(x, 0, kCorridorY0, kInnerWallM);
  // Internal doors: top rooms 3-4 (x = 16) at y = 16, bottom rooms 1-2 (x = 7) at y = 2.
  cv.rect(15.8, 15.5, 16.2, 16.5, he::kOccupancyFree);
  cv.rect(6.8, 1.5, 7.2, 2.5, he::kOccupancyFree);
  // Pillars half in the corridor walls.
  cv.disk(7.0, kCorridorY0, 0.25, he::kOccupancyOccupied);
  cv.disk(14.0 + 1.5, kCorridorY1, 0.25, he::kOccupancyOccupied);
  cv.disk(21.0, kCorridorY0, 0.25, he::kOccupancyOccupied);
  // Furniture.
  cv.rect(1.7, 14.6, 3.3, 15.4, he::kOccupancyOccupied);    // top 1: table
  cv.rect(6.5, 16.5, 8.0, 17.3, he::kOccupancyOccupied);    // top 2: desks
  cv.rect(8.5, 16.5, 10.0, 17.3, he::kOccupancyOccupied);
  cv.rect(18.0, 13.0, 21.0, 15.0, he::kOccupancyOccupied);  // top 4: meeting table
  cv.thickLine(24.2, 17.0, 27.0, 14.2, kInnerWallM, he::kOccupancyOccupied);  // top 5: diagonal cabinet
  cv.disk(3.5, 4.0, 0.3, he::kOccupancyOccupied);           // bottom 1: round pillar
  cv.rect(0.2, 0.2, 3.0, 0.8, he::kOccupancyOccupied);      //           bench
  cv.rect(12.5, 1.5, 12.8, 5.5, he::kOccupancyOccupied);    // bottom 3: shelves
  cv.rect(14.5, 1.5, 14.8, 5.5, he::kOccupancyOccupied);
  cv.rect(24.0, 1.5, 24.15, 5.0, he::kOccupancyOccupied);   // bottom 5: an L-shaped partition
  cv.rect(24.0, 5.0, 26.5, 5.15, he::kOccupancyOccupied);

  Office o;
  o.map = cv.map;
  o.map.start = he::Pose2{1.5, kCorridorMidY, 0.0};
  // The tour, eastwards along the corridor (y = 8.75), into every room and out again; every leg
  // keeps at least 0.25 m between the robot (radius 0.2 m) and the walls and furniture.
  o.tour = {
      {1.5, 8.75},
      // top 1 (door x = 2.5): around the table
      {2.5, 8.75}, {2.5, 11.2}, {1.0, 12.5}, {1.0, 17.0}, {4.0, 17.0}, {4.0, 12.0}, {2.5, 11.2}, {2.5, 8.75},
      // bottom 1 (door x = 3.5), through the internal door into bottom 2, out by its door (x = 9)
      {3.5, 8.75}, {3.5, 6.3}, {1.2, 6.3}, {1.2, 1.5}, {5.8, 2.0}, {8.2, 2.0}, {10.0, 1.2}, {10.0, 5.5}, {9.0, 6.3},
      {9.0, 8.75},
      // top 2 (door x = 8)
      {8.0, 8.75}, {8.0, 11.2}, {6.0, 12.0}, {6.0, 15.5}, {10.0, 15.5}, {10.0, 12.0}, {8.0, 11.2}, {8.0, 8.75},
      // top 3 (door x = 13.5), through the internal door into top 4, out by its door (x = 19.5)
      {13.5, 8.75}, {13.5, 11.2}, {12.0, 12.0}, {12.0, 17.0}, {14.8, 17.0}, {14.8, 16.0}, {17.2, 16.0}, {17.2, 17.3},
      {22.3, 17.3}, {22.3, 11.2}, {19.5, 11.2}, {19.5, 8.75},
      // bottom 3 (door x = 14): left aisle, along the bottom, right aisle
      {14.0, 8.75}, {14.0, 6.3}, {11.8, 6.3}, {11.8, 0.9}, {15.9, 0.9}, {15.9, 6.3}, {14.0, 6.3}, {14.0, 8.75},
      // bottom 4 (door x = 19.5)
      {19.5, 8.75}, {19.5, 6.3}, {18.0, 6.0}, {18.0, 1.2}, {21.0, 1.2}, {21.0, 6.0}, {19.5, 6.3}, {19.5, 8.75},
      // top 5 (door x = 25.5): behind the diagonal cabinet through its two gaps
      {25.5, 8.75}, {25.5, 11.2}, {27.5, 12.0}, {27.5, 17.45}, {23.6, 17.45}, {23.6, 12.0}, {25.5, 11.2}, {25.5, 8.75},
      // bottom 5 (door x = 25): around the L-shaped partition
      {25.0, 8.75}, {25.0, 6.3}, {23.2, 5.8}, {23.2, 0.9}, {27.3, 0.9}, {27.3, 6.5}, {25.0, 6.5}, {25.0, 8.75},
      {27.2, 8.75},
  };
  return o;
}

he::LoadedMap makeMaze(std::uint32_t seed) {
  constexpr int kCells = 8;
  constexpr double kCellM = 1.5, kWallM = 0.2;
  Canvas cv(0.0, 0.0, kCells * kCellM, kCells * kCellM, 0.1, he::kOccupancyFree);
  // Recursive backtracker on an 8 x 8 grid; walls[cell][dir] for E, N (W/S are neighbours' E/N).
  std::vector<int> east(kCells * kCells, 1), north(kCells * kCells, 1), seen(kCells * kCells, 0);
  std::mt19937 rng(seed);  // bit-exact everywhere; no std::distribution (implementation-defined)
  std::vector<int> stack = {0};
  seen[0] = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    const int cx = c % kCells, cy = c / kCells;
    std::vector<int> options;
    if (cx + 1 < kCells && !seen[c + 1]) options.push_back(0);
    if (cy + 1 < kCells && !seen[c + kCells]) options.push_back(1);
    if (cx > 0 && !seen[c - 1]) options.push_back(2);
    if (cy > 0 && !seen[c - kCells]) options.push_back(3);
    if (options.empty()) {
      stack.pop_back();
      continue;
    }
    const int dir = options[rng() % options.size()];
    const int n = dir == 0 ? c + 1 : dir == 1 ? c + kCells : dir == 2 ? c - 1 : c - kCells;
    if (dir == 0) east[c] = 0;
    if (dir == 1) north[c] = 0;
    if (dir == 2) east[n] = 0;
    if (dir == 3) north[n] = 0;
    seen[n] = 1;
    stack.push_back(n);
  }
  const double w = kWallM;
  cv.rect(0, 0, kCells * kCellM, w, he::kOccupancyOccupied);
  cv.rect(0, kCells * kCellM - w, kCells * kCellM, kCells * kCellM, he::kOccupancyOccupied);
  cv.rect(0, 0, w, kCells * kCellM, he::kOccupancyOccupied);
  cv.rect(kCells * kCellM - w, 0, kCells * kCellM, kCells * kCellM, he::kOccupancyOccupied);
  for (int c = 0; c < kCells * kCells; ++c) {
    const double x0 = (c % kCells) * kCellM, y0 = (c / kCells) * kCellM;
    if (east[c] && c % kCells + 1 < kCells) cv.rect(x0 + kCellM - w / 2, y0 - w / 2, x0 + kCellM + w / 2, y0 + kCellM + w / 2, he::kOccupancyOccupied);
    if (north[c] && c / kCells + 1 < kCells) cv.rect(x0 - w / 2, y0 + kCellM - w / 2, x0 + kCellM + w / 2, y0 + kCellM + w / 2, he::kOccupancyOccupied);
  }
  cv.map.start = he::Pose2{0.5 * kCellM, 0.5 * kCellM, 0.0};
  return cv.map;
}

he::LoadedMap makeRooms() {
  Canvas cv(0.0, 0.0, 12.0, 9.0, 0.1, he::kOccupancyFree);
  const double w = 0.2;
  cv.hwall(0, 12, 0.1, w);
  cv.hwall(0, 12, 8.9, w);
  cv.vwall(0.1, 0, 9, w);
  cv.vwall(11.9, 0, 9, w);
  // Corridor y in [4, 5.5]; rooms north (x = 4, 8 partitions) and south (x = 6 partition).
  cv.hwall(0, 12, 4.0, w);
  cv.hwall(0, 12, 5.5, w);
  cv.vwall(4.0, 5.5, 9, w);
  cv.vwall(8.0, 5.5, 9, w);
  cv.vwall(6.0, 0, 4.0, w);
  for (double d : {2.0, 6.0, 10.0}) cv.rect(d - 0.5, 5.3, d + 0.5, 5.7, he::kOccupancyFree);  // north doors
  for (double d : {3.0, 9.0}) cv.rect(d - 0.5, 3.8, d + 0.5, 4.2, he::kOccupancyFree);         // south doors
  cv.rect(9.5, 1.0, 10.5, 2.0, he::kOccupancyOccupied);  // a box in the south-east room
  cv.map.start = he::Pose2{1.0, 4.75, 0.0};
  return cv.map;
}

he::LoadedMap makeFork() {
  // Start (8, 10) in a junction. West: a small room [1.5, 5] x [8, 12] through a 1 m door at
  // x = 6.5, with two alcoves off the junction (nearer, smaller frontiers). East: a corridor
  // y in [9.3, 10.7] from x = 9.5 to 16, then a hall [16, 25] x [1, 19].
  Canvas cv(0.0, 0.0, 26.0, 20.0, 0.1, he::kOccupancyOccupied);
  cv.rect(1.5, 8.0, 5.0, 12.0, he::kOccupancyFree);    // the small room
  cv.rect(5.0, 9.5, 6.5, 10.5, he::kOccupancyFree);    // its door passage
  cv.rect(6.5, 8.7, 9.5, 11.3, he::kOccupancyFree);    // the junction
  cv.rect(7.0, 11.3, 8.2, 12.8, he::kOccupancyFree);   // alcove north
  cv.rect(7.4, 7.2, 8.6, 8.7, he::kOccupancyFree);     // alcove south
  cv.rect(9.5, 9.3, 16.0, 10.7, he::kOccupancyFree);   // the corridor east
  cv.rect(16.0, 1.0, 25.0, 19.0, he::kOccupancyFree);  // the hall
  cv.rect(19.0, 5.0, 20.0, 7.0, he::kOccupancyOccupied);   // pillars in the hall
  cv.rect(21.0, 12.0, 22.0, 14.0, he::kOccupancyOccupied);
  cv.map.start = he::Pose2{8.0, 10.0, 0.0};
  return cv.map;
}

// The failure classes of realistic buildings (docs/benchmarks.md, "Realistic maps"), small enough
// for a test each. Unknown (grey) outside, as SLAM maps are.

// A pillar arena like the TurtleBot3 world: a 5 m x 4.6 m room, 3 x 3 pillars of 0.2 m, 1.1 m
// apart; from the start, the shadows behind the pillars are narrower than the map's kernel.
he::LoadedMap makePillars() {
  Canvas cv(-0.5, -0.5, 5.5, 5.1, 0.05, he::kOccupancyUnknown);
  cv.room(0.0, 0.0, 5.0, 4.6, 0.1);
  for (double x : {1.6, 2.7, 3.8}) {
    for (double y : {1.2, 2.3, 3.4}) cv.disk(x, y, 0.1, he::kOccupancyOccupied);
  }
  cv.map.start = he::Pose2{0.7, 2.3, 0.0};
  return cv.map;
}

// A house floor plan with 0.05 m walls: from the start room a doorway looks end-on into a 0.85 m
// corridor (the robot is 0.4 m wide) with 0.8 m side doors to two rooms, and a 0.8 m door at its
// far end into a third room.
he::LoadedMap makeHouse() {
  constexpr double t = 0.05;
  Canvas cv(-0.5, -0.5, 12.5, 8.5, 0.05, he::kOccupancyUnknown);
  cv.room(0.0, 0.0, 12.0, 8.0, t);
  // The start room (x 0-3.5); its east wall has the doorway at the corridor's west end.
  cv.vwall(3.5, 0, 8, t);
  cv.rect(3.4, 3.575, 3.6, 4.425, he::kOccupancyFree);
  // The corridor y 3.575-4.425 (0.85 m) from x 3.5 to 10.5, rooms north and south of it.
  cv.hwall(3.5, 10.5, 3.55, t);
  cv.hwall(3.5, 10.5, 4.45, t);
  cv.rect(5.6, 3.4, 6.4, 3.7, he::kOccupancyFree);  // side door south
  cv.rect(7.6, 4.3, 8.4, 4.6, he::kOccupancyFree);  // side door north
  cv.vwall(7.0, 0, 3.55, t);                         // two rooms south
  cv.rect(6.95, 1.0, 7.05, 1.8, he::kOccupancyFree);
  // The far end: a wall at x 10.5 with a 0.8 m door into the east room.
  cv.vwall(10.5, 0, 8, t);
  cv.rect(10.4, 3.6, 10.6, 4.4, he::kOccupancyFree);
  cv.map.start = he::Pose2{1.5, 4.0, 0.0};
  return cv.map;
}

// A shop's shelf aisles: shelves 0.4 m deep in rows with 0.9 m aisles between them; the second
// aisle is a dead end, closed by a cross shelf at its far end.
he::LoadedMap makeAisles() {
  Canvas cv(-0.5, -0.5, 10.5, 7.5, 0.05, he::kOccupancyUnknown);
  cv.room(0.0, 0.0, 10.0, 7.0, 0.1);
  // Shelves along x from 2.5 to 8.5 at y 1.1-1.5, 2.4-2.8, 3.7-4.1, 5.0-5.4: 0.9 m aisles.
  for (double y : {1.1, 2.4, 3.7, 5.0}) cv.rect(2.5, y, 8.5, y + 0.4, he::kOccupancyOccupied);
  cv.rect(8.1, 2.8, 8.5, 3.7, he::kOccupancyOccupied);  // the aisle between 2.4 and 3.7 ends dead at x 8.1
  cv.map.start = he::Pose2{1.2, 3.5, 0.0};
  return cv.map;
}

// A wall that ends where the map turns to unmapped (solid) space, as SLAM maps of offices do at
// their edges (willow's corner at (21.5, 9.1)): a room whose north-east wall stops at a grey block;
// the corner of wall and block is hit by beams only from a narrow range of angles.
he::LoadedMap makeWallEnd() {
  Canvas cv(-0.5, -0.5, 9.5, 7.5, 0.05, he::kOccupancyUnknown);
  cv.room(0.0, 0.0, 9.0, 7.0, 0.1);
  cv.hwall(0, 5.0, 4.0, 0.1);                               // a wall across the room, from the west
  cv.rect(5.0, 3.6, 6.2, 7.0, he::kOccupancyUnknown);       // it ends at unmapped space
  cv.rect(2.0, 3.95, 2.9, 4.05, he::kOccupancyFree);        // a door in it to the north room
  cv.map.start = he::Pose2{1.0, 1.5, 0.0};
  return cv.map;
}

void writeTour(const std::string& path, const std::vector<he::Point2>& tour) {
  std::ostringstream os;
  os << "# office tour for hilbert-sim-log (x,y in metres, map frame); made by hilbert-make-maps\nx,y\n";
  for (const auto& p : tour) os << p.x_m << "," << p.y_m << "\n";
  he::writeFileAtomic(path, os.str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Regenerates the project's own maps (office, maze, rooms, fork, pillars, house, aisles, wall_end) and the office tour"};
  hilbert_explorer::apps::oneLineErrors(app, "hilbert-make-maps");
  std::string out_dir = "data/maps";
  std::uint32_t maze_seed = 7;
  app.add_option("--out-dir", out_dir, "output folder")->capture_default_str();
  app.add_option("--maze-seed", maze_seed, "seed of the maze generator")->check(hilbert_explorer::apps::wholeNumber())->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out_dir);
    const Office office = makeOffice();
    he::saveMapYaml(office.map, out_dir + "/office.yaml", "office.pgm");
    writeTour(out_dir + "/office_tour.csv", office.tour);
    he::saveMapYaml(makeMaze(maze_seed), out_dir + "/maze.yaml", "maze.png");
    he::saveMapYaml(makeRooms(), out_dir + "/rooms.yaml", "rooms.png");
    he::saveMapYaml(makeFork(), out_dir + "/fork.yaml", "fork.png");
    he::saveMapYaml(makePillars(), out_dir + "/pillars.yaml", "pillars.png");
    he::saveMapYaml(makeHouse(), out_dir + "/house.yaml", "house.png");
    he::saveMapYaml(makeAisles(), out_dir + "/aisles.yaml", "aisles.png");
    he::saveMapYaml(makeWallEnd(), out_dir + "/wall_end.yaml", "wall_end.png");
    std::cout << "wrote " << out_dir << "/{office.pgm,office.yaml,office_tour.csv,maze.png,maze.yaml,rooms.png,rooms.yaml,fork.png,fork.yaml,"
                 "pillars,house,aisles,wall_end (.png, .yaml)}\n";
  } catch (const std::exception& e) {
    std::cerr << "hilbert-make-maps: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
