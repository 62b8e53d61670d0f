#include "hilbert_explorer/explore/frontier_tour.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

std::vector<int> shortestOpenTour(const std::vector<double>& from_start, const std::vector<std::vector<double>>& between) {
  const int n = static_cast<int>(from_start.size());
  if (n > kMaxTourSize) {
    throw std::invalid_argument("shortestOpenTour: " + std::to_string(n) + " places, more than kMaxTourSize (" +
                                std::to_string(kMaxTourSize) + ")");
  }
  if (static_cast<int>(between.size()) != n) throw std::invalid_argument("shortestOpenTour: between must be n x n");
  for (const auto& row : between) {
    if (static_cast<int>(row.size()) != n) throw std::invalid_argument("shortestOpenTour: between must be n x n");
  }
  if (n == 0) return {};
  // cost[mask][j]: the cheapest path from the start through the places of `mask`, ending at j.
  const std::size_t subsets = std::size_t{1} << n;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> cost(subsets * static_cast<std::size_t>(n), kInf);
  std::vector<std::int8_t> prev(subsets * static_cast<std::size_t>(n), -1);
  const auto at = [n](std::size_t mask, int j) { return mask * static_cast<std::size_t>(n) + static_cast<std::size_t>(j); };
  for (int j = 0; j < n; ++j) cost[at(std::size_t{1} << j, j)] = from_start[static_cast<std::size_t>(j)];
  for (std::size_t mask = 1; mask < subsets; ++mask) {
    for (int j = 0; j < n; ++j) {
      const double c = cost[at(mask, j)];
      if (!(mask >> j & 1u) || c == kInf) continue;
      for (int k = 0; k < n; ++k) {
        if (mask >> k & 1u) continue;
        const std::size_t next = mask | std::size_t{1} << k;
        const double nc = c + between[static_cast<std::size_t>(j)][static_cast<std::size_t>(k)];
        if (nc < cost[at(next, k)]) {
          cost[at(next, k)] = nc;
          prev[at(next, k)] = static_cast<std::int8_t>(j);
        }
      }
    }
  }
  const std::size_t all = subsets - 1;
  int last = 0;
  for (int j = 1; j < n; ++j) {
    if (cost[at(all, j)] < cost[at(all, last)]) last = j;
  }
  std::vector<int> order;
  for (std::size_t mask = all; last >= 0;) {
    order.push_back(last);
    const int p = prev[at(mask, last)];
    mask &= ~(std::size_t{1} << last);
    last = p;
  }
  std::reverse(order.begin(), order.end());
  return order;
}

std::optional<FrontierGoal> tourGoal(const PlanningContext& context, int max_viewpoints, std::vector<Point2>* tour) {
  requireField(max_viewpoints >= 1 && max_viewpoints <= kMaxTourSize, "tourGoal: max_viewpoints", "in [1, 16] (kMaxTourSize)",
               max_viewpoints);
  if (tour != nullptr) tour->clear();
  if (!context.paths().hasStart()) return std::nullopt;
  std::vector<FrontierGoal> goals;
  for (const FrontierGoal& g : context.frontierGoals()) {
    if (g.reachable() && !context.blacklist().contains(g.position)) goals.push_back(g);
  }
  if (goals.empty()) return std::nullopt;
  std::stable_sort(goals.begin(), goals.end(),
                   [](const FrontierGoal& a, const FrontierGoal& b) { return a.path_length_m < b.path_length_m; });
  if (goals.size() > static_cast<std::size_t>(max_viewpoints)) goals.resize(static_cast<std::size_t>(max_viewpoints));

  const std::size_t n = goals.size();
  std::vector<double> from_start(n);
  std::vector<std::vector<double>> between(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) from_start[i] = goals[i].path_length_m;
  for (std::size_t i = 0; i < n; ++i) {
    const PathSearch from(context.paths(), goals[i].position);
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      const double d = from.lengthTo(goals[j].cell);
      between[i][j] = d < std::numeric_limits<double>::infinity() ? d : from_start[i] + from_start[j];  // via the robot
    }
  }
  const std::vector<int> order = shortestOpenTour(from_start, between);
  if (tour != nullptr) {
    for (const int i : order) tour->push_back(goals[static_cast<std::size_t>(i)].position);
  }
  return goals[static_cast<std::size_t>(order.front())];
}

}  // namespace hilbert_explorer
