#include "hilbert_explorer/explore/safety_governor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/control/unicycle.h"
#include "hilbert_explorer/explore/map_view.h"

namespace hilbert_explorer {
namespace {
// The view's check: the disc in known-free space, or a cell of the way the robot came where its
// disc overlaps no occupied cell (MapView::isDrivenPassable): the path search plans through those,
// and a governor that held them unsafe would stop the robot on every such path.
bool viewAllows(const MapView& view, const Point2& p, double radius_m) {
  return view.isSafe(p, radius_m) || view.isDrivenPassable(p);
}
}  // namespace

bool inTheOpen(const MapView* view, const Point2& p) {
  // Not next to: the nearest blocked centre is farther than a diagonal neighbour's (1.41 cells).
  return !view || (view->classAt(p) == CellClass::kFree && view->clearanceM(p) > 1.5 * view->geometry().resolution_m);
}

void SafetyGovernor::Config::validate() const {
  requirePositive("SafetyGovernor::Config::robot_radius_m", robot_radius_m);
  requireNonNegative("Explorer::Config::safety_lookahead_s", lookahead_s);
  requireNonNegative("Explorer::Config::hit_safety_range_m", hit_range_m);
  requireNonNegative("Explorer::Config::hit_safety_margin_m", hit_margin_m);
  requireNonNegative("Explorer::Config::hit_contact_margin_m", contact_margin_m);
  requireNonNegative("SafetyGovernor::Config::max_angular_speed_radps", max_angular_speed_radps);
  requireNonNegative("Explorer::Config::hit_max_deflection_radps", max_deflection_radps);
}

SafetyGovernor::SafetyGovernor(const Config& config) : config_((config.validate(), config)) {}

void SafetyGovernor::takeHits(const LaserScan& scan, const MapView* view) {
  if (config_.hit_range_m <= 0.0) return;
  previous_hits_.swap(hits_);
  hits_.clear();
  previous_contacts_.swap(contacts_);
  contacts_.clear();
  const Pose2& s = scan.T_map_sensor;
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!std::isfinite(r) || r <= 0.0 || r > config_.hit_range_m || scan.isNoReturn(i)) continue;
    const double a = scan.beamAngleInMapRad(i);
    const Point2 hit{s.x_m + r * std::cos(a), s.y_m + r * std::sin(a)};
    if (inTheOpen(view, hit)) {
      hits_.push_back(hit);
    } else if (config_.contact_check) {
      contacts_.push_back(hit);  // a wall the view knows: the view keeps the margin, this the contact
    }
  }
}

std::vector<Point2> SafetyGovernor::inTheWay(const std::vector<Point2>* const (&hits)[2], const Pose2& pose, double v_mps,
                                             double omega_radps, double reach_m, bool first_only) const {
  std::vector<Point2> out;
  if (config_.lookahead_s <= 0.0) return out;
  constexpr int kSamples = 5;  // along the look-ahead arc: 0.08 s apart at the default 0.4 s
  Point2 arc[kSamples];
  for (int k = 1; k <= kSamples; ++k) {
    arc[k - 1] = integrateUnicycle(pose, v_mps, omega_radps, config_.lookahead_s * k / kSamples).position();
  }
  for (const std::vector<Point2>* list : hits) {
    for (const Point2& h : *list) {
      const double now = distance(pose.position(), h);
      for (const Point2& q : arc) {
        const double d = distance(q, h);
        if (d < reach_m && d < now) {
          out.push_back(h);
          if (first_only) return out;
          break;
        }
      }
    }
  }
  return out;
}

std::vector<Point2> SafetyGovernor::hitsInTheWay(const Pose2& pose, double v_mps, double omega_radps) const {
  const std::vector<Point2>* const lists[2] = {&hits_, &previous_hits_};
  return inTheWay(lists, pose, v_mps, omega_radps, config_.robot_radius_m + config_.hit_margin_m, false);
}

bool SafetyGovernor::contactInTheWay(const Pose2& pose, double v_mps, double omega_radps) const {
  const std::vector<Point2>* const lists[2] = {&contacts_, &previous_contacts_};
  return !inTheWay(lists, pose, v_mps, omega_radps, config_.robot_radius_m + config_.contact_margin_m, true).empty();
}

