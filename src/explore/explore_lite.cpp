#include "hilbert_explorer/explore/explore_lite.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {
namespace {

// explore_lite's costmap values (costmap_2d/cost_values.h).
constexpr std::uint8_t kFreeSpace = 0;
constexpr std::uint8_t kLethal = 254;
constexpr std::uint8_t kNoInformation = 255;
// Two targets this close are the same goal (explore.cpp's operator== on points).
constexpr double kSameGoalM = 0.01;

std::uint8_t costmapValue(std::uint8_t cls) {
  switch (static_cast<CellClass>(cls)) {
    case CellClass::kFree: return kFreeSpace;
    case CellClass::kUnknown: return kNoInformation;
    case CellClass::kOccupied:
    case CellClass::kUncertain: return kLethal;
  }
  return kLethal;
}

// Neighbours in explore_lite's order (costmap_tools.h nhood4 / nhood8).
template <typename F>
void forNhood4(std::int32_t idx, int sx, int sy, F&& f) {
  const int x = idx % sx, y = idx / sx;
  if (x > 0) f(idx - 1);
  if (x < sx - 1) f(idx + 1);
  if (y > 0) f(idx - sx);
  if (y < sy - 1) f(idx + sx);
}
template <typename F>
void forNhood8(std::int32_t idx, int sx, int sy, F&& f) {
  forNhood4(idx, sx, sy, f);
  const int x = idx % sx, y = idx / sx;
  if (x > 0 && y > 0) f(idx - 1 - sx);
  if (x > 0 && y < sy - 1) f(idx - 1 + sx);
  if (x < sx - 1 && y > 0) f(idx + 1 - sx);
  if (x < sx - 1 && y < sy - 1) f(idx + 1 + sx);
}

}  // namespace

void ExploreLiteCost::validate() const {
  requireNonNegative("ExploreLiteCost::potential_scale", potential_scale);
  requireNonNegative("ExploreLiteCost::gain_scale", gain_scale);
  requireNonNegative("ExploreLiteCost::orientation_scale", orientation_scale);
  requireNonNegative("ExploreLiteCost::min_frontier_size_m", min_frontier_size_m);
}

void ExploreLitePlanner::Config::validate() const {
  cost.validate();
  requirePositive("ExploreLitePlanner::Config::planner_frequency_hz", planner_frequency_hz);
  requirePositive("ExploreLitePlanner::Config::progress_timeout_s", progress_timeout_s);
  requireField(blacklist_tolerance_cells >= 0, "ExploreLitePlanner::Config::blacklist_tolerance_cells", ">= 0",
               blacklist_tolerance_cells);
}

