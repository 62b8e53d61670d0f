#include "hilbert_explorer/sim/ground_truth_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "footprint.h"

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
  char buf[128];
  std::snprintf(buf, sizeof buf, "(x=%.3f, y=%.3f, theta=%.3f)", pose.x_m, pose.y_m, pose.theta_rad);
  return buf;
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
    free_[i] = v == kMapFree ? 1 : 0;
    solid_[i] = (v == kMapOccupied || (v != kMapFree && config.unknown_is_solid)) ? 1 : 0;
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
  const Point2 o = mapToGrid(origin_map);
  const double a = angle_rad - origin_yaw_rad_;
  const Point2 e{o.x_m + max_range_m * std::cos(a), o.y_m + max_range_m * std::sin(a)};
  std::optional<double> hit;
  traverseGrid(geometry_, o, e, [&](int ix, int iy, double t_enter, double) {
    if (solid_[geometry_.index(ix, iy)]) {
      hit = t_enter;
      return false;
    }
    return true;
  });
  return hit;
}

bool GroundTruthGrid::diskCollides(const Point2& centre_map, double radius_m) const {
  checkRadius(radius_m, "GroundTruthGrid::diskCollides");
  const Point2 c = mapToGrid(centre_map);
  const double res = geometry_.resolution_m;
  const double x0 = geometry_.origin_x_m, y0 = geometry_.origin_y_m;
  if (!std::isfinite(c.x_m) || !std::isfinite(c.y_m)) return true;
  if (c.x_m - radius_m < x0 || c.y_m - radius_m < y0 || c.x_m + radius_m > x0 + geometry_.widthM() ||
      c.y_m + radius_m > y0 + geometry_.heightM()) {
    return true;
  }
  const int ix0 = std::max(0, static_cast<int>(std::floor((c.x_m - radius_m - x0) / res)));
  const int iy0 = std::max(0, static_cast<int>(std::floor((c.y_m - radius_m - y0) / res)));
  const int ix1 = std::min(geometry_.size_x - 1, static_cast<int>(std::floor((c.x_m + radius_m - x0) / res)));
  const int iy1 = std::min(geometry_.size_y - 1, static_cast<int>(std::floor((c.y_m + radius_m - y0) / res)));
  const double r2 = radius_m * radius_m;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double cy_lo = y0 + iy * res;
    const double dy = std::max({0.0, cy_lo - c.y_m, c.y_m - (cy_lo + res)});
    const std::uint8_t* row = &solid_[geometry_.index(0, iy)];
    for (int ix = ix0; ix <= ix1; ++ix) {
      if (!row[ix]) continue;
      const double cx_lo = x0 + ix * res;
      const double dx = std::max({0.0, cx_lo - c.x_m, c.x_m - (cx_lo + res)});
      if (dx * dx + dy * dy < r2) return true;
    }
  }
  return false;
}

std::vector<std::pair<int, int>> GroundTruthGrid::footprintOffsets(double radius_m) const {
  checkRadius(radius_m, "GroundTruthGrid::footprintOffsets");
  const double res = geometry_.resolution_m;
  const int k = static_cast<int>(std::ceil(radius_m / res + 0.5));
  std::vector<std::pair<int, int>> out;
  const double r2 = (radius_m / res) * (radius_m / res);
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const double ex = std::max(0.0, std::abs(dx) - 0.5), ey = std::max(0.0, std::abs(dy) - 0.5);
      if (ex * ex + ey * ey < r2) out.emplace_back(dx, dy);
    }
  }
  return out;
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
  sim_detail::footprintKernel(world, robot_radius_m, &k);
  const cv::Mat fit = sim_detail::fitMask(world, robot_radius_m);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(fit, labels, stats, centroids, 4, CV_32S);
  int best = -1;
  bool best_enclosed = false;
  int best_area = 0;
  for (int l = 1; l < n; ++l) {
    const int left = stats.at<int>(l, cv::CC_STAT_LEFT), top = stats.at<int>(l, cv::CC_STAT_TOP);
    const int right = left + stats.at<int>(l, cv::CC_STAT_WIDTH) - 1;
    const int bottom = top + stats.at<int>(l, cv::CC_STAT_HEIGHT) - 1;
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    // Its swept area reaches the border iff a cell lies within the footprint's half width of it.
    const bool enclosed = left > k && top > k && right < g.size_x - 1 - k && bottom < g.size_y - 1 - k;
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
