#include "hilbert_explorer/mission/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "hilbert_explorer/stats.h"
#include "hilbert_explorer/version.h"

namespace hilbert_explorer {
namespace {

nlohmann::json optional(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string num(double v, int precision = 6) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

std::string cell(const std::optional<double>& v) { return v ? num(*v) : ""; }

// A CSV field (RFC 4180): quoted when it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace

void addMilestones(const CoverageMilestones& m, nlohmann::json& j) {
  j["path_m_90"] = optional(m.path_m_90);
  j["path_m_95"] = optional(m.path_m_95);
  j["path_m_99"] = optional(m.path_m_99);
  j["time_s_90"] = optional(m.time_s_90);
  j["time_s_95"] = optional(m.time_s_95);
  j["time_s_99"] = optional(m.time_s_99);
}

nlohmann::json missionSummary(const MissionResult& r, const MissionInfo& info, const MissionConfig& config) {
  std::vector<double> cycle, cpu, plan, map, view;
  for (const auto& c : r.cycles) {
    cycle.push_back(c.totalMs());
    cpu.push_back(c.cpu_ms);
    plan.push_back(c.plan_ms);
    map.push_back(c.map_ms);
    view.push_back(c.view_ms);
  }
  const auto q = [](const std::vector<double>& v, double p) { return quantileOr(v, p, 0.0); };
  nlohmann::json j;
  j["version"] = versionString();
  j["map"] = info.map;
  j["map_path"] = info.map_path;
  j["planner"] = r.planner;
  j["seed"] = r.seed;
  j["start"] = {r.start.x_m, r.start.y_m, r.start.theta_rad};
  j["noise_stddev_m"] = info.noise_stddev_m;
  j["dropout_probability"] = info.dropout_probability;
  j["explorable_m2"] = r.explorable_m2;
  j["final_coverage"] = r.final_coverage;
  j["path_m"] = r.path_m;
  // How much of the path the planner's own plans drove (mission.h, path_m_by_mode).
  j["path_m_by_mode"] = nlohmann::json::object();
  for (const PlanMode m : {PlanMode::kLocal, PlanMode::kFrontier, PlanMode::kApproach, PlanMode::kRecovery}) {
    j["path_m_by_mode"][toString(m)] = r.path_m_by_mode[static_cast<std::size_t>(m)];
  }
  j["path_m_by_mode"]["none"] = r.path_m_without_plan;
  j["fallback_path_m"] = r.path_m_by_mode[static_cast<std::size_t>(PlanMode::kFrontier)];
  j["fallback_path_share"] = r.path_m > 0.0 ? r.path_m_by_mode[static_cast<std::size_t>(PlanMode::kFrontier)] / r.path_m : 0.0;
  j["time_s"] = r.time_s;
  j["collisions"] = r.collisions;
  j["collision_events"] = nlohmann::json::array();
  for (const auto& e : r.collision_events) {
    j["collision_events"].push_back({{"time_s", e.time_s}, {"pose", {e.pose.x_m, e.pose.y_m, e.pose.theta_rad}}});
  }
  j["blocked_steps"] = r.blocked_steps;
  j["contact_time_s"] = r.contact_time_s;
  j["min_clearance_m"] = r.min_clearance_m;
  j["unseen_explorable_m2"] = r.unseen_explorable_m2;
  addMilestones(r.milestones, j);
  j["cycles"] = r.cycles.size();
  j["cycle_ms_median"] = q(cycle, 0.5);
  j["cycle_ms_p90"] = q(cycle, 0.9);
  j["cycle_cpu_ms_median"] = q(cpu, 0.5);
  j["cycle_cpu_ms_p90"] = q(cpu, 0.9);
  j["cycle_cpu_ms_p99"] = q(cpu, 0.99);
  j["plan_ms_median"] = q(plan, 0.5);
  j["plan_ms_p90"] = q(plan, 0.9);
  j["map_ms_median"] = q(map, 0.5);
  j["view_ms_median"] = q(view, 0.5);
  j["steps"] = r.steps;
  j["stop_reason"] = r.stop_reason;
  j["scans"] = r.scans;
  j["scans_integrated"] = r.scans_integrated;
  j["safety_interventions"] = r.safety_stops;
  j["recoveries"] = r.recoveries;
  j["approaches"] = r.approaches;
  j["hit_stops"] = r.hit_stops;
  j["stalls"] = r.stalls;
  j["back_outs"] = r.back_outs;
  j["deflected_steps"] = r.deflected_steps;
  j["goals_unresolved"] = r.goals_unresolved;
  j["blacklisted_goals"] = r.blacklisted_goals;
  j["wall_time_s"] = r.wall_time_s;
  j["sim_ms_total"] = r.sim_ms_total;
  j["cycle_ms_total"] = r.cycle_ms_total;
  j["coverage_target"] = config.coverage_target;
  j["max_time_s"] = config.max_time_s;
  std::map<std::string, int> decisions;
  for (const auto& c : r.cycles) ++decisions[toString(c.decision)];
  j["decisions"] = decisions;
  j["faults"] = faultsSummary(r, config);
  return j;
}

nlohmann::json faultsSummary(const MissionResult& r, const MissionConfig& config) {
  const FaultConfig& f = config.faults;
  const FaultCounts& in = r.faults;
  const Explorer::ScanHealth& seen = r.scan_health;
  nlohmann::json obstacles = nlohmann::json::array();
  for (const FaultCounts::Obstacle& o : in.obstacles) {
    obstacles.push_back({{"time_s", o.time_s}, {"x_m", o.centre.x_m}, {"y_m", o.centre.y_m}, {"size_m", o.size_m}, {"cells", o.cells}});
  }
  nlohmann::json j;
  j["settings"] = {{"dropout_probability", config.sim.scanner.dropout_probability},
                   {"range_noise_stddev_m", config.sim.scanner.range_noise_stddev_m},
                   {"nan_fraction", f.nan_fraction},
                   {"beam_count_change_every", f.beam_count_change_every},
                   {"late_fraction", f.late_fraction},
                   {"pose_jitter_m", f.pose_jitter_m},
                   {"pose_jitter_rad", f.pose_jitter_rad},
                   {"pose_jitter_correlation_s", f.pose_jitter_correlation_s},
                   {"obstacle_count", f.obstacle_count},
                   {"obstacle_first_s", f.obstacle_first_s},
                   {"obstacle_every_s", f.obstacle_every_s},
                   {"obstacle_size_m", f.obstacle_size_m},
                   {"obstacle_ahead_m", f.obstacle_ahead_m},
                   {"obstacle_may_block", f.obstacle_may_block}};
  j["injected"] = {{"scans_taken", in.scans_taken},
                   {"scans_delivered", in.scans_delivered},
                   {"scans_late", in.scans_late},
                   {"scans_undelivered", in.scans_undelivered},
                   {"scans_other_beam_count", in.scans_other_beam_count},
                   {"beams_nan", in.beams_nan},
                   {"beams_inf", in.beams_inf},
                   {"beams_dropped_out", in.beams_dropped_out},
                   {"pose_error_max_m", in.pose_error_max_m},
                   {"pose_error_rms_m", in.pose_error_rms_m},
                   {"obstacles", obstacles}};
  // The explorer's side: what arrived, and what it did about it.
  j["seen"] = {{"scans", seen.scans},
               {"beams", seen.beams},
               {"beams_invalid", seen.beams_invalid},
               {"beams_no_return", seen.beams_no_return},
               {"scans_other_beam_count", seen.scans_other_beam_count},
               {"scans_out_of_order", seen.scans_out_of_order},
               {"max_lateness_s", seen.max_lateness_s},
               {"paths_blocked", r.paths_blocked},
               {"new_obstacle_scans", r.new_obstacle_scans},
               {"safety_interventions", r.safety_stops},
               {"recoveries", r.recoveries},
               {"approaches", r.approaches},
               {"hit_stops", r.hit_stops},
               {"stalls", r.stalls},
               {"back_outs", r.back_outs},
               {"goals_unresolved", r.goals_unresolved},
               {"blacklisted_goals", r.blacklisted_goals},
               {"collisions", r.collisions},
               {"min_clearance_m", r.min_clearance_m}};
  return j;
}

std::string coverageCsv(const MissionResult& r) {
  std::ostringstream os;
  os << "time_s,path_m,coverage,map_entropy_nats\n";
  for (const auto& s : r.coverage_curve) {
    os << num(s.time_s) << ',' << num(s.path_m) << ',' << num(s.coverage) << ',' << num(s.map_entropy_nats, 9) << '\n';
  }
  return os.str();
}

std::string trajectoryCsv(const MissionResult& r) {
  std::ostringstream os;
  os << "time_s,x_m,y_m,theta_rad,v_mps,omega_radps\n";
  for (const auto& s : r.trajectory) {
    os << num(s.time_s) << ',' << num(s.pose.x_m, 9) << ',' << num(s.pose.y_m, 9) << ',' << num(s.pose.theta_rad) << ','
       << num(s.command.v_mps) << ',' << num(s.command.omega_radps) << '\n';
  }
  return os.str();
}

std::string cyclesCsv(const MissionResult& r) {
  std::ostringstream os;
  os << "time_s,scans,map_ms,view_ms,plan_ms,total_ms,cpu_ms,decision,frontiers\n";
  for (const auto& c : r.cycles) {
    os << num(c.time_s) << ',' << c.scans << ',' << num(c.map_ms) << ',' << num(c.view_ms) << ',' << num(c.plan_ms) << ','
       << num(c.totalMs()) << ',' << num(c.cpu_ms) << ',' << toString(c.decision) << ',' << c.frontiers << '\n';
  }
  return os.str();
}

const std::vector<std::string>& resultColumns() {
  static const std::vector<std::string> cols = {"map", "planner", "seed", "explorable_m2", "final_coverage",
                                                "path_m_90", "path_m_95", "path_m_99", "time_s_95", "collisions",
                                                "cycle_ms_median", "cycle_ms_p90", "steps", "stop_reason"};
  return cols;
}

ResultRow resultRowFromSummary(const nlohmann::json& j, const std::string& source) {
  const auto fail = [&](const std::string& key, const std::string& what) -> void {
    throw std::runtime_error(source + ": '" + key + "' " + what);
  };
  if (!j.is_object()) throw std::runtime_error(source + ": not a JSON object (an exploration summary)");
  const auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) fail(key, "is missing");
    return j.at(key);
  };
  const auto number = [&](const char* key) {
    const nlohmann::json& v = need(key);
    if (!v.is_number()) fail(key, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "must be finite");
    return d;
  };
  const auto count = [&](const char* key) {
    const nlohmann::json& v = need(key);
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0)) fail(key, "must be a count");
    return v.get<std::uint64_t>();
  };
  const auto textOf = [&](const char* key) {
    const nlohmann::json& v = need(key);
    if (!v.is_string()) fail(key, "must be text");
    return v.get<std::string>();
  };
  const auto maybe = [&](const char* key) -> std::optional<double> {
    const nlohmann::json& v = need(key);
    if (v.is_null()) return std::nullopt;
    if (!v.is_number() || !std::isfinite(v.get<double>())) fail(key, "must be a number or null");
    return v.get<double>();
  };
  ResultRow r;
  r.map = textOf("map");
  r.planner = textOf("planner");
  r.seed = count("seed");
  r.explorable_m2 = number("explorable_m2");
  r.final_coverage = number("final_coverage");
  r.path_m_90 = maybe("path_m_90");
  r.path_m_95 = maybe("path_m_95");
  r.path_m_99 = maybe("path_m_99");
  r.time_s_95 = maybe("time_s_95");
  r.collisions = count("collisions");
  r.cycle_ms_median = number("cycle_ms_median");
  r.cycle_ms_p90 = number("cycle_ms_p90");
  if (j.contains("cycle_cpu_ms_median") && j["cycle_cpu_ms_median"].is_number() &&
      std::isfinite(j["cycle_cpu_ms_median"].get<double>())) {
    r.cycle_cpu_ms_median = j["cycle_cpu_ms_median"].get<double>();
  }
  r.steps = count("steps");
  r.stop_reason = textOf("stop_reason");
  if (j.contains("noise_stddev_m") && j["noise_stddev_m"].is_number() && j["noise_stddev_m"].get<double>() > 0.0) {
    r.variant = "noise";
  }
  return r;
}

