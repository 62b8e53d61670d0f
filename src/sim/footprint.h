#pragma once
// Private to src/sim: the robot footprint as an OpenCV structuring element, and the mask of cells
// where the robot fits (both in grid order: Mat row = iy).
#include <algorithm>
#include <cstdint>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/sim/ground_truth_grid.h"

namespace hilbert_explorer {
namespace sim_detail {

inline cv::Mat footprintKernel(const GroundTruthGrid& world, double robot_radius_m, int* half_width) {
  const auto offsets = world.footprintOffsets(robot_radius_m);
  int k = 0;
  for (const auto& o : offsets) k = std::max({k, std::abs(o.first), std::abs(o.second)});
  cv::Mat kernel = cv::Mat::zeros(2 * k + 1, 2 * k + 1, CV_8U);
  for (const auto& o : offsets) kernel.at<std::uint8_t>(o.second + k, o.first + k) = 1;
  if (half_width) *half_width = k;
  return kernel;
}

// 255 where a disk of the radius centred at the cell centre overlaps no solid cell and stays inside
// the map (erosion of the non-solid space, the outside counting as solid).
inline cv::Mat fitMask(const GroundTruthGrid& world, double robot_radius_m) {
  const GridGeometry& g = world.geometry();
  cv::Mat nonsolid(g.size_y, g.size_x, CV_8U);
  const auto& solid = world.solidMask();
  for (int iy = 0; iy < g.size_y; ++iy) {
    std::uint8_t* row = nonsolid.ptr<std::uint8_t>(iy);
    for (int ix = 0; ix < g.size_x; ++ix) row[ix] = solid[g.index(ix, iy)] ? 0 : 255;
  }
  const cv::Mat kernel = footprintKernel(world, robot_radius_m, nullptr);
  cv::Mat fit;
  cv::erode(nonsolid, fit, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return fit;
}

}  // namespace sim_detail
}  // namespace hilbert_explorer
