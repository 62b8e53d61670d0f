#include "hilbert_explorer/explore/path_search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/grid_traversal.h"

namespace hilbert_explorer {

void PathSearchConfig::validate() const {
  requireNonNegative("PathSearchConfig::clearance_cost_weight", clearance_cost_weight);
  requirePositive("PathSearchConfig::preferred_clearance_m", preferred_clearance_m);
  requirePositive("PathSearchConfig::approach_radius_m", approach_radius_m);
  requirePositive("PathSearchConfig::start_search_radius_m", start_search_radius_m);
}

std::int32_t PathSearch::cellOf(const Point2& p) const {
  const GridGeometry& g = view_.geometry();
  const int ix = g.cellX(p.x_m), iy = g.cellY(p.y_m);
  return g.contains(ix, iy) ? static_cast<std::int32_t>(g.index(ix, iy)) : -1;
}

PathSearch::PathSearch(const MapView& view, const Point2& start, const PathSearchConfig& config)
    : view_(view), config_(config), start_(start) {
  config_.validate();
  cspace_ = fitMask(view_.blockedMask(), view_.config().passageRadiusM());
  // The shortcuts' space is the safety disc's alone (never the driven cells, where only the
  // robot's own disc fits), so it is taken before the driven cells join the configuration space.
  wide_ = view_.config().passageRadiusM() < view_.config().safetyRadiusM()
              ? fitMask(view_.blockedMask(), view_.config().safetyRadiusM())
              : cspace_.clone();
  cv::bitwise_or(cspace_, view_.drivenPassable(), cspace_);  // the way the robot came (driven_space.h)
  search(start);
}

PathSearch::PathSearch(const PathSearch& spaces, const Point2& start)
    : view_(spaces.view_), config_(spaces.config_), start_(start), cspace_(spaces.cspace_), wide_(spaces.wide_) {
  search(start);  // the spaces are shared read-only (cv::Mat headers): no fitMask again
}

void PathSearch::search(const Point2& start) {
  const GridGeometry& g = view_.geometry();
  const std::size_t n = g.numCells();
  constexpr float kInf = std::numeric_limits<float>::infinity();
  cost_.assign(n, kInf);
  length_.assign(n, kInf);
  parent_.assign(n, -1);
  const std::uint8_t* cs = cspace_.ptr<std::uint8_t>(0);

  // Start: the robot's cell, else the nearest configuration-space cell within the search radius.
  const int sx = g.cellX(start.x_m), sy = g.cellY(start.y_m);
  const int k = static_cast<int>(std::ceil(config_.start_search_radius_m / g.resolution_m));
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const int x = sx + dx, y = sy + dy;
      if (!g.contains(x, y) || !cs[g.index(x, y)]) continue;
      const Point2 c = g.cellCentre(x, y);
      const double d = distance(c, start);
      if (d <= config_.start_search_radius_m && d < best) {
        best = d;
        start_cell_ = static_cast<std::int32_t>(g.index(x, y));
      }
    }
  }
  if (start_cell_ < 0) return;

  const cv::Mat& dist = view_.distanceField();
  const float* clearance = dist.ptr<float>(0);
  const double res = g.resolution_m;
  const auto step_cost = [&](std::size_t cell, double len) {
    const double c = clearance[cell];
    const double pen = std::max(0.0, 1.0 - c / config_.preferred_clearance_m);
    return len * (1.0 + config_.clearance_cost_weight * pen);
  };
  using Item = std::pair<float, std::int32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  cost_[static_cast<std::size_t>(start_cell_)] = 0.0f;
  length_[static_cast<std::size_t>(start_cell_)] = static_cast<float>(best);
  open.emplace(0.0f, start_cell_);
  constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double diag = res * std::sqrt(2.0);
  while (!open.empty()) {
    const auto [c0, cell] = open.top();
    open.pop();
    if (c0 > cost_[static_cast<std::size_t>(cell)]) continue;
    const int x = cell % g.size_x, y = cell / g.size_x;
    for (int d = 0; d < 8; ++d) {
      const int nx = x + kDx[d], ny = y + kDy[d];
      if (!g.contains(nx, ny)) continue;
      const std::size_t ni = g.index(nx, ny);
      if (!cs[ni]) continue;
      // Diagonal steps must not cut the corner of a cell outside the configuration space.
      if (d >= 4 && (!cs[g.index(x + kDx[d], y)] || !cs[g.index(x, y + kDy[d])])) continue;
      const double len = d < 4 ? res : diag;
      const auto nc = static_cast<float>(c0 + step_cost(ni, len));
      if (nc < cost_[ni]) {
        cost_[ni] = nc;
        length_[ni] = static_cast<float>(length_[static_cast<std::size_t>(cell)] + len);
        parent_[ni] = cell;
        open.emplace(nc, static_cast<std::int32_t>(ni));
      }
    }
  }
}

