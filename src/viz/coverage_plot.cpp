#include "hilbert_explorer/viz/coverage_plot.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include <opencv2/imgproc.hpp>

namespace hilbert_explorer {
namespace {

// An axis label with `precision` significant digits.
std::string num(double v, int precision) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

}  // namespace

cv::Mat coveragePlot(const std::vector<CoverageCurve>& curves, const std::string& title_text) {
  constexpr int kW = 800, kH = 500, kLeft = 60, kRight = 170, kTop = 40, kBottom = 50;
  cv::Mat img(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  double xmax = 1.0;
  for (const auto& c : curves) {
    for (const auto& p : c.points) xmax = std::max(xmax, p.first);
  }
  xmax = std::ceil(xmax / 20.0) * 20.0;
  const auto px = [&](double x, double y) {
    return cv::Point(kLeft + static_cast<int>((kW - kLeft - kRight) * x / xmax),
                     kH - kBottom - static_cast<int>((kH - kTop - kBottom) * y));
  };
  const cv::Scalar grid(220, 220, 220), ink(0, 0, 0);
  for (int k = 0; k <= 10; ++k) {
    cv::line(img, px(0, k / 10.0), px(xmax, k / 10.0), grid, 1);
    if (k % 2 == 0) {
      cv::putText(img, std::to_string(k * 10) + "%", px(0, k / 10.0) + cv::Point(-48, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1,
                  cv::LINE_AA);
    }
  }
  for (double x = 0; x <= xmax + 1e-9; x += xmax / 10.0) {
    cv::line(img, px(x, 0), px(x, 1), grid, 1);
    cv::putText(img, num(x, 4), px(x, 0) + cv::Point(-10, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px(0, 1), px(xmax, 0), ink, 1);
  cv::putText(img, "path length (m)", {kLeft + 200, kH - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
  cv::putText(img, title_text, {kLeft, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  const cv::Scalar palette[] = {{40, 40, 220}, {200, 120, 0}, {0, 150, 0}, {180, 0, 180}, {0, 140, 255}, {120, 120, 120},
                                {150, 80, 20}, {0, 0, 0}};
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const cv::Scalar c = palette[i % (sizeof(palette) / sizeof(palette[0]))];
    const auto& pts = curves[i].points;
    for (std::size_t k = 1; k < pts.size(); ++k) {
      cv::line(img, px(pts[k - 1].first, pts[k - 1].second), px(pts[k].first, pts[k].second), c, 2, cv::LINE_AA);
    }
    const cv::Point at(kW - kRight + 12, kTop + 20 + 22 * static_cast<int>(i));
    cv::line(img, at, at + cv::Point(22, 0), c, 3);
    cv::putText(img, curves[i].planner, at + cv::Point(28, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  }
  return img;
}

}  // namespace hilbert_explorer
