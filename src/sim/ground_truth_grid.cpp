#include "hilbert_explorer/sim/ground_truth_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>


namespace hilbert_explorer {

namespace {

void checkRadius(double robot_radius_m, const char* who) {
  if (!std::isfinite(robot_radius_m) || robot_radius_m <= 0.0) {
    throw std::invalid_argument(std::string(who) + ": robot radius must be finite and > 0 (got " +
                                std::to_string(robot_radius_m) + ")");
  }
}

}  // namespace

std::string formatPose(const Pose2& pose) {
  // Millimetres for any plausible pose; far out (a typo in a start) a short exponent form, never
  // hundreds of digits.
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, std::fabs(v) < 1e9 ? "%.3f" : "%.4g", v);
    return std::string(b);
  };
  return "(x=" + num(pose.x_m) + ", y=" + num(pose.y_m) + ", theta=" + num(pose.theta_rad) + ")";
}

GroundTruthGrid::GroundTruthGrid(const LoadedMap& map) : GroundTruthGrid(map, Config()) {}

GroundTruthGrid::GroundTruthGrid(const LoadedMap& map, const Config& config)
    : geometry_(map.geometry), origin_yaw_rad_(map.origin_yaw_rad), map_start_(map.start),
      map_start_source_(map.start_source) {
  config.validate();
  geometry_.validate();
  const std::size_t n = static_cast<std::size_t>(geometry_.size_x) * static_cast<std::size_t>(geometry_.size_y);
  if (map.data.size() != n) throw std::invalid_argument("GroundTruthGrid: map data size does not match its geometry");
  cos_yaw_ = std::cos(origin_yaw_rad_);
  sin_yaw_ = std::sin(origin_yaw_rad_);
  solid_.resize(n);
  free_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int8_t v = map.data[i];
    free_[i] = v == kOccupancyFree ? 1 : 0;
    solid_[i] = (v == kOccupancyOccupied || (v != kOccupancyFree && config.unknown_is_solid)) ? 1 : 0;
  }
}

GroundTruthGrid::GroundTruthGrid(const GridGeometry& geometry, std::vector<std::uint8_t> solid, double origin_yaw_rad)
    : geometry_(geometry), origin_yaw_rad_(origin_yaw_rad), solid_(std::move(solid)) {
  geometry_.validate();
  if (!std::isfinite(origin_yaw_rad)) throw std::invalid_argument("GroundTruthGrid: origin_yaw_rad must be finite");
  const std::size_t n = static_cast<std::size_t>(geometry_.size_x) * static_cast<std::size_t>(geometry_.size_y);
  if (solid_.size() != n) {
    throw std::invalid_argument("GroundTruthGrid: solid mask has " + std::to_string(solid_.size()) +
                                " cells, geometry needs " + std::to_string(n));
  }
  cos_yaw_ = std::cos(origin_yaw_rad_);
  sin_yaw_ = std::sin(origin_yaw_rad_);
  free_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    solid_[i] = solid_[i] ? 1 : 0;
    free_[i] = solid_[i] ? 0 : 1;
  }
}

Point2 GroundTruthGrid::mapToGrid(const Point2& p) const {
  if (origin_yaw_rad_ == 0.0) return p;
  const double dx = p.x_m - geometry_.origin_x_m, dy = p.y_m - geometry_.origin_y_m;
  return {geometry_.origin_x_m + cos_yaw_ * dx + sin_yaw_ * dy, geometry_.origin_y_m - sin_yaw_ * dx + cos_yaw_ * dy};
}

Point2 GroundTruthGrid::gridToMap(const Point2& p) const {
  if (origin_yaw_rad_ == 0.0) return p;
  const double dx = p.x_m - geometry_.origin_x_m, dy = p.y_m - geometry_.origin_y_m;
  return {geometry_.origin_x_m + cos_yaw_ * dx - sin_yaw_ * dy, geometry_.origin_y_m + sin_yaw_ * dx + cos_yaw_ * dy};
}

Pose2 GroundTruthGrid::mapToGrid(const Pose2& T) const {
  const Point2 p = mapToGrid(Point2{T.x_m, T.y_m});
  return {p.x_m, p.y_m, T.theta_rad - origin_yaw_rad_};
}