std::vector<ExploreLiteFrontier> exploreLiteSearch(const cv::Mat& classes, const GridGeometry& g, const Point2& robot,
                                                   const ExploreLiteCost& cost) {
  cost.validate();
  std::vector<ExploreLiteFrontier> out;
  const int mx = g.cellX(robot.x_m), my = g.cellY(robot.y_m);
  if (!g.contains(mx, my) || classes.rows != g.size_y || classes.cols != g.size_x) return out;
  const int sx = g.size_x, sy = g.size_y;
  const std::size_t n = g.numCells();
  std::vector<std::uint8_t> map(n);
  for (int y = 0; y < sy; ++y) {
    const std::uint8_t* row = classes.ptr<std::uint8_t>(y);
    for (int x = 0; x < sx; ++x) map[g.index(x, y)] = costmapValue(row[x]);
  }
  const auto pos = static_cast<std::int32_t>(g.index(mx, my));

  // The free cell nearest to the robot's (costmap_tools.h nearestCell: 8-connected BFS).
  std::int32_t start = pos;
  {
    std::vector<bool> seen(n, false);
    std::deque<std::int32_t> q{pos};
    seen[static_cast<std::size_t>(pos)] = true;
    while (!q.empty()) {
      const std::int32_t c = q.front();
      q.pop_front();
      if (map[static_cast<std::size_t>(c)] == kFreeSpace) {
        start = c;
        break;
      }
      forNhood8(c, sx, sy, [&](std::int32_t nb) {
        if (!seen[static_cast<std::size_t>(nb)]) {
          seen[static_cast<std::size_t>(nb)] = true;
          q.push_back(nb);
        }
      });
    }
  }

  std::vector<bool> frontier_flag(n, false), visited(n, false);
  const auto isNewFrontierCell = [&](std::int32_t c) {
    if (map[static_cast<std::size_t>(c)] != kNoInformation || frontier_flag[static_cast<std::size_t>(c)]) return false;
    bool free_nb = false;
    forNhood4(c, sx, sy, [&](std::int32_t nb) { free_nb = free_nb || map[static_cast<std::size_t>(nb)] == kFreeSpace; });
    return free_nb;
  };
  const Point2 ref = g.cellCentre(mx, my);
  const double res = g.resolution_m;
  const auto buildFrontier = [&](std::int32_t initial) {
    ExploreLiteFrontier f;
    f.cells.push_back(initial);
    f.size = 1;
    f.min_distance_m = std::numeric_limits<double>::infinity();
    double cx = 0.0, cy = 0.0;
    std::deque<std::int32_t> q{initial};
    while (!q.empty()) {
      const std::int32_t c = q.front();
      q.pop_front();
      forNhood8(c, sx, sy, [&](std::int32_t nb) {
        if (!isNewFrontierCell(nb)) return;
        frontier_flag[static_cast<std::size_t>(nb)] = true;
        const Point2 p = g.cellCentre(nb % sx, nb / sx);
        f.cells.push_back(nb);
        ++f.size;
        cx += p.x_m;
        cy += p.y_m;
        const double d = distance(ref, p);
        if (d < f.min_distance_m) {
          f.min_distance_m = d;
          f.middle = p;
        }
        q.push_back(nb);
      });
    }
    // The initial cell is in `size` but not in the sum (frontier_search.cpp; file comment).
    f.centroid = {cx / f.size, cy / f.size};
    return f;
  };

  std::deque<std::int32_t> bfs{start};
  visited[static_cast<std::size_t>(start)] = true;
  while (!bfs.empty()) {
    const std::int32_t c = bfs.front();
    bfs.pop_front();
    forNhood4(c, sx, sy, [&](std::int32_t nb) {
      const auto i = static_cast<std::size_t>(nb);
      if (map[i] <= map[static_cast<std::size_t>(c)] && !visited[i]) {
        visited[i] = true;
        bfs.push_back(nb);
      } else if (isNewFrontierCell(nb)) {
        frontier_flag[i] = true;
        ExploreLiteFrontier f = buildFrontier(nb);
        if (f.size * res >= cost.min_frontier_size_m) out.push_back(std::move(f));
      }
    });
  }
  for (ExploreLiteFrontier& f : out) {
    f.cost = cost.potential_scale * f.min_distance_m * res - cost.gain_scale * f.size * res;
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ExploreLiteFrontier& a, const ExploreLiteFrontier& b) { return a.cost < b.cost; });
  return out;
}

bool onExploreLiteBlacklist(const std::vector<Point2>& blacklist, const Point2& p, double tolerance_m) {
  return std::any_of(blacklist.begin(), blacklist.end(), [&](const Point2& b) {
    return std::fabs(p.x_m - b.x_m) < tolerance_m && std::fabs(p.y_m - b.y_m) < tolerance_m;
  });
}

FrontierGoal exploreLiteApproach(const PlanningContext& context, const ExploreLiteFrontier& f) {
  if (!context.paths().hasStart()) return {};
  Frontier cluster;
  cluster.cells = f.cells;
  cluster.centroid = f.centroid;
  return context.paths().approach(cluster, &f.centroid);
}

std::optional<FrontierGoal> exploreLiteGoal(const PlanningContext& context, const ExploreLiteCost& cost) {
  for (const ExploreLiteFrontier& f : exploreLiteSearch(context.view().frontierClasses(), context.view().geometry(),
                                                        context.robot().position(), cost)) {
    const FrontierGoal goal = exploreLiteApproach(context, f);
    if (goal.reachable() && !context.blacklist().contains(goal.position)) return goal;
  }
  return std::nullopt;
}

ExploreLitePlanner::ExploreLitePlanner(const Config& config) : config_(config) { config_.validate(); }

