#include "hilbert_explorer/explore/driven_space.h"

#include <algorithm>
#include <cmath>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

DrivenSpace::DrivenSpace(double resolution_m, int block_size_cells) : resolution_m_(resolution_m), blocks_(block_size_cells) {
  requirePositive("DrivenSpace resolution_m", resolution_m);
  requireField(block_size_cells >= 1, "DrivenSpace block_size_cells", ">= 1", block_size_cells);
}

void DrivenSpace::mark(const Point2& p) {
  const auto cx = static_cast<std::int32_t>(std::floor(p.x_m / resolution_m_));
  const auto cy = static_cast<std::int32_t>(std::floor(p.y_m / resolution_m_));
  const std::int32_t B = blocks_.blockSize();
  bool added = false;
  const std::int32_t b = blocks_.findOrAdd(floorDiv(cx, B), floorDiv(cy, B), &added);
  if (added) value_.resize(value_.size() + static_cast<std::size_t>(blocks_.blockArea()), 0);
  std::uint8_t& v = value_[static_cast<std::size_t>(blocks_.slot(b, cx, cy))];
  cells_ += v ? 0 : 1;
  v = 1;
}

void DrivenSpace::add(const Point2& from, const Point2& to) {
  if (!std::isfinite(to.x_m) || !std::isfinite(to.y_m)) return;
  const double len = std::hypot(to.x_m - from.x_m, to.y_m - from.y_m);
  if (!(len <= kMaxStepM)) {  // also a non-finite `from`
    mark(to);
    return;
  }
  // Samples a quarter cell apart: every cell the segment crosses by more than a sliver.
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.25 * resolution_m_))));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    mark({from.x_m + t * (to.x_m - from.x_m), from.y_m + t * (to.y_m - from.y_m)});
  }
}

cv::Mat DrivenSpace::window(const GridGeometry& grid) const {
  cv::Mat out = cv::Mat::zeros(grid.size_y, grid.size_x, CV_8U);
  forEachInWindow(blocks_, std::llround(grid.origin_x_m / resolution_m_), std::llround(grid.origin_y_m / resolution_m_), grid.size_x,
                  grid.size_y, [&](std::int64_t r, std::int64_t c, std::int64_t slot) {
                    out.ptr<std::uint8_t>(static_cast<int>(r))[c] = value_[static_cast<std::size_t>(slot)];
                  });
  return out;
}

bool DrivenSpace::driven(const Point2& p) const {
  const auto cx = static_cast<std::int32_t>(std::floor(p.x_m / resolution_m_));
  const auto cy = static_cast<std::int32_t>(std::floor(p.y_m / resolution_m_));
  const std::int32_t B = blocks_.blockSize();
  const std::int32_t b = blocks_.find(floorDiv(cx, B), floorDiv(cy, B));
  return b >= 0 && value_[static_cast<std::size_t>(blocks_.slot(b, cx, cy))] != 0;
}

}  // namespace hilbert_explorer