Pose2 GroundTruthGrid::gridToMap(const Pose2& T) const {
  const Point2 p = gridToMap(Point2{T.x_m, T.y_m});
  return {p.x_m, p.y_m, T.theta_rad + origin_yaw_rad_};
}

std::optional<double> GroundTruthGrid::castRay(const Point2& origin_map, double angle_rad, double max_range_m) const {
  if (!(max_range_m >= 0.0) || !std::isfinite(max_range_m) || !std::isfinite(angle_rad)) {
    throw std::invalid_argument("GroundTruthGrid::castRay: max_range_m and angle_rad must be finite, range >= 0");
  }
  return hilbert_explorer::castRay(solidView(), mapToGrid(origin_map), angle_rad - origin_yaw_rad_, max_range_m);
}

bool GroundTruthGrid::diskCollides(const Point2& centre_map, double radius_m) const {
  checkRadius(radius_m, "GroundTruthGrid::diskCollides");
  return hilbert_explorer::diskCollides(solidView(), mapToGrid(centre_map), radius_m);
}

std::vector<std::pair<int, int>> GroundTruthGrid::footprintOffsets(double radius_m) const {
  checkRadius(radius_m, "GroundTruthGrid::footprintOffsets");
  return hilbert_explorer::footprintOffsets(geometry_.resolution_m, radius_m);
}

std::size_t GroundTruthGrid::addSolidSquare(const Point2& centre_map, double size_m) {
  if (!std::isfinite(size_m) || size_m <= 0.0) {
    throw std::invalid_argument("GroundTruthGrid::addSolidSquare: size_m must be finite and > 0 (got " +
                                std::to_string(size_m) + ")");
  }
  if (!std::isfinite(centre_map.x_m) || !std::isfinite(centre_map.y_m)) {
    throw std::invalid_argument("GroundTruthGrid::addSolidSquare: the centre must be finite");
  }
  const Point2 c = mapToGrid(centre_map);
  const double h = 0.5 * size_m, res = geometry_.resolution_m;
  // Cells whose centre lies in [c - h, c + h] on both axes, clamped to the grid.
  const auto first = [&](double lo, double origin) { return static_cast<int>(std::ceil((lo - origin) / res - 0.5)); };
  const auto last = [&](double hi, double origin) { return static_cast<int>(std::floor((hi - origin) / res - 0.5)); };
  const int x0 = std::max(0, first(c.x_m - h, geometry_.origin_x_m));
  const int x1 = std::min(geometry_.size_x - 1, last(c.x_m + h, geometry_.origin_x_m));
  const int y0 = std::max(0, first(c.y_m - h, geometry_.origin_y_m));
  const int y1 = std::min(geometry_.size_y - 1, last(c.y_m + h, geometry_.origin_y_m));
  std::size_t added = 0;
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      std::uint8_t& cell = solid_[geometry_.index(ix, iy)];
      if (cell == 0) ++added;
      cell = 1;
    }
  }
  return added;
}

void checkStartPose(const GroundTruthGrid& world, const Pose2& start, double robot_radius_m) {
  checkRadius(robot_radius_m, "checkStartPose");
  if (!std::isfinite(start.x_m) || !std::isfinite(start.y_m) || !std::isfinite(start.theta_rad)) {
    throw std::invalid_argument("start pose " + formatPose(start) + " is not finite");
  }
  const GridGeometry& g = world.geometry();
  const Point2 p = world.mapToGrid(Point2{start.x_m, start.y_m});
  if (!g.containsPoint(p)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " is outside the map (x in [%.3f, %.3f], y in [%.3f, %.3f] in the grid frame)",
                  g.origin_x_m, g.origin_x_m + g.widthM(), g.origin_y_m, g.origin_y_m + g.heightM());
    throw std::invalid_argument("start pose " + formatPose(start) + buf);
  }
  if (world.diskCollides(Point2{start.x_m, start.y_m}, robot_radius_m)) {
    char buf[128];
    std::snprintf(buf, sizeof buf, " is inside a wall (or closer than the robot radius %g m to a wall or the map border)",
                  robot_radius_m);
    throw std::invalid_argument("start pose " + formatPose(start) + buf);
  }
}


