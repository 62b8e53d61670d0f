#pragma once
// A ground-truth world for mapping tests: a rectangular room with an inner box, made of line
// segments, ray-cast analytically (exact ranges, optional seeded Gaussian noise).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer::test {

struct Segment {
  Point2 a, b;
};

class SyntheticRoom {
 public:
  /// Room [0, w] x [0, h] with a box [bx0, bx1] x [by0, by1] inside.
  SyntheticRoom(double w = 10.0, double h = 8.0, double bx0 = 6.0, double by0 = 2.0, double bx1 = 7.5,
                double by1 = 5.0)
      : w_(w), h_(h), bx0_(bx0), by0_(by0), bx1_(bx1), by1_(by1) {
    addBox(0, 0, w, h);
    addBox(bx0, by0, bx1, by1);
  }

  /// Distance along the ray from `o` with angle `a` to the first wall, or +inf.
  double cast(const Point2& o, double a) const {
    const double dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const Segment& s : segs_) {
      const double ex = s.b.x_m - s.a.x_m, ey = s.b.y_m - s.a.y_m;
      const double den = dx * ey - dy * ex;
      if (std::abs(den) < 1e-12) continue;
      const double wx = s.a.x_m - o.x_m, wy = s.a.y_m - o.y_m;
      const double t = (wx * ey - wy * ex) / den;
      const double u = (wx * dy - wy * dx) / den;
      if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
    }
    return best;
  }

  /// Ground truth at a point: inside a wall band of half-width `wall_m`, or free inside the room.
  bool occupied(double x, double y, double wall_m = 0.05) const {
    const auto nearSeg = [&](const Segment& s) {
      const double ex = s.b.x_m - s.a.x_m, ey = s.b.y_m - s.a.y_m;
      const double t = std::clamp(((x - s.a.x_m) * ex + (y - s.a.y_m) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      return std::hypot(x - s.a.x_m - t * ex, y - s.a.y_m - t * ey) <= wall_m;
    };
    for (const Segment& s : segs_) {
      if (nearSeg(s)) return true;
    }
    return x > bx0_ && x < bx1_ && y > by0_ && y < by1_;
  }

  /// A 360-degree scan of `beams` beams from pose `T`, max range `max_range_m`, noise sigma
  /// `noise_m` (seeded).
  LaserScan scan(const Pose2& T, int beams, double max_range_m, double noise_m, std::mt19937& rng) const {
    LaserScan s;
    s.T_map_sensor = T;
    s.angle_min_rad = -M_PI;
    s.angle_increment_rad = 2.0 * M_PI / beams;
    s.range_max_m = max_range_m;
    std::normal_distribution<double> noise(0.0, noise_m);
    for (int i = 0; i < beams; ++i) {
      double r = cast({T.x_m, T.y_m}, T.theta_rad + s.angle_min_rad + i * s.angle_increment_rad);
      const bool none = !(r < max_range_m);
      if (!none && noise_m > 0.0) r += noise(rng);
      s.ranges_m.push_back(none ? max_range_m : r);
      s.no_return.push_back(none ? 1 : 0);
    }
    return s;
  }

  /// Sensor poses on an ellipse left of the box, at least 0.5 m from every wall (default room).
  std::vector<Pose2> tour(int n) const {
    std::vector<Pose2> poses;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * M_PI * k / n;
      poses.push_back({0.35 * w_ + 0.2 * w_ * std::cos(a), 0.5 * h_ + 0.3 * h_ * std::sin(a), a + M_PI / 2});
    }
    return poses;
  }

 private:
  void addBox(double x0, double y0, double x1, double y1) {
    segs_.push_back({{x0, y0}, {x1, y0}});
    segs_.push_back({{x1, y0}, {x1, y1}});
    segs_.push_back({{x1, y1}, {x0, y1}});
    segs_.push_back({{x0, y1}, {x0, y0}});
  }
  double w_, h_, bx0_, by0_, bx1_, by1_;
  std::vector<Segment> segs_;
};

}  // namespace hilbert_explorer::test
