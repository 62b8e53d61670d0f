#pragma once
/// \file coverage_milestones.h
/// When a mission first reached 90, 95 and 99 % coverage: the path length and time at the first
/// crossing of each level, the figures summary.json, results.csv and the ROS simulator node's
/// summary report (path_m_95 is the field's standard comparison of explorers).

#include <optional>

namespace hilbert_explorer {

struct CoverageMilestones {
  /// Path length (m) and time (s) at the first sample whose coverage reached the level; unset if
  /// it never did.
  std::optional<double> path_m_90, path_m_95, path_m_99;
  std::optional<double> time_s_90, time_s_95, time_s_99;

  /// Records the levels `coverage_fraction` (in [0, 1]) reaches for the first time at this path
  /// length and time. Call once per sample, in time order; a level once set keeps its first value.
  /// O(1).
  void observe(double coverage_fraction, double path_m, double time_s) {
    mark(coverage_fraction, 0.90, path_m, time_s, path_m_90, time_s_90);
    mark(coverage_fraction, 0.95, path_m, time_s, path_m_95, time_s_95);
    mark(coverage_fraction, 0.99, path_m, time_s, path_m_99, time_s_99);
  }

 private:
  static void mark(double c, double level, double path_m, double time_s, std::optional<double>& path, std::optional<double>& time) {
    if (!path && c >= level) {
      path = path_m;
      time = time_s;
    }
  }
};

}  // namespace hilbert_explorer
