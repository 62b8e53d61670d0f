#include "hilbert_explorer/explore/driven_space.h"

#include <algorithm>
#include <cmath>

#include "hilbert_explorer/geometry/grid_traversal.h"

namespace hilbert_explorer {

DrivenSpace::DrivenSpace(double resolution_m, int block_size_cells) : cells_(resolution_m, block_size_cells, "DrivenSpace") {}

void DrivenSpace::add(const Point2& from, const Point2& to) {
  if (!std::isfinite(to.x_m) || !std::isfinite(to.y_m)) return;
  const double len = distance(to, from);
  if (!(len <= kMaxStepM)) {  // also a non-finite `from`
    cells_.set(to);
    return;
  }
  // Every cell the segment crosses (grid_traversal.h), on a window of the lattice round it: a
  // 4-connected trace. Sampled points could step across a cell's corner, and the path search's
  // diagonal steps need both side cells, so the way back was closed there (docs/benchmarks.md,
  // "Realistic maps", fourth round).
  // In lattice units (a cell is 1), so that a point on a cell boundary falls in the cell the
  // mask's own floor(v / resolution) gives it.
  const double res = cells_.resolutionM();
  const Point2 a{from.x_m / res, from.y_m / res}, b{to.x_m / res, to.y_m / res};
  GridGeometry window;
  window.origin_x_m = std::floor(std::min(a.x_m, b.x_m)) - 1.0;
  window.origin_y_m = std::floor(std::min(a.y_m, b.y_m)) - 1.0;
  window.resolution_m = 1.0;
  window.size_x = static_cast<int>(std::floor(std::max(a.x_m, b.x_m)) - window.origin_x_m) + 2;
  window.size_y = static_cast<int>(std::floor(std::max(a.y_m, b.y_m)) - window.origin_y_m) + 2;
  traverseGrid(window, a, b, [&](int ix, int iy, double, double) {
    cells_.set(Point2{(window.origin_x_m + ix + 0.5) * res, (window.origin_y_m + iy + 0.5) * res});
  });
}

}  // namespace hilbert_explorer
