#include "hilbert_explorer/explore/beam_coverage.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace hilbert_explorer {
namespace {
constexpr int kShift = 8;  // sub-cell vertex coordinates for OpenCV's fills: 1/256 of a cell
constexpr std::size_t kMaxGapBeams = 3;  // two valid beams this many increments apart still span a triangle
}  // namespace

BeamCoverage::BeamCoverage(double resolution_m, int block_size_cells) : cells_(resolution_m, block_size_cells, "BeamCoverage") {}

void BeamCoverage::addScan(const LaserScan& scan, double max_range_m, double no_return_length_m, double footprint_radius_m) {
  const double res = cells_.resolutionM();
  const Pose2& T = scan.T_map_sensor;
  std::vector<Point2> ends(scan.ranges_m.size());
  std::vector<std::uint8_t> valid(scan.ranges_m.size(), 0);
  double x0 = T.x_m - footprint_radius_m, x1 = T.x_m + footprint_radius_m;
  double y0 = T.y_m - footprint_radius_m, y1 = T.y_m + footprint_radius_m;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r0 = scan.ranges_m[i];
    if (!std::isfinite(r0) || r0 < 0.0) continue;
    const bool no_return = scan.isNoReturn(i) || r0 >= max_range_m;
    if (no_return && no_return_length_m <= 0.0) continue;
    const double r = no_return ? no_return_length_m : r0;
    const double a = scan.beamAngleInMapRad(i);
    ends[i] = {T.x_m + r * std::cos(a), T.y_m + r * std::sin(a)};
    valid[i] = 1;
    x0 = std::min(x0, ends[i].x_m);
    x1 = std::max(x1, ends[i].x_m);
    y0 = std::min(y0, ends[i].y_m);
    y1 = std::max(y1, ends[i].y_m);
  }
  // A window of the lattice round the fans, one cell of margin.
  const auto cx0 = static_cast<std::int32_t>(std::floor(x0 / res)) - 1;
  const auto cy0 = static_cast<std::int32_t>(std::floor(y0 / res)) - 1;
  const int nx = static_cast<int>(std::floor(x1 / res)) + 2 - cx0;
  const int ny = static_cast<int>(std::floor(y1 / res)) + 2 - cy0;
  cv::Mat fan = cv::Mat::zeros(ny, nx, CV_8U);
  // OpenCV's pixel (c, r) has its centre at integer (c, r): cell c covers [c - 0.5, c + 0.5).
  const auto px = [&](const Point2& p) {
    return cv::Point(static_cast<int>(std::lround(((p.x_m / res) - cx0 - 0.5) * (1 << kShift))),
                     static_cast<int>(std::lround(((p.y_m / res) - cy0 - 0.5) * (1 << kShift))));
  };
  const cv::Point origin = px(T.position());
  const std::size_t n = ends.size();
  // Consecutive valid beams, across up to kMaxGapBeams - 1 invalid ones between them (a dropout,
  // a garbage range: their neighbours saw what lies between); a scan all round also closes its
  // last valid beam on its first.
  const double span = std::abs(scan.angle_increment_rad) * static_cast<double>(n);
  const bool all_round = n >= 2 && span >= 2.0 * kPi - 0.5 * std::abs(scan.angle_increment_rad);
  std::vector<std::size_t> ok;
  for (std::size_t i = 0; i < n; ++i) {
    if (valid[i]) ok.push_back(i);
  }
  const std::size_t pairs = ok.size() < 2 ? 0 : (all_round ? ok.size() : ok.size() - 1);
  for (std::size_t k = 0; k < pairs; ++k) {
    const std::size_t i = ok[k], j = ok[(k + 1) % ok.size()];
    if ((j + n - i) % n > kMaxGapBeams) continue;
    const cv::Point tri[3] = {origin, px(ends[i]), px(ends[j])};
    cv::fillConvexPoly(fan, tri, 3, cv::Scalar(1), cv::LINE_8, kShift);
  }
  if (footprint_radius_m > 0.0) {
    cv::circle(fan, origin, static_cast<int>(std::lround(footprint_radius_m / res * (1 << kShift))), cv::Scalar(1),
               cv::FILLED, cv::LINE_8, kShift);
  }
  for (int r = 0; r < ny; ++r) {
    const std::uint8_t* row = fan.ptr<std::uint8_t>(r);
    for (int c = 0; c < nx; ++c) {
      if (row[c]) cells_.set(cx0 + c, cy0 + r);
    }
  }
}

}  // namespace hilbert_explorer