std::string resultsCsv(const std::vector<ResultRow>& rows) {
  std::ostringstream os;
  const auto& cols = resultColumns();
  for (std::size_t i = 0; i < cols.size(); ++i) os << (i ? "," : "") << cols[i];
  os << '\n';
  for (const ResultRow& r : rows) {
    os << csvField(r.map) << ',' << csvField(r.planner) << ',' << r.seed << ',' << num(r.explorable_m2) << ',' << num(r.final_coverage) << ','
       << cell(r.path_m_90) << ',' << cell(r.path_m_95) << ',' << cell(r.path_m_99) << ',' << cell(r.time_s_95) << ','
       << r.collisions << ',' << num(r.cycle_ms_median) << ',' << num(r.cycle_ms_p90) << ',' << r.steps << ','
       << csvField(r.stop_reason) << '\n';
  }
  return os.str();
}

std::string markdownTable(const std::vector<ResultRow>& rows) {
  std::ostringstream os;
  std::set<std::string> variants;
  for (const ResultRow& r : rows) variants.insert(r.variant);
  for (const std::string& variant : variants) {
    std::vector<std::string> planners;
    std::set<std::string> maps;
    for (const ResultRow& r : rows) {
      if (r.variant != variant) continue;
      if (std::find(planners.begin(), planners.end(), r.planner) == planners.end()) planners.push_back(r.planner);
      maps.insert(r.map);
    }
    os << "\n" << (variant.empty() ? "noise-free laser" : variant) << " (" << maps.size() << " maps):\n\n";
    os << "| planner | runs | reaching 95 % | path to 90 % (m) | path to 95 % (m) | path to 99 % (m) | time to 95 % (s) "
          "| collisions | cycle ms median / p90 | cycle CPU ms median |\n";
    os << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const std::string& p : planners) {
      std::vector<double> p90, p95, p99, t95, cm, cp, cpu;
      std::size_t runs = 0, reached = 0, collisions = 0;
      for (const ResultRow& r : rows) {
        if (r.variant != variant || r.planner != p) continue;
        ++runs;
        if (r.path_m_90) p90.push_back(*r.path_m_90);
        if (r.path_m_95) {
          ++reached;
          p95.push_back(*r.path_m_95);
        }
        if (r.path_m_99) p99.push_back(*r.path_m_99);
        if (r.time_s_95) t95.push_back(*r.time_s_95);
        collisions += r.collisions;
        cm.push_back(r.cycle_ms_median);
        cp.push_back(r.cycle_ms_p90);
        if (r.cycle_cpu_ms_median) cpu.push_back(*r.cycle_cpu_ms_median);
      }
      const auto med = [](const std::vector<double>& v, std::size_t runs_) {
        if (v.empty()) return std::string("-");
        return num(median(v), 4) + (v.size() < runs_ ? " (" + std::to_string(v.size()) + " runs)" : "");
      };
      os << "| " << p << " | " << runs << " | " << reached << " / " << runs << " | " << med(p90, runs) << " | "
         << med(p95, runs) << " | " << med(p99, runs) << " | " << med(t95, runs) << " | " << collisions << " | "
         << num(median(cm), 3) << " / " << num(median(cp), 3) << " | " << (cpu.empty() ? std::string("-") : num(median(cpu), 3))
         << " |\n";
    }
  }
  return os.str();
}

}  // namespace hilbert_explorer
