#include "hilbert_explorer/geometry/block_mask.h"

#include <cmath>
#include <string>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

BlockMask::BlockMask(double resolution_m, int block_size_cells, const char* what) : resolution_m_(resolution_m), blocks_(block_size_cells) {
  requirePositive((std::string(what) + " resolution_m").c_str(), resolution_m);
  requireField(block_size_cells >= 1, (std::string(what) + " block_size_cells").c_str(), ">= 1", block_size_cells);
}

std::int32_t BlockMask::cellOf(double v_m) const { return static_cast<std::int32_t>(std::floor(v_m / resolution_m_)); }

bool BlockMask::set(std::int32_t cx, std::int32_t cy) {
  const std::int32_t B = blocks_.blockSize();
  bool added = false;
  const std::int32_t b = blocks_.findOrAdd(floorDiv(cx, B), floorDiv(cy, B), &added);
  if (added) value_.resize(value_.size() + static_cast<std::size_t>(blocks_.blockArea()), 0);
  std::uint8_t& v = value_[static_cast<std::size_t>(blocks_.slot(b, cx, cy))];
  if (v) return false;
  v = 1;
  ++count_;
  return true;
}

bool BlockMask::test(const Point2& p) const {
  const std::int64_t s = blocks_.findSlot(cellOf(p.x_m), cellOf(p.y_m));
  return s >= 0 && value_[static_cast<std::size_t>(s)] != 0;
}

cv::Mat BlockMask::window(const GridGeometry& grid) const {
  cv::Mat out = cv::Mat::zeros(grid.size_y, grid.size_x, CV_8U);
  forEachInWindow(blocks_, std::llround(grid.origin_x_m / resolution_m_), std::llround(grid.origin_y_m / resolution_m_), grid.size_x,
                  grid.size_y, [&](std::int64_t r, std::int64_t c, std::int64_t slot) {
                    out.ptr<std::uint8_t>(static_cast<int>(r))[c] = value_[static_cast<std::size_t>(slot)];
                  });
  return out;
}

}  // namespace hilbert_explorer
