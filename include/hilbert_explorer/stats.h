#pragma once
/// \file stats.h
/// Summary statistics for timings and benchmark reports.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hilbert_explorer {

/// The q-quantile (q in [0, 1]) of `values` with linear interpolation between order statistics
/// (numpy's default), NaN for an empty vector. O(n log n); takes a copy to sort.
inline double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

/// quantile(), or `if_empty` for an empty vector: for reports that must stay valid JSON, which
/// has no NaN (a timing list before the first cycle).
inline double quantileOr(std::vector<double> values, double q, double if_empty) {
  return values.empty() ? if_empty : quantile(std::move(values), q);
}

}  // namespace hilbert_explorer
