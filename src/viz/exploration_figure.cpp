#include "hilbert_explorer/viz/exploration_figure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace hilbert_explorer {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
const cv::Scalar kDriven(200, 80, 0);     // BGR: blue
const cv::Scalar kFrontier(200, 0, 200);  // magenta
const cv::Scalar kPlan(0, 160, 0);        // green
const cv::Scalar kRobot(0, 0, 220);       // red
const cv::Scalar kParetoColour(0, 140, 255);  // orange
const cv::Scalar kBest(0, 0, 230);

// A panel: a window of the map frame drawn at `scale` pixels per cell, +y up.
struct Panel {
  GridGeometry g;
  double scale = 1.0;
  cv::Mat img;
  cv::Point px(const Point2& p) const {
    const double u = (p.x_m - g.origin_x_m) / g.resolution_m * scale;
    const double v = (g.origin_y_m + g.heightM() - p.y_m) / g.resolution_m * scale;
    return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
  }
  int len(double metres) const { return std::max(1, static_cast<int>(std::lround(metres / g.resolution_m * scale))); }
  void polyline(const std::vector<Point2>& pts, const cv::Scalar& c, int thickness) {
    for (std::size_t i = 1; i < pts.size(); ++i) cv::line(img, px(pts[i - 1]), px(pts[i]), c, thickness, cv::LINE_AA);
  }
};

