#include "hilbert_explorer/explore/driven_space.h"

#include <algorithm>
#include <cmath>

namespace hilbert_explorer {

DrivenSpace::DrivenSpace(double resolution_m, int block_size_cells) : cells_(resolution_m, block_size_cells, "DrivenSpace") {}

void DrivenSpace::add(const Point2& from, const Point2& to) {
  if (!std::isfinite(to.x_m) || !std::isfinite(to.y_m)) return;
  const double len = std::hypot(to.x_m - from.x_m, to.y_m - from.y_m);
  if (!(len <= kMaxStepM)) {  // also a non-finite `from`
    cells_.set(to);
    return;
  }
  // Samples a quarter cell apart: every cell the segment crosses by more than a sliver.
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * cells_.resolutionM()))));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    cells_.set(Point2{from.x_m + t * (to.x_m - from.x_m), from.y_m + t * (to.y_m - from.y_m)});
  }
}

}  // namespace hilbert_explorer
