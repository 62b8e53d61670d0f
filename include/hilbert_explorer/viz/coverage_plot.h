#pragma once
/// \file coverage_plot.h
/// The coverage-against-distance plot of a sweep (hilbert-bench's coverage.png): one curve per
/// planner, coverage 0-100 % against path length, a legend at the right.

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace hilbert_explorer {

/// Coverage against distance, one curve per planner (median over runs at each distance), PNG-ready.
struct CoverageCurve {
  std::string planner;
  std::vector<std::pair<double, double>> points;  ///< (path_m, coverage)
};
cv::Mat coveragePlot(const std::vector<CoverageCurve>& curves, const std::string& title);

}  // namespace hilbert_explorer
