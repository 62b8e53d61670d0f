// frontier-tour (frontier_tour.h): the exact open tour against every permutation on random
// asymmetric costs, its bad input, and the planner on two partly seen crossing corridors: it
// goes to the first viewpoint of its tour, a tour no longer than visiting the same viewpoints
// nearest first, and keeps its goal until a re-plan is due.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "explore/explore_worlds.h"
#include "hilbert_explorer/explore/frontier_tour.h"
#include "hilbert_explorer/explore/frontiers.h"
#include "hilbert_explorer/explore/planners.h"

namespace he = hilbert_explorer;
using he::explore_test::paintWorld;
using he::explore_test::scannedMap;

namespace {

constexpr double kCostTol = 1e-9;

double tourCost(const std::vector<int>& order, const std::vector<double>& d0, const std::vector<std::vector<double>>& d) {
  double c = d0[static_cast<std::size_t>(order[0])];
  for (std::size_t i = 1; i < order.size(); ++i) c += d[static_cast<std::size_t>(order[i - 1])][static_cast<std::size_t>(order[i])];
  return c;
}

TEST(ShortestOpenTour, IsTheBestOfEveryPermutation) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.5, 20.0);
  for (int n = 1; n <= 7; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> d0(static_cast<std::size_t>(n));
      std::vector<std::vector<double>> d(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(n), 0.0));
      for (auto& v : d0) v = u(rng);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) d[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = i == j ? 0.0 : u(rng);
      }
      const std::vector<int> order = he::shortestOpenTour(d0, d);
      std::vector<int> sorted = order;
      std::sort(sorted.begin(), sorted.end());
      std::vector<int> perm(static_cast<std::size_t>(n));
      std::iota(perm.begin(), perm.end(), 0);
      ASSERT_EQ(sorted, perm) << "each place once";
      double best = std::numeric_limits<double>::infinity();
      do {
        best = std::min(best, tourCost(perm, d0, d));
      } while (std::next_permutation(perm.begin(), perm.end()));
      EXPECT_NEAR(tourCost(order, d0, d), best, kCostTol) << "n " << n << " trial " << trial;
    }
  }
}

TEST(ShortestOpenTour, RejectsBadInput) {
  EXPECT_TRUE(he::shortestOpenTour({}, {}).empty());
  EXPECT_THROW(he::shortestOpenTour({1.0, 2.0}, {{0.0, 1.0}}), std::invalid_argument);
  const std::size_t big = he::kMaxTourSize + 1;
  EXPECT_THROW(he::shortestOpenTour(std::vector<double>(big, 1.0), std::vector<std::vector<double>>(big, std::vector<double>(big, 1.0))),
               std::invalid_argument);
  he::FrontierScoring c;
  c.tour_max_viewpoints = 0;
  EXPECT_THROW(c.validate(), std::invalid_argument);
  c.tour_max_viewpoints = he::kMaxTourSize + 1;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

// Two 2 m corridors crossing, 28 m long each, scanned (8 m range) from west of the crossing: a
// frontier down each arm, at different distances.
constexpr double kRobotX = 12.0, kRobotY = 15.0;
struct PartlySeenTour : ::testing::Test {
  std::shared_ptr<const he::GroundTruthGrid> world = paintWorld(30.0, 30.0, {{1.0, 14.0, 29.0, 16.0}, {14.0, 1.0, 16.0, 29.0}});
  he::RealTimeHilbertMap map = scannedMap(*world, {{kRobotX, kRobotY, 0.0}, {15.0, kRobotY, 0.0}});
  he::MapView view{map.map(), nullptr, he::MapViewConfig()};
  he::FrontierSet frontiers = he::detectFrontiers(view);
  he::GoalBlacklist blacklist;
  he::PathSearchConfig paths;
  he::PlanningContext context(double t, const he::Plan* current) const {
    return he::PlanningContext(view, frontiers, {kRobotX, kRobotY, 0.0}, t, paths, blacklist, current, 0.0, false);
  }
  static he::FrontierPlanner planner() {
    he::PlannerSettings s;
    return he::FrontierPlanner(s.tour);
  }
};

TEST_F(PartlySeenTour, GoesToItsTourFirstAndTheTourIsNoLongerThanNearestFirst) {
  he::FrontierPlanner p = planner();
  const he::PlanOutcome out = p.plan(context(0.0, nullptr));
  ASSERT_EQ(out.kind, he::PlanOutcome::Kind::kNewPlan);
  std::vector<he::Point2> tour;
  ASSERT_TRUE(he::tourGoal(context(0.0, nullptr), he::FrontierScoring().tour_max_viewpoints, &tour).has_value());
  ASSERT_GE(tour.size(), 2u) << "several frontiers to order";
  EXPECT_LT(he::distance(*out.plan.goal, tour.front()), 1e-9);
  // The tour's length and the nearest-first order's over the same viewpoints, by path.
  const he::PathSearch from_robot(view, {kRobotX, kRobotY}, paths);
  const auto length = [&](const std::vector<he::Point2>& order) {
    double total = from_robot.lengthTo(from_robot.cellOf(order.front()));
    for (std::size_t i = 1; i < order.size(); ++i) {
      const he::PathSearch s(from_robot, order[i - 1]);
      total += s.lengthTo(s.cellOf(order[i]));
    }
    return total;
  };
  std::vector<he::Point2> nearest_first, left = tour;
  he::Point2 at{kRobotX, kRobotY};
  while (!left.empty()) {
    const he::PathSearch s(from_robot, at);
    const auto it = std::min_element(left.begin(), left.end(), [&](const he::Point2& a, const he::Point2& b) {
      return s.lengthTo(s.cellOf(a)) < s.lengthTo(s.cellOf(b));
    });
    at = *it;
    nearest_first.push_back(at);
    left.erase(it);
  }
  EXPECT_LE(length(tour), length(nearest_first) + 1e-6);
}

TEST_F(PartlySeenTour, KeepsItsGoalUntilARePlanIsDue) {
  he::FrontierPlanner p = planner();
  const double period_s = p.config().replan_period_s;
  ASSERT_GT(period_s, 0.0);
  const he::PlanOutcome first = p.plan(context(0.0, nullptr));
  ASSERT_EQ(first.kind, he::PlanOutcome::Kind::kNewPlan);
  EXPECT_EQ(p.plan(context(0.5 * period_s, &first.plan)).kind, he::PlanOutcome::Kind::kKeepCurrent);
  // Due, with the same view: the same tour, so the same goal and the path kept.
  EXPECT_EQ(p.plan(context(1.5 * period_s, &first.plan)).kind, he::PlanOutcome::Kind::kKeepCurrent);
}

}  // namespace