std::optional<Plan> ExploreLitePlanner::send(const PlanningContext& context, const ExploreLiteFrontier& f) const {
  FrontierGoal goal = exploreLiteApproach(context, f);
  if (!goal.reachable()) {
    // move_base plans through unknown space to the centroid; this robot drives through known-free
    // space only, so it heads for the reachable cell nearest to the centroid (file comment).
    const PathSearch& paths = context.paths();
    const GridGeometry& g = context.view().geometry();
    double best = std::numeric_limits<double>::infinity();
    for (std::int32_t c = 0; c < static_cast<std::int32_t>(g.numCells()); ++c) {
      if (!paths.reachable(c)) continue;
      const double d = distance(g.cellCentre(c % g.size_x, c / g.size_x), f.centroid);
      if (d < best) {
        best = d;
        goal.cell = c;
      }
    }
    if (goal.cell < 0) return std::nullopt;
    goal.position = g.cellCentre(goal.cell % g.size_x, goal.cell / g.size_x);
    goal.path_length_m = paths.lengthTo(goal.cell);
  }
  if (context.blacklist().contains(goal.position)) return std::nullopt;
  Plan p;
  p.path = context.paths().pathTo(goal.cell);
  if (p.path.size() < 2) return std::nullopt;  // already there: see the file comment
  p.mode = PlanMode::kFrontier;
  p.goal = goal.position;
  p.commit_m = 0.0;
  p.expected_gain = {-f.cost};
  return p;
}

PlanOutcome ExploreLitePlanner::plan(const PlanningContext& context) {
  if (stopped_) return PlanOutcome::stopped();
  const double t = context.timeS();
  const double period_s = 1.0 / config_.planner_frequency_hz;
  bool tick = false;
  if (!first_tick_s_) {
    first_tick_s_ = t;
    next_tick_s_ = t;
  }
  if (t >= next_tick_s_ - 1e-6) {  // a driver's rounded clock must not skip a tick
    tick = true;
    const double k = std::floor((t + 1e-6 - *first_tick_s_) / period_s) + 1.0;
    next_tick_s_ = *first_tick_s_ + k * period_s;
  }
  const Plan* cur = context.current();
  const bool following = cur != nullptr && cur->goal.has_value();
  if (following && !tick && !context.currentBlocked()) return PlanOutcome::keep();
  return makePlan(context);
}

PlanOutcome ExploreLitePlanner::makePlan(const PlanningContext& context) {
  // No start cell (the robot stands within the margin of a wall after a map update): every goal
  // would look unreachable, but the failure is the robot's, not a goal's. move_base would run its
  // recovery behaviours; so does the explorer (recovery.h), and nothing is blacklisted.
  if (!context.paths().hasStart()) return PlanOutcome::finished();
  const double t = context.timeS();
  const Plan* cur = context.current();
  const bool following = cur != nullptr && cur->goal.has_value() && !context.currentBlocked();
  const std::vector<ExploreLiteFrontier> frontiers = exploreLiteSearch(
      context.view().frontierClasses(), context.view().geometry(), context.robot().position(), config_.cost);
  const double tolerance_m = config_.blacklist_tolerance_cells * context.view().geometry().resolution_m;
  // explore_lite's makePlan calls itself after each blacklisting; the map is the same, so the
  // search is too and a loop over it is the same recursion. Each pass blacklists one centroid.
  for (;;) {
    const auto it = std::find_if(frontiers.begin(), frontiers.end(), [&](const ExploreLiteFrontier& f) {
      return !onExploreLiteBlacklist(blacklist_, f.centroid, tolerance_m);
    });
    if (it == frontiers.end()) {
      stopped_ = true;  // explore_lite's stop(): its timer ends, it never plans again
      return PlanOutcome::stopped();
    }
    const Point2 target = it->centroid;
    const bool same_goal = prev_goal_ && distance(*prev_goal_, target) < kSameGoalM;
    prev_goal_ = target;
    if (!same_goal || prev_distance_m_ > it->min_distance_m) {
      last_progress_s_ = t;
      prev_distance_m_ = it->min_distance_m;
    }
    if (t - last_progress_s_ > config_.progress_timeout_s) {
      blacklist_.push_back(target);
      continue;
    }
    if (same_goal && following) return PlanOutcome::keep();
    if (same_goal && cur == nullptr) {  // arrived, and the same target again (file comment)
      blacklist_.push_back(target);
      continue;
    }
    std::optional<Plan> p = send(context, *it);
    if (!p) {  // explore_lite's goal would be aborted (file comment)
      blacklist_.push_back(target);
      continue;
    }
    return PlanOutcome::newPlan(std::move(*p));
  }
}

}  // namespace hilbert_explorer
