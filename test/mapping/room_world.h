#pragma once
// Test world for the real-time map tests: an axis-aligned rectangular room with axis-aligned boxes
// inside, ray-cast analytically (exact ranges; optional seeded Gaussian range noise).
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "hilbert_explorer/mapping/training_data.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer::rt_test {

struct Box {
  double x0, y0, x1, y1;
};

class RoomWorld {
 public:
  /// Room [0, width_m] x [0, height_m] (its walls face inwards) with `boxes` inside.
  RoomWorld(double width_m, double height_m, std::vector<Box> boxes = {}) : w_(width_m), h_(height_m) {
    addBox({0.0, 0.0, width_m, height_m});
    for (const Box& b : boxes) addBox(b);
  }

  /// Distance from `o` along the ray at angle `a` to the first wall, or +inf.
  double cast(const Point2& o, double a) const {
    const double dx = std::cos(a), dy = std::sin(a);
    double best = std::numeric_limits<double>::infinity();
    for (const Seg& s : segs_) {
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

  /// A scan of `beams` beams over `fov_rad` centred on the heading (fov 2 pi: all around), max
  /// range `max_range_m`, range noise sigma `noise_m` drawn from `rng` (seeded by the caller).
  LaserScan scan(const Pose2& T, int beams, double fov_rad, double max_range_m, double noise_m = 0.0,
                 std::mt19937* rng = nullptr) const {
    LaserScan s;
    s.T_map_sensor = T;
    const bool full = fov_rad >= 2.0 * M_PI - 1e-9;
    s.angle_min_rad = -0.5 * fov_rad;
    s.angle_increment_rad = full ? fov_rad / beams : fov_rad / std::max(1, beams - 1);
    s.range_max_m = max_range_m;
    std::normal_distribution<double> noise(0.0, noise_m);
    for (int i = 0; i < beams; ++i) {
      double r = cast({T.x_m, T.y_m}, T.theta_rad + s.angle_min_rad + i * s.angle_increment_rad);
      const bool none = !(r < max_range_m);
      if (!none && noise_m > 0.0 && rng != nullptr) r += noise(*rng);
      s.ranges_m.push_back(none ? max_range_m : r);
      s.no_return.push_back(none ? 1 : 0);
    }
    return s;
  }

  double width() const { return w_; }
  double height() const { return h_; }

 private:
  struct Seg {
    Point2 a, b;
  };
  void addBox(const Box& b) {
    segs_.push_back({{b.x0, b.y0}, {b.x1, b.y0}});
    segs_.push_back({{b.x1, b.y0}, {b.x1, b.y1}});
    segs_.push_back({{b.x1, b.y1}, {b.x0, b.y1}});
    segs_.push_back({{b.x0, b.y1}, {b.x0, b.y0}});
  }
  double w_, h_;
  std::vector<Seg> segs_;
};

/// Training points of a scan with the library's default conversion (max range from the scan).
inline std::vector<LabelledPoint> trainingPoints(const LaserScan& scan, double free_spacing_m = 1.0) {
  ScanToTrainingData::Config c;
  c.max_range_m = scan.range_max_m;
  c.free_sample_spacing_m = free_spacing_m;
  return ScanToTrainingData(c)(scan).points;
}

}  // namespace hilbert_explorer::rt_test
