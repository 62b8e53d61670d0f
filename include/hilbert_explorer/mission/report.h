#pragma once
/// \file report.h
/// The project's result schema: a mission's summary.json, its CSV files, the results.csv row it
/// contributes (the same key names in both) and the Markdown table of a sweep. hilbert-explore and
/// hilbert-bench write through it, the ROS simulator node its milestones; hilbert-bench --collect
/// reads summaries back. (hilbert-soak's soak.json is a report of its own: rounds and memory.)
#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "hilbert_explorer/mission/coverage_milestones.h"
#include "hilbert_explorer/mission/mission.h"

namespace hilbert_explorer {

/// What the summary records besides the result.
struct MissionInfo {
  std::string map;        ///< the map's name (file stem)
  std::string map_path;
  double noise_stddev_m = 0.0;
  double dropout_probability = 0.0;
};

/// The milestones' six keys (path_m_90 ... time_s_99; null where a level was not reached), as
/// every summary writes them: missions' summary.json and the ROS simulator node's report.
void addMilestones(const CoverageMilestones& milestones, nlohmann::json& summary);

/// summary.json of one mission (keys shared with results.csv carry the same names).
nlohmann::json missionSummary(const MissionResult& result, const MissionInfo& info, const MissionConfig& config);

/// The summary's `faults` object: `settings` (the laser's dropout and noise and every
/// MissionConfig::faults value), `injected` (FaultCounts: what the simulator side did) and `seen`
/// (the explorer's ScanHealth and its reactions: paths found blocked, safety interventions,
/// recoveries, blacklisted goals, and the collisions that resulted).
nlohmann::json faultsSummary(const MissionResult& result, const MissionConfig& config);

/// coverage.csv (time_s,path_m,coverage,map_entropy_nats), trajectory.csv, cycles.csv.
std::string coverageCsv(const MissionResult& result);
std::string trajectoryCsv(const MissionResult& result);
std::string cyclesCsv(const MissionResult& result);

/// One row of results.csv.
struct ResultRow {
  std::string map, planner;
  std::uint64_t seed = 0;
  double explorable_m2 = 0.0, final_coverage = 0.0;
  std::optional<double> path_m_90, path_m_95, path_m_99, time_s_95;
  std::size_t collisions = 0;
  double cycle_ms_median = 0.0, cycle_ms_p90 = 0.0;
  std::size_t steps = 0;
  std::string stop_reason;
  std::string variant;  ///< e.g. "noise" (not a results.csv column; groups the tables)
  /// Median thread CPU time per cycle (summary.json's cycle_cpu_ms_median; not a results.csv
  /// column): the cycle's cost on one core, unlike the wall times when cores are shared.
  std::optional<double> cycle_cpu_ms_median;
};

/// The columns of results.csv, in order.
const std::vector<std::string>& resultColumns();
/// The row of a summary (hilbert-bench --collect reads summaries back). Throws std::runtime_error
/// "FILE: ..." naming a missing or mistyped key.
ResultRow resultRowFromSummary(const nlohmann::json& summary, const std::string& source);
std::string resultsCsv(const std::vector<ResultRow>& rows);
/// A Markdown table per planner (one line each): maps reaching 95 %, median path and time to
/// 90 / 95 / 99 %, collisions, cycle time; grouped by variant.
std::string markdownTable(const std::vector<ResultRow>& rows);

}  // namespace hilbert_explorer