SafetyGovernor::ArcCheck SafetyGovernor::checkArc(const Pose2& pose, double v_mps, double omega_radps, const MapView& view,
                                                   bool inside, double clear_now_m) const {
  ArcCheck c;
  const Pose2 ahead = integrateUnicycle(pose, v_mps, omega_radps, config_.lookahead_s);
  const bool away = inside && view.clearanceM(ahead.position()) >= clear_now_m;
  if (!away && !viewAllows(view, ahead.position(), config_.robot_radius_m)) {
    c.fails = ArcCheck::kView;
  } else if (contactInTheWay(pose, v_mps, omega_radps)) {
    c.fails = ArcCheck::kContact;
  } else {
    c.hits = hitsInTheWay(pose, v_mps, omega_radps);
    if (!c.hits.empty()) c.fails = ArcCheck::kHits;
  }
  return c;
}

std::optional<VelocityCommand> SafetyGovernor::deflected(const Pose2& pose, const VelocityCommand& cmd,
                                                         const MapView& view) const {
  if (config_.max_deflection_radps <= 0.0 || config_.lookahead_s <= 0.0 || cmd.v_mps == 0.0) return std::nullopt;
  const double clear_now_m = view.clearanceM(pose.position());
  const bool inside = !viewAllows(view, pose.position(), config_.robot_radius_m);
  // Between the two ways of one change of turn: the arc that ends farther from the kept hits.
  const auto nearest_hit_m = [&](double v, double w) {
    const Point2 end = integrateUnicycle(pose, v, w, config_.lookahead_s).position();
    double best = std::numeric_limits<double>::infinity();
    for (const auto* list : {&hits_, &previous_hits_, &contacts_, &previous_contacts_}) {
      for (const Point2& h : *list) best = std::min(best, distance(end, h));
    }
    return best;
  };
  constexpr int kSteps = 4;
  const double w_max = config_.max_angular_speed_radps;
  for (int k = 1; k <= kSteps; ++k) {
    const double dw = config_.max_deflection_radps * k / kSteps;
    for (const double scale : {1.0, 0.5}) {
      const double v = scale * cmd.v_mps;
      std::optional<VelocityCommand> best;
      double best_m = -1.0;
      for (const double w : {std::clamp(cmd.omega_radps + dw, -w_max, w_max), std::clamp(cmd.omega_radps - dw, -w_max, w_max)}) {
        if (w == cmd.omega_radps || checkArc(pose, v, w, view, inside, clear_now_m).fails != ArcCheck::kClear) continue;
        const double m = nearest_hit_m(v, w);
        if (m > best_m) {
          best_m = m;
          best = VelocityCommand{v, w};
        }
      }
      if (best) return best;
    }
  }
  return std::nullopt;
}

SafetyGovernor::Verdict SafetyGovernor::govern(const Pose2& pose, const VelocityCommand& cmd, const MapView& view) const {
  Verdict out;
  out.command = cmd;
  if (config_.lookahead_s <= 0.0 || cmd.v_mps == 0.0) return out;
  // The same turn slower, then on the spot towards the path (the follower's arc can swing wide
  // when the robot faces away from its path); if even the slowest arc is unsafe, stop and replan.
  std::vector<Point2> in_the_way;
  bool contact = false;
  // A robot already within its radius of blocked view cells (a map update moved a wall band onto
  // it, or it squeezed past something the map does not hold) may still move, no nearer to them.
  const double clear_now_m = view.clearanceM(pose.position());
  const bool inside = !viewAllows(view, pose.position(), config_.robot_radius_m);
  for (const double scale : {1.0, 0.5, 0.25}) {
    ArcCheck c = checkArc(pose, scale * cmd.v_mps, cmd.omega_radps, view, inside, clear_now_m);
    if (c.fails == ArcCheck::kView) continue;
    if (c.fails == ArcCheck::kContact) {
      contact = true;
      continue;
    }
    if (c.fails == ArcCheck::kHits) {
      if (in_the_way.empty()) in_the_way = std::move(c.hits);
      continue;
    }
    out.intervened = scale < 1.0;
    out.for_hit = !in_the_way.empty() || contact;
    out.command = {scale * cmd.v_mps, cmd.omega_radps};
    return out;
  }
  out.intervened = true;
  out.for_hit = contact;
  if (!in_the_way.empty()) {
    // Something the map does not hold is in the way: into the view, and plan round it.
    out.for_hit = true;
    out.hits_to_mark = std::move(in_the_way);
    out.replan = true;
  }
  if (cmd.omega_radps != 0.0) {
    out.command = {0.0, std::copysign(config_.max_angular_speed_radps, cmd.omega_radps)};
    return out;
  }
  out.replan = true;
  out.command = {};
  return out;
}

}  // namespace hilbert_explorer