Pose2 defaultStartPose(const GroundTruthGrid& world, double robot_radius_m) {
  checkRadius(robot_radius_m, "defaultStartPose");
  const GridGeometry& g = world.geometry();
  int k = 0;
  footprintKernel(g.resolution_m, robot_radius_m, &k);
  const cv::Mat fit = fitMask(world.solidView(), robot_radius_m);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fit, labels, stats, centroids, 4, CV_32S);
  // A pocket (a region under kPocketShare of the largest one) is never preferred for being
  // enclosed: a closed cupboard of a SLAM map is not the building, whose main region may well
  // reach the image border.
  constexpr double kPocketShare = 0.05;
  int largest_area = 0;
  for (int l = 1; l < n; ++l) largest_area = std::max(largest_area, stats.at<int>(l, cv::CC_STAT_AREA));
  int best = -1;
  bool best_enclosed = false;
  int best_area = 0;
  for (int l = 1; l < n; ++l) {
    const int left = stats.at<int>(l, cv::CC_STAT_LEFT), top = stats.at<int>(l, cv::CC_STAT_TOP);
    const int right = left + stats.at<int>(l, cv::CC_STAT_WIDTH) - 1;
    const int bottom = top + stats.at<int>(l, cv::CC_STAT_HEIGHT) - 1;
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    // Its swept area reaches the border iff a cell lies within the footprint's half width of it.
    const bool enclosed = left > k && top > k && right < g.size_x - 1 - k && bottom < g.size_y - 1 - k &&
                          area >= kPocketShare * largest_area;
    if (best < 0 || (enclosed && !best_enclosed) || (enclosed == best_enclosed && area > best_area)) {
      best = l;
      best_enclosed = enclosed;
      best_area = area;
    }
  }
  if (best < 0) {
    throw std::runtime_error("no place in the map where a robot of radius " + std::to_string(robot_radius_m) +
                             " m fits");
  }
  // Distance to the nearest non-free cell (the map border counts as one: pad with a zero frame).
  cv::Mat padded = cv::Mat::zeros(g.size_y + 2, g.size_x + 2, CV_8U);
  const auto& freem = world.freeMask();
  for (int iy = 0; iy < g.size_y; ++iy) {
    std::uint8_t* row = padded.ptr<std::uint8_t>(iy + 1);
    for (int ix = 0; ix < g.size_x; ++ix) row[ix + 1] = freem[g.index(ix, iy)] ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  // Ties (a corridor's or a rectangular room's whole mid-line) go to the cell nearest to the
  // component's centroid, then to the lowest index.
  const double ccx = centroids.at<double>(best, 0), ccy = centroids.at<double>(best, 1);
  float best_d = -1.0f;
  double best_c = 0.0;
  int bx = -1, by = -1;
  for (int iy = 0; iy < g.size_y; ++iy) {
    const int* lab = labels.ptr<int>(iy);
    const float* d = dist.ptr<float>(iy + 1);
    for (int ix = 0; ix < g.size_x; ++ix) {
      if (lab[ix] != best || d[ix + 1] < best_d) continue;
      const double c2 = (ix - ccx) * (ix - ccx) + (iy - ccy) * (iy - ccy);
      if (d[ix + 1] > best_d || c2 < best_c) {
        best_d = d[ix + 1];
        best_c = c2;
        bx = ix;
        by = iy;
      }
    }
  }
  const Point2 c = world.gridToMap(g.cellCentre(bx, by));
  return Pose2{c.x_m, c.y_m, 0.0};
}

Pose2 resolveStartPose(const GroundTruthGrid& world, const std::optional<Pose2>& requested, double robot_radius_m) {
  Pose2 start;
  if (requested) {
    start = *requested;
  } else if (world.mapStart()) {
    start = *world.mapStart();
  } else {
    start = defaultStartPose(world, robot_radius_m);
  }
  checkStartPose(world, start, robot_radius_m);
  return start;
}

}  // namespace hilbert_explorer