// Grey occupancy (p = 0 white, 1 black) as BGR, flipped to +y up.
cv::Mat occupancyBgr(const cv::Mat& p) {
  cv::Mat grey, flipped, bgr;
  p.convertTo(grey, CV_8U, -255.0, 255.0);
  cv::flip(grey, flipped, 0);
  cv::cvtColor(flipped, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

cv::Mat viridisBgr(const cv::Mat& v, double vmax) {
  cv::Mat scaled, flipped, bgr;
  v.convertTo(scaled, CV_8U, 255.0 / vmax, 0.0);
  cv::flip(scaled, flipped, 0);
  cv::applyColorMap(flipped, bgr, cv::COLORMAP_VIRIDIS);
  return bgr;
}

Panel makePanel(const GridGeometry& g, const cv::Mat& base_bgr, int panel_px) {
  Panel p;
  p.g = g;
  p.scale = static_cast<double>(panel_px) / std::max(g.size_x, g.size_y);
  cv::resize(base_bgr, p.img, cv::Size(std::max(1, static_cast<int>(std::lround(g.size_x * p.scale))),
                                       std::max(1, static_cast<int>(std::lround(g.size_y * p.scale)))),
             0, 0, p.scale >= 1.0 ? cv::INTER_NEAREST : cv::INTER_AREA);
  return p;
}

void drawRobot(Panel& p, const ExplorationScene& s) {
  const cv::Point c = p.px(s.robot.position());
  const int r = p.len(s.robot_radius_m) + 1;
  cv::circle(p.img, c, r, kRobot, 2, cv::LINE_AA);
  const Point2 nose{s.robot.x_m + 2.0 * s.robot_radius_m * std::cos(s.robot.theta_rad),
                    s.robot.y_m + 2.0 * s.robot_radius_m * std::sin(s.robot.theta_rad)};
  cv::line(p.img, c, p.px(nose), kRobot, 2, cv::LINE_AA);
}

void drawFrontiers(Panel& p, const ExplorationScene& s) {
  if (!s.frontiers || !s.view) return;
  const GridGeometry& vg = s.view->geometry();
  const int r = std::max(1, static_cast<int>(std::lround(0.5 * p.scale * vg.resolution_m / p.g.resolution_m)));
  for (const Frontier& f : s.frontiers->frontiers) {
    for (const std::int32_t c : f.cells) cv::circle(p.img, p.px(vg.cellCentre(c % vg.size_x, c / vg.size_x)), r, kFrontier, cv::FILLED);
  }
}

void drawTree(Panel& p, const SearchTreeSnapshot& tree) {
  std::uint64_t max_visits = 1;
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) max_visits = std::max(max_visits, tree.nodes[i].visits);
  for (std::size_t i = 1; i < tree.nodes.size(); ++i) {
    const auto& n = tree.nodes[i];
    if (n.parent < 0) continue;
    std::vector<Point2> arc{tree.nodes[static_cast<std::size_t>(n.parent)].pose.position()};
    arc.insert(arc.end(), n.arc.begin(), n.arc.end());
    const double w = std::sqrt(static_cast<double>(n.visits) / static_cast<double>(max_visits));
    const cv::Scalar c(255 - 120 * w, 200 - 150 * w, 160 - 140 * w);  // pale blue to dark blue
    p.polyline(arc, c, 1);
  }
  for (const std::int32_t i : tree.pareto_set) {
    if (i <= 0 || static_cast<std::size_t>(i) >= tree.nodes.size()) continue;
    const auto& n = tree.nodes[static_cast<std::size_t>(i)];
    std::vector<Point2> arc{tree.nodes[0].pose.position()};
    arc.insert(arc.end(), n.arc.begin(), n.arc.end());
    p.polyline(arc, kParetoColour, 3);
  }
  for (std::size_t k = 0; k < tree.best_trajectory.size(); ++k) {
    const std::int32_t i = tree.best_trajectory[k];
    if (i <= 0 || static_cast<std::size_t>(i) >= tree.nodes.size()) continue;
    const auto& n = tree.nodes[static_cast<std::size_t>(i)];
    std::vector<Point2> arc{tree.nodes[static_cast<std::size_t>(n.parent)].pose.position()};
    arc.insert(arc.end(), n.arc.begin(), n.arc.end());
    p.polyline(arc, k == 0 ? kPlan : kBest, k == 0 ? 4 : 2);
  }
}

void title(cv::Mat& img, const std::string& text) {
  cv::Mat bar(24, img.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(bar, text, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::vconcat(bar, img, img);
}

void requireScene(const ExplorationScene& s) {
  if (s.map == nullptr) throw std::invalid_argument("renderExplorationFigure: no map");
  if (s.window.size_x <= 0 || s.window.size_y <= 0) throw std::invalid_argument("renderExplorationFigure: empty window");
}

cv::Mat treePanel(const ExplorationScene& s, const FusedMapWindow& w, int panel_px) {
  cv::Mat base = occupancyBgr(w.p_occupied);
  base = 0.45 * base + 0.55 * cv::Mat(base.size(), base.type(), cv::Scalar(255, 255, 255));  // faded
  Panel p = makePanel(s.window, base, panel_px);
  p.polyline(s.driven, kDriven, 1);
  std::string label = "search tree";
  if (s.plan && s.plan->tree) drawTree(p, *s.plan->tree);
  if (s.plan && s.plan->mode != PlanMode::kLocal) {
    p.polyline(s.plan->path, kPlan, 2);
    if (s.plan->goal) cv::drawMarker(p.img, p.px(*s.plan->goal), kFrontier, cv::MARKER_STAR, 14, 2);
    label = "search tree (no gain: " + std::string(toString(s.plan->mode)) + " move)";
  }
  drawRobot(p, s);
  title(p.img, label);
  return p.img;
}


cv::Mat occupancyPanel(const ExplorationScene& s, const FusedMapWindow& w, int panel_px) {
  Panel occ = makePanel(s.window, occupancyBgr(w.p_occupied), panel_px);
  drawFrontiers(occ, s);
  occ.polyline(s.driven, kDriven, 2);
  if (s.plan) occ.polyline(s.plan->path, kPlan, 2);
  drawRobot(occ, s);
  title(occ.img, "BHM occupancy, path driven, frontiers");
  return occ.img;
}

void titled(cv::Mat& all, const std::string& text) {
  if (text.empty()) return;
  cv::Mat bar(30, all.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(bar, text, {8, 21}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::vconcat(bar, all, all);
}

}  // namespace

cv::Mat renderSearchTree(const ExplorationScene& s, int panel_px) {
  requireScene(s);
  return treePanel(s, s.map->window(s.window), panel_px);
}

cv::Mat renderExplorationFrame(const ExplorationScene& s, int panel_px) {
  requireScene(s);
  const FusedMapWindow w = s.map->window(s.window);
  cv::Mat all;
  cv::hconcat(occupancyPanel(s, w, panel_px), treePanel(s, w, panel_px), all);
  titled(all, s.title);
  return all;
}

cv::Mat renderExplorationFigure(const ExplorationScene& s, int panel_px) {
  requireScene(s);
  const FusedMapWindow w = s.map->window(s.window);
  const cv::Mat occ = occupancyPanel(s, w, panel_px);

  Panel ent = makePanel(s.window, viridisBgr(w.entropy, kLn2), panel_px);
  drawRobot(ent, s);
  title(ent.img, "entropy H(p), 0 .. ln 2 nats");

  const cv::Mat fd = s.frontier_memory.empty() ? w.frontier_dynamics : s.frontier_memory;
  double fd_max = 0.0;
  cv::minMaxLoc(fd, nullptr, &fd_max);
  Panel dyn = makePanel(s.window, viridisBgr(fd, std::max(fd_max, 1e-3)), panel_px);
  drawRobot(dyn, s);
  char buf[96];
  std::snprintf(buf, sizeof buf, "frontier dynamics |P_t - P_t-1|, 0 .. %.2f", std::max(fd_max, 1e-3));
  title(dyn.img, buf);

  const cv::Mat tree = treePanel(s, w, panel_px);
  cv::Mat top, bottom, all;
  cv::hconcat(occ, ent.img, top);
  cv::hconcat(dyn.img, tree, bottom);
  cv::vconcat(top, bottom, all);
  titled(all, s.title);
  return all;
}

}  // namespace hilbert_explorer
