#include "hilbert_explorer/sim/pure_pursuit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hilbert_explorer {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Extra arc length searched beyond the lookahead when re-projecting onto the path.
constexpr double kSearchMarginM = 0.5;
// Lowest speed factor of the ramp-down before the goal (so the robot does arrive).
constexpr double kMinSlowFactor = 0.2;

[[noreturn]] void bad(const std::string& field, const std::string& req, double got) {
  std::ostringstream os;
  os << "PurePursuit::Config::" << field << " must be " << req << " (got " << got << ")";
  throw std::invalid_argument(os.str());
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

void PurePursuit::Config::validate() const {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(lookahead_m)) bad("lookahead_m", "finite and > 0", lookahead_m);
  if (!pos(cruise_speed_mps)) bad("cruise_speed_mps", "finite and > 0", cruise_speed_mps);
  if (!pos(max_angular_speed_radps)) bad("max_angular_speed_radps", "finite and > 0", max_angular_speed_radps);
  if (!(rotate_in_place_above_rad > 0.0 && rotate_in_place_above_rad <= kPi)) {
    bad("rotate_in_place_above_rad", "in (0, pi]", rotate_in_place_above_rad);
  }
  if (!pos(goal_tolerance_m)) bad("goal_tolerance_m", "finite and > 0", goal_tolerance_m);
  if (!std::isfinite(slow_down_m) || slow_down_m < 0.0) bad("slow_down_m", "finite and >= 0", slow_down_m);
}

PurePursuit::PurePursuit(std::vector<Point2> waypoints, const Config& config) : path_(std::move(waypoints)), config_(config) {
  config_.validate();
  if (path_.empty()) throw std::invalid_argument("PurePursuit: the path has no waypoints");
  cumulative_.reserve(path_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < path_.size(); ++i) {
    if (!std::isfinite(path_[i].x_m) || !std::isfinite(path_[i].y_m)) {
      throw std::invalid_argument("PurePursuit: waypoint " + std::to_string(i) + " is not finite");
    }
    if (i > 0) s += std::hypot(path_[i].x_m - path_[i - 1].x_m, path_[i].y_m - path_[i - 1].y_m);
    cumulative_.push_back(s);
  }
}

Point2 PurePursuit::pointAt(double s) const {
  if (s <= 0.0 || path_.size() == 1) return path_.front();
  if (s >= cumulative_.back()) return path_.back();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  const std::size_t j = static_cast<std::size_t>(it - cumulative_.begin());  // s in [cum[j-1], cum[j])
  const double len = cumulative_[j] - cumulative_[j - 1];
  const double u = len > 0.0 ? (s - cumulative_[j - 1]) / len : 0.0;
  return {path_[j - 1].x_m + u * (path_[j].x_m - path_[j - 1].x_m), path_[j - 1].y_m + u * (path_[j].y_m - path_[j - 1].y_m)};
}

VelocityCommand PurePursuit::command(const Pose2& pose) {
  if (done_) return {};
  const double total = pathLengthM();
  // Re-project onto the path, forward from the last projection, within a window.
  if (path_.size() > 1) {
    double best_d2 = std::numeric_limits<double>::infinity();
    double best_s = progress_m_;
    std::size_t best_j = segment_;
    for (std::size_t j = segment_; j + 1 < path_.size(); ++j) {
      if (cumulative_[j] > progress_m_ + config_.lookahead_m + kSearchMarginM) break;
      const Point2& a = path_[j];
      const Point2& b = path_[j + 1];
      const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
      const double len2 = ex * ex + ey * ey;
      double u = len2 > 0.0 ? ((pose.x_m - a.x_m) * ex + (pose.y_m - a.y_m) * ey) / len2 : 0.0;
      u = std::clamp(u, 0.0, 1.0);
      const double px = a.x_m + u * ex - pose.x_m, py = a.y_m + u * ey - pose.y_m;
      const double d2 = px * px + py * py;
      const double s = cumulative_[j] + u * (cumulative_[j + 1] - cumulative_[j]);
      if (d2 < best_d2 && s >= progress_m_) {
        best_d2 = d2;
        best_s = s;
        best_j = j;
      }
    }
    progress_m_ = std::max(progress_m_, best_s);
    segment_ = best_j;
  }
  const Point2& goal = path_.back();
  const double to_goal = std::hypot(goal.x_m - pose.x_m, goal.y_m - pose.y_m);
  if (total - progress_m_ <= config_.lookahead_m && to_goal <= config_.goal_tolerance_m) {
    done_ = true;
    return {};
  }
  const Point2 target = pointAt(std::min(progress_m_ + config_.lookahead_m, total));
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  const double dx = target.x_m - pose.x_m, dy = target.y_m - pose.y_m;
  const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
  const double d = std::hypot(lx, ly);
  VelocityCommand cmd;
  if (d < 1e-9) {
    cmd.v_mps = config_.cruise_speed_mps * kMinSlowFactor;
    return cmd;
  }
  const double alpha = std::atan2(ly, lx);
  if (std::abs(alpha) > config_.rotate_in_place_above_rad) {
    cmd.omega_radps = std::copysign(config_.max_angular_speed_radps, alpha);
    return cmd;
  }
  const double kappa = 2.0 * std::sin(alpha) / d;
  double v = config_.cruise_speed_mps * std::cos(alpha);
  if (config_.slow_down_m > 0.0) {
    const double remaining = std::max(total - progress_m_, to_goal);
    v *= std::clamp(remaining / config_.slow_down_m, kMinSlowFactor, 1.0);
  }
  if (std::abs(v * kappa) > config_.max_angular_speed_radps) v = config_.max_angular_speed_radps / std::abs(kappa);
  cmd.v_mps = v;
  cmd.omega_radps = v * kappa;
  return cmd;
}

std::vector<Point2> readWaypointsCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open '" + path + "'");
  std::vector<Point2> out;
  std::string line;
  std::size_t lineno = 0;
  bool first_content = true;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::string lower = t;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (first_content && lower.rfind("x", 0) == 0 && lower.find(",y") != std::string::npos) {
      first_content = false;
      continue;  // header
    }
    first_content = false;
    std::stringstream ss(t);
    std::string fx, fy;
    if (!std::getline(ss, fx, ',') || !std::getline(ss, fy, ',')) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected 'x,y' (got '" + t + "')");
    }
    try {
      std::size_t nx = 0, ny = 0;
      const std::string sx = trim(fx), sy = trim(fy);
      const double x = std::stod(sx, &nx), y = std::stod(sy, &ny);
      if (nx != sx.size() || ny != sy.size() || !std::isfinite(x) || !std::isfinite(y)) throw std::invalid_argument("");
      out.push_back({x, y});
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected two numbers 'x,y' (got '" + t + "')");
    }
  }
  if (out.empty()) throw std::runtime_error(path + ": no waypoints");
  return out;
}

}  // namespace hilbert_explorer