double PathSearch::costTo(std::int32_t cell) const {
  if (cell < 0 || static_cast<std::size_t>(cell) >= cost_.size()) return std::numeric_limits<double>::infinity();
  return cost_[static_cast<std::size_t>(cell)];
}

double PathSearch::lengthTo(std::int32_t cell) const {
  if (cell < 0 || static_cast<std::size_t>(cell) >= length_.size()) return std::numeric_limits<double>::infinity();
  return length_[static_cast<std::size_t>(cell)];
}

bool PathSearch::lineOfSight(std::int32_t a, std::int32_t b) const {
  const GridGeometry& g = view_.geometry();
  const Point2 pa = g.cellCentre(a % g.size_x, a / g.size_x), pb = g.cellCentre(b % g.size_x, b / g.size_x);
  const std::uint8_t* wide = wide_.ptr<std::uint8_t>(0);
  return traverseGrid(g, pa, pb, [&](int ix, int iy, double, double) { return wide[g.index(ix, iy)] != 0; });
}

std::vector<Point2> PathSearch::pathTo(std::int32_t cell) const {
  if (!reachable(cell)) return {};
  std::vector<std::int32_t> cells;
  for (std::int32_t c = cell; c >= 0; c = parent_[static_cast<std::size_t>(c)]) cells.push_back(c);
  std::reverse(cells.begin(), cells.end());  // start cell first
  const GridGeometry& g = view_.geometry();
  std::vector<Point2> out{start_};
  std::size_t i = 0;
  while (i + 1 < cells.size()) {
    // Greedy line of sight: extend the shortcut from cells[i] while every cell it crosses is in
    // the configuration space. O(path cells x shortcut length).
    std::size_t j = i + 1;
    while (j + 1 < cells.size() && lineOfSight(cells[i], cells[j + 1])) ++j;
    out.push_back(g.cellCentre(cells[j] % g.size_x, cells[j] / g.size_x));
    i = j;
  }
  if (cells.size() == 1) out.push_back(g.cellCentre(cells[0] % g.size_x, cells[0] / g.size_x));
  return out;
}

FrontierGoal PathSearch::approach(const Frontier& f, const Point2* toward) const {
  const GridGeometry& g = view_.geometry();
  const int k = static_cast<int>(std::ceil(config_.approach_radius_m / g.resolution_m));
  const double r2 = (config_.approach_radius_m / g.resolution_m) * (config_.approach_radius_m / g.resolution_m);
  FrontierGoal goal;
  goal.frontier_id = f.id;
  double best = std::numeric_limits<double>::infinity();
  for (const std::int32_t fc : f.cells) {
    const int fx = fc % g.size_x, fy = fc / g.size_x;
    for (int dy = -k; dy <= k; ++dy) {
      for (int dx = -k; dx <= k; ++dx) {
        if (dx * dx + dy * dy > r2) continue;
        const int x = fx + dx, y = fy + dy;
        if (!g.contains(x, y)) continue;
        const auto c = static_cast<std::int32_t>(g.index(x, y));
        const double cost = costTo(c);
        if (cost == std::numeric_limits<double>::infinity()) continue;
        double key = cost;
        if (toward) {
          const Point2 p = g.cellCentre(x, y);
          key = distance(p, *toward);
        }
        if (key < best) {
          best = key;
          goal.cell = c;
          goal.cost = cost;
        }
      }
    }
  }
  if (goal.cell >= 0) {
    goal.position = g.cellCentre(goal.cell % g.size_x, goal.cell / g.size_x);
    goal.path_length_m = lengthTo(goal.cell);
  }
  return goal;
}

std::vector<FrontierGoal> PathSearch::frontierGoals(const FrontierSet& frontiers) const {
  std::vector<FrontierGoal> goals;
  goals.reserve(frontiers.frontiers.size());
  for (const Frontier& f : frontiers.frontiers) goals.push_back(approach(f));
  return goals;
}

}  // namespace hilbert_explorer
