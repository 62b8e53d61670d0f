#pragma once
// Ground-truth worlds for the exploration tests: grids painted with rectangles, scanned with the
// project's laser simulator into the explorer's own map configuration.
#include <memory>
#include <vector>

#include "hilbert_explorer/explore/explorer.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/map_view.h"
#include "hilbert_explorer/mapping/realtime_hilbert_map.h"
#include "hilbert_explorer/sim/ground_truth_grid.h"
#include "hilbert_explorer/sim/laser_scanner.h"

namespace hilbert_explorer::explore_test {

struct Rect {
  double x0, y0, x1, y1;
};

/// A world of `width_m` x `height_m` at 0.1 m cells, solid everywhere except the `free` rectangles,
/// then solid again in the `solid` ones.
inline std::shared_ptr<const GroundTruthGrid> paintWorld(double width_m, double height_m, const std::vector<Rect>& free,
                                                         const std::vector<Rect>& solid = {}) {
  GridGeometry g{0.0, 0.0, 0.1, static_cast<int>(width_m / 0.1 + 0.5), static_cast<int>(height_m / 0.1 + 0.5)};
  std::vector<std::uint8_t> mask(g.numCells(), 1);
  const auto paint = [&](const Rect& r, std::uint8_t v) {
    for (int iy = 0; iy < g.size_y; ++iy) {
      for (int ix = 0; ix < g.size_x; ++ix) {
        const Point2 c = g.cellCentre(ix, iy);
        if (c.x_m >= r.x0 && c.x_m < r.x1 && c.y_m >= r.y0 && c.y_m < r.y1) mask[g.index(ix, iy)] = v;
      }
    }
  };
  for (const Rect& r : free) paint(r, 0);
  for (const Rect& r : solid) paint(r, 1);
  return std::make_shared<const GroundTruthGrid>(g, std::move(mask));
}

/// The explorer's map after 360-degree, 8 m scans from `poses`.
inline RealTimeHilbertMap scannedMap(const GroundTruthGrid& world, const std::vector<Pose2>& poses) {
  RealTimeHilbertMap map(Explorer::Config().map);
  LaserScanner laser;
  for (const Pose2& p : poses) map.integrate(laser.scan(world, p));
  return map;
}

/// Two 4 m rooms (x 0.5-4.4 and 4.6-8.5, y 1-5) in a 9 m x 6 m world, joined by a doorway of
/// `door_width_m` centred at y = 3 in the 0.2 m wall at x = 4.5, scanned into the explorer's map
/// from both rooms and from 0.7 m in front of the doorway on either side.
struct TwoRoomsWithADoor {
  static constexpr double kDoorY = 3.0, kWallX = 4.5;
  explicit TwoRoomsWithADoor(double door_width_m)
      : world(paintWorld(9.0, 6.0, {{0.5, 1.0, 4.4, 5.0}, {4.6, 1.0, 8.5, 5.0},
                                    {4.3, kDoorY - 0.5 * door_width_m, 4.7, kDoorY + 0.5 * door_width_m}})),
        map(scannedMap(*world, {{2.5, 3.0, 0.0}, {6.5, 3.0, 0.0}, {3.8, 3.0, 0.0}, {5.2, 3.0, 0.0}})) {}
  std::shared_ptr<const GroundTruthGrid> world;
  RealTimeHilbertMap map;
};

/// An 8 m x 4 m room (x 0.5-8.5, y 1-5) in a 9 m x 6 m world, scanned from (3, 3) and (6, 3)
/// into the explorer's map, and that map's view: the scene of the explorer parts' unit tests.
struct ScannedRoom {
  std::shared_ptr<const GroundTruthGrid> world = paintWorld(9.0, 6.0, {{0.5, 1.0, 8.5, 5.0}});
  RealTimeHilbertMap map = scannedMap(*world, {{3.0, 3.0, 0.0}, {6.0, 3.0, 0.0}});
  MapView view{map.map(), nullptr, MapViewConfig()};
};

/// A corridor 20 m east-west, 1.6 m wide (x 0.5-21, y 1.2-2.8) in a 22 m x 4 m world, scanned
/// into the explorer's map from its west end only (x 1.5 and 3, y 2): the east part is unknown.
/// Its view and frontiers, an empty blacklist and default path settings: the scene of the
/// frontier planners' unit tests.
struct HalfSeenCorridorScene {
  std::shared_ptr<const GroundTruthGrid> world = paintWorld(22.0, 4.0, {{0.5, 1.2, 21.0, 2.8}});
  RealTimeHilbertMap map = scannedMap(*world, {{1.5, 2.0, 0.0}, {3.0, 2.0, 0.0}});
  MapView view{map.map(), nullptr, MapViewConfig()};
  FrontierSet frontiers = detectFrontiers(view);
  GoalBlacklist blacklist;
  PathSearchConfig paths;
};

}  // namespace hilbert_explorer::explore_test
