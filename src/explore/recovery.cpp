#include "hilbert_explorer/explore/recovery.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/grid_mask.h"

namespace hilbert_explorer {
namespace {

// Whether the straight move from `from` to `to` crosses only free cells of the view (sampled every
// half cell): a recovery move leads out of a tight spot, never through the wall beside it into
// the room behind (the clearest cell within the radius may lie there).
bool clearLine(const MapView& v, const Point2& from, const Point2& to) {
  const double res = v.geometry().resolution_m;
  const double len = distance(from, to);
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * res))));
  for (int i = 1; i <= n; ++i) {
    const double u = static_cast<double>(i) / n;
    if (v.clearanceM({from.x_m + u * (to.x_m - from.x_m), from.y_m + u * (to.y_m - from.y_m)}) <= 0.0) return false;
  }
  return true;
}
}  // namespace

const char* toString(ExplorerStop stop) {
  switch (stop) {
    case ExplorerStop::kNoFrontiers: return "no_frontiers";
    case ExplorerStop::kStuck: return "stuck";
    case ExplorerStop::kNone: break;
  }
  return "";
}

void RecoveryPlanner::Config::validate() const {
  requirePositive("Explorer::Config::recovery_radius_m", recovery_radius_m);
  requireField(max_recoveries >= 1, "Explorer::Config::max_recoveries", ">= 1", max_recoveries);
  requirePositive("Explorer::Config::approach_min_gain_m", approach_min_gain_m);
  requirePositive("RecoveryPlanner::Config::min_move_m", min_move_m);
  requireField(recovery_radius_m > min_move_m, "Explorer::Config::recovery_radius_m",
               "> the least recovery move (two map cells, or the follower's goal tolerance plus one)", recovery_radius_m);
}

RecoveryPlanner::RecoveryPlanner(const Config& config) : config_((config.validate(), config)) {}

RecoveryPlanner::Decision RecoveryPlanner::decide(const PlanningContext& context, bool blocked) {
  Decision out;
  const bool has_start = context.paths().hasStart();
  const bool unreachable_frontiers = !context.frontiers().frontiers.empty();
  const bool left = in_a_row_ < config_.max_recoveries;
  if (unreachable_frontiers && !blocked && left) {
    // First, as close to them as the view lets the robot go.
    if (std::optional<Plan> near = approachPlan(context, config_.approach_min_gain_m)) {
      ++in_a_row_;
      out.action = Action::kApproach;
      out.plan = std::move(near);
      return out;
    }
  }
  if (!has_start || blocked || unreachable_frontiers) {
    if (left) {
      if (std::optional<Plan> rec = recoveryPlan(context, config_.recovery_radius_m, config_.min_move_m)) {
        ++in_a_row_;
        out.action = Action::kRecovery;
        out.plan = std::move(rec);
        return out;
      }
      if ((blocked || unreachable_frontiers) && has_start) {
        ++in_a_row_;
        out.action = Action::kRetry;
        return out;
      }
    }
    out.stop = has_start && !blocked ? ExplorerStop::kNoFrontiers : ExplorerStop::kStuck;
    return out;
  }
  out.stop = ExplorerStop::kNoFrontiers;
  return out;
}

std::optional<Plan> RecoveryPlanner::recoveryPlan(const PlanningContext& context, double radius_m, double min_move_m) {
  const MapView& v = context.view();
  const GridGeometry& g = v.geometry();
  const cv::Mat cspace = fitMask(v.blockedMask(), v.config().safetyRadiusM());
  const Point2 p = context.robot().position();
  const int k = static_cast<int>(std::ceil(radius_m / g.resolution_m));
  const int cx = g.cellX(p.x_m), cy = g.cellY(p.y_m);
  double best = -1.0;
  Point2 target;
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (!g.contains(x, y) || !cspace.at<std::uint8_t>(y, x)) continue;
      const Point2 c = g.cellCentre(x, y);
      if (distance(c, p) > radius_m || distance(c, p) < min_move_m) continue;
      const double clear = v.distanceField().at<float>(y, x) - 0.1 * distance(c, p);
      if (clear > best && clearLine(v, p, c)) {
        best = clear;
        target = c;
      }
    }
  }
  if (best < 0.0) return std::nullopt;
  Plan plan;
  plan.path = {p, target};
  plan.mode = PlanMode::kRecovery;
  return plan;
}

std::optional<Plan> RecoveryPlanner::approachPlan(const PlanningContext& context, double min_gain_m) {
  // One distance transform from the frontier cells.
  const PathSearch& paths = context.paths();
  if (!paths.hasStart()) return std::nullopt;
  const GridGeometry& g = context.view().geometry();
  cv::Mat not_frontier(g.size_y, g.size_x, CV_8U, cv::Scalar(255));
  bool any = false;
  for (const Frontier& f : context.frontiers().frontiers) {
    for (const std::int32_t c : f.cells) {
      const int ix = c % g.size_x, iy = c / g.size_x;
      if (context.blacklist().contains(g.cellCentre(ix, iy))) continue;
      not_frontier.at<std::uint8_t>(iy, ix) = 0;
      any = true;
    }
  }
  if (!any) return std::nullopt;
  cv::Mat cells_to_frontier;
  cv::distanceTransform(not_frontier, cells_to_frontier, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const std::int32_t robot_cell = paths.cellOf(context.robot().position());
  if (robot_cell < 0) return std::nullopt;
  const float* d = cells_to_frontier.ptr<float>(0);
  std::int32_t best = -1;
  for (std::int32_t c = 0; c < static_cast<std::int32_t>(g.numCells()); ++c) {
    if (!paths.reachable(c)) continue;
    if (best < 0 || d[c] < d[best] || (d[c] == d[best] && paths.lengthTo(c) < paths.lengthTo(best))) best = c;
  }
  if (best < 0) return std::nullopt;
  const double gain_m = (d[robot_cell] - d[best]) * g.resolution_m;
  if (gain_m < min_gain_m) return std::nullopt;
  Plan plan;
  plan.path = paths.pathTo(best);
  if (plan.path.size() < 2) return std::nullopt;
  plan.mode = PlanMode::kApproach;
  return plan;
}

}  // namespace hilbert_explorer
