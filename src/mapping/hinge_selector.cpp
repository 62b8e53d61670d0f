#include "hilbert_explorer/mapping/hinge_selector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// HingeSet limits: lattice rows one region may span (10,000 km at 1 mm) and |lattice index|.
constexpr double kMaxRows = 1e7;
constexpr double kMaxIndex = 1073741824.0;  // 2^30
// Added to every margin so that a hinge or cell centre exactly on the nominal boundary (distance
// exactly r_c, where the kernel equals its cutoff and still counts) is inside despite round-off.
constexpr double kRegionSlackM = 1e-9;
// Below this turn a hull vertex is treated as straight (no arc): its tangent point is emitted.
constexpr double kStraightTurnRad = 1e-12;
// Sensing radii at least this large keep every point (the default, 1e300, means "unlimited").
constexpr double kUnlimitedRadiusM = 1e299;
// A hull whose area is below this fraction of its squared extent is treated as a segment.
constexpr double kCollinearRelArea = 1e-12;

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x_m - o.x_m) * (b.y_m - o.y_m) - (a.y_m - o.y_m) * (b.x_m - o.x_m);
}

double signedArea(const std::vector<Point2>& v) {
  double a = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Point2& p = v[k];
    const Point2& q = v[(k + 1) % v.size()];
    a += p.x_m * q.y_m - q.x_m * p.y_m;
  }
  return 0.5 * a;
}

double segmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m;
  const double len2 = ex * ex + ey * ey;
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp(((p.x_m - a.x_m) * ex + (p.y_m - a.y_m) * ey) / len2, 0.0, 1.0);
  return std::hypot(p.x_m - a.x_m - t * ex, p.y_m - a.y_m - t * ey);
}

// Distance from p to the convex CCW polygon `v` (0 inside), exact in double up to round-off.
double distanceToConvex(const Point2& p, const std::vector<Point2>& v) {
  if (v.size() == 1) return distance(p, v[0]);
  if (v.size() == 2) return segmentDistance(p, v[0], v[1]);
  bool inside = true;
  for (std::size_t k = 0; k < v.size() && inside; ++k) inside = cross(v[k], v[(k + 1) % v.size()], p) >= 0.0;
  if (inside) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < v.size(); ++k) d = std::min(d, segmentDistance(p, v[k], v[(k + 1) % v.size()]));
  return d;
}

// The edges of a convex CCW polygon (3 or more vertices) for distanceToHull: start and direction.
struct Edge {
  double ax, ay, ex, ey;
};
std::vector<Edge> edgesOf(const std::vector<Point2>& v) {
  std::vector<Edge> edges;
  if (v.size() < 3) return edges;
  edges.reserve(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Point2& a = v[k];
    const Point2& b = v[(k + 1) % v.size()];
    edges.push_back({a.x_m, a.y_m, b.x_m - a.x_m, b.y_m - a.y_m});
  }
  return edges;
}

// distanceToConvex(p, v) with v's edges precomputed: the same arithmetic (the same cross products),
// without the per-edge index arithmetic; most points are inside, and then every edge is tested.
double distanceToHull(const Point2& p, const std::vector<Edge>& edges, const std::vector<Point2>& v) {
  if (v.size() < 3) return distanceToConvex(p, v);
  bool inside = true;
  for (const Edge& e : edges) inside = inside && e.ex * (p.y_m - e.ay) - e.ey * (p.x_m - e.ax) >= 0.0;
  return inside ? 0.0 : distanceToConvex(p, v);
}

// Points deeper than this inside the octagon of extreme points (hullCandidates) are left out of the
// hull: far more than the float round-off of OpenCV's hull (about 1e-5 m at 40 m from the sensor).
constexpr double kOctagonInsetM = 1e-3;

// The points that can be hull vertices or lie near the hull's boundary, in their order: those not
// deeper than kOctagonInsetM inside the convex polygon of the extreme points in 8 directions
// (x, x + y, y, y - x, and their opposites; Akl-Toussaint). That polygon's corners are points of
// the set, so it lies inside the hull: the hull of the candidates is the hull of all points, and a
// point left out is inside it by at least the inset, so it adds nothing to the round-off excess
// either. Most of a scan's free points are left out. O(N).
std::vector<Point2> hullCandidates(const std::vector<Point2>& pts) {
  if (pts.size() < 16) return pts;
  // Extreme points in CCW order of their directions: +x, +x+y, +y, -x+y, -x, -x-y, -y, +x-y.
  std::array<std::size_t, 8> ext{};
  std::array<double, 8> best;
  best.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t n = 0; n < pts.size(); ++n) {
    const double x = pts[n].x_m, y = pts[n].y_m;
    const std::array<double, 8> v{x, x + y, y, y - x, -x, -x - y, -y, x - y};
    for (std::size_t d = 0; d < 8; ++d) {
      if (v[d] > best[d]) {
        best[d] = v[d];
        ext[d] = n;
      }
    }
  }
  std::vector<Point2> oct;
  for (const std::size_t n : ext) {
    if (oct.empty() || pts[n].x_m != oct.back().x_m || pts[n].y_m != oct.back().y_m) oct.push_back(pts[n]);
  }
  while (oct.size() > 1 && oct.front().x_m == oct.back().x_m && oct.front().y_m == oct.back().y_m) oct.pop_back();
  if (oct.size() < 3 || !(signedArea(oct) > 0.0)) return pts;
  for (std::size_t k = 0; k < oct.size(); ++k) {  // convex, counter-clockwise (ties cannot break it; checked)
    if (cross(oct[k], oct[(k + 1) % oct.size()], oct[(k + 2) % oct.size()]) < 0.0) return pts;
  }
  // Inward-facing half-planes of the octagon's edges, shifted inwards by the inset.
  struct HalfPlane {
    double nx, ny, c;  // inside by more than the inset: nx * x + ny * y > c
  };
  std::vector<HalfPlane> planes;
  for (std::size_t k = 0; k < oct.size(); ++k) {
    const Point2& a = oct[k];
    const Point2& b = oct[(k + 1) % oct.size()];
    const double ex = b.x_m - a.x_m, ey = b.y_m - a.y_m, len = std::hypot(ex, ey);
    if (!(len > 0.0)) continue;
    const double nx = -ey / len, ny = ex / len;  // the interior is on the left of a CCW edge
    planes.push_back({nx, ny, nx * a.x_m + ny * a.y_m + kOctagonInsetM});
  }
  std::vector<Point2> out;
  out.reserve(pts.size() / 2);
  for (const Point2& p : pts) {
    bool deep = true;
    for (const HalfPlane& h : planes) deep = deep && h.nx * p.x_m + h.ny * p.y_m > h.c;
    if (!deep) out.push_back(p);
  }
  return out;
}

// Outward normal angle of the CCW edge a -> b (the interior is on its left).
double normalAngle(const Point2& a, const Point2& b) { return std::atan2(-(b.x_m - a.x_m), b.y_m - a.y_m); }

// Convex hull of `pts` (non-empty) as CCW double vertices: OpenCV in float relative to `origin`,
// vertices taken back from the double points by index, degenerate hulls reduced to 1 or 2 points.
std::vector<Point2> convexHullCcw(const std::vector<Point2>& pts, const Point2& origin) {
  std::vector<Point2> hull;
  if (pts.size() == 1) return {pts[0]};
  std::vector<cv::Point2f> f;
  f.reserve(pts.size());
  for (const Point2& p : pts) {
    f.emplace_back(static_cast<float>(p.x_m - origin.x_m), static_cast<float>(p.y_m - origin.y_m));
  }
  std::vector<int> idx;
  cv::convexHull(f, idx, /*clockwise=*/false, /*returnPoints=*/false);
  for (int i : idx) {
    const Point2& p = pts[static_cast<std::size_t>(i)];
    if (hull.empty() || p.x_m != hull.back().x_m || p.y_m != hull.back().y_m) hull.push_back(p);
  }
  while (hull.size() > 1 && hull.front().x_m == hull.back().x_m && hull.front().y_m == hull.back().y_m) {
    hull.pop_back();
  }
  if (hull.empty()) hull.push_back(pts[0]);
  if (hull.size() >= 3) {
    const double a = signedArea(hull);
    double ext2 = 0.0;
    for (const Point2& p : hull) {
      ext2 = std::max(ext2, (p.x_m - hull[0].x_m) * (p.x_m - hull[0].x_m) + (p.y_m - hull[0].y_m) * (p.y_m - hull[0].y_m));
    }
    if (std::abs(a) <= kCollinearRelArea * ext2) {
      // Collinear (up to round-off): keep the two vertices farthest apart.
      std::size_t bi = 0, bj = 1;
      double best = -1.0;
      for (std::size_t i = 0; i < hull.size(); ++i) {
        for (std::size_t j = i + 1; j < hull.size(); ++j) {
          const double d = distance(hull[i], hull[j]);
          if (d > best) {
            best = d;
            bi = i;
            bj = j;
          }
        }
      }
      hull = {hull[bi], hull[bj]};
    } else {
      if (a < 0.0) std::reverse(hull.begin(), hull.end());
      // OpenCV (in float) keeps points on the hull's edges, and round-off can make such a vertex
      // turn the wrong way by a hair: keep only strictly convex vertices (judged in double).
      bool changed = true;
      while (changed && hull.size() >= 3) {
        changed = false;
        for (std::size_t k = 0; k < hull.size() && hull.size() >= 3; ++k) {
          const Point2& prev = hull[(k + hull.size() - 1) % hull.size()];
          const Point2& next = hull[(k + 1) % hull.size()];
          const double l1 = distance(hull[k], prev);
          const double l2 = distance(next, hull[k]);
          if (cross(prev, hull[k], next) <= kStraightTurnRad * l1 * l2) {
            hull.erase(hull.begin() + static_cast<std::ptrdiff_t>(k));
            changed = true;
            --k;
          }
        }
      }
    }
  }
  return hull;
}

}  // namespace

std::string toString(HingeSelectionMode mode) {
  switch (mode) {
    case HingeSelectionMode::kHull: return "hull";
    case HingeSelectionMode::kBox: return "box";
    case HingeSelectionMode::kAll: return "all";
  }
  return "?";
}

HingeSelectionMode parseHingeSelectionMode(const std::string& name) {
  if (name == "hull") return HingeSelectionMode::kHull;
  if (name == "box") return HingeSelectionMode::kBox;
  if (name == "all") return HingeSelectionMode::kAll;
  throw std::invalid_argument("hinge selection mode must be 'hull', 'box' or 'all' (got '" + name + "')");
}

// ---- ConvexRegion ----------------------------------------------------------------------------------

ConvexRegion::ConvexRegion(std::vector<Point2> ccw_vertices) : vertices_(std::move(ccw_vertices)) {
  for (const Point2& p : vertices_) {
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
      throw std::invalid_argument("ConvexRegion: a vertex has a non-finite coordinate");
    }
  }
  computeBounds();
}

void ConvexRegion::computeBounds() {
  if (vertices_.empty()) return;
  min_x_ = max_x_ = vertices_[0].x_m;
  min_y_ = max_y_ = vertices_[0].y_m;
  for (const Point2& p : vertices_) {
    min_x_ = std::min(min_x_, p.x_m);
    max_x_ = std::max(max_x_, p.x_m);
    min_y_ = std::min(min_y_, p.y_m);
    max_y_ = std::max(max_y_, p.y_m);
  }
}

ConvexRegion ConvexRegion::enlargedHull(const std::vector<Point2>& hull, double margin_m, double max_arc_step_rad) {
  requireNonNegative("ConvexRegion::enlargedHull margin_m", margin_m);
  requireField(max_arc_step_rad > 0.0 && max_arc_step_rad <= 0.5 * kPi, "ConvexRegion::enlargedHull max_arc_step_rad",
               "in (0, pi/2]", max_arc_step_rad);
  if (hull.empty()) return ConvexRegion();
  if (margin_m == 0.0) return ConvexRegion(hull);
  std::vector<Point2> out;
  const std::size_t V = hull.size();
  auto emitArc = [&](const Point2& c, double a1, double theta) {
    if (theta <= kStraightTurnRad) {
      out.push_back({c.x_m + margin_m * std::cos(a1), c.y_m + margin_m * std::sin(a1)});
      return;
    }
    const int pieces = std::max(1, static_cast<int>(std::ceil(theta / max_arc_step_rad - 1e-9)));
    const double step = theta / pieces;
    const double r = margin_m / std::cos(0.5 * step);  // where consecutive tangent lines meet
    for (int i = 0; i < pieces; ++i) {
      const double a = a1 + (i + 0.5) * step;
      out.push_back({c.x_m + r * std::cos(a), c.y_m + r * std::sin(a)});
    }
  };
  if (V == 1) {
    emitArc(hull[0], 0.0, kTwoPi);
  } else {
    for (std::size_t k = 0; k < V; ++k) {
      const Point2& prev = hull[(k + V - 1) % V];
      const Point2& cur = hull[k];
      const Point2& next = hull[(k + 1) % V];
      const double a1 = normalAngle(prev, cur);
      double theta = normalAngle(cur, next) - a1;
      while (theta < 0.0) theta += kTwoPi;
      while (theta >= kTwoPi) theta -= kTwoPi;
      // A convex vertex turns by (0, pi] (pi at the ends of a segment); a turn just below 2 pi is
      // a straight vertex seen through round-off, not a reflex one.
      if (theta > kPi + 1e-9) theta = 0.0;
      emitArc(cur, a1, theta);
    }
  }
  return ConvexRegion(std::move(out));
}

ConvexRegion ConvexRegion::box(double min_x, double min_y, double max_x, double max_y, double margin_m) {
  requireNonNegative("ConvexRegion::box margin_m", margin_m);
  requireField(min_x <= max_x && min_y <= max_y, "ConvexRegion::box bounds", "min <= max", max_x - min_x);
  const double x0 = min_x - margin_m, x1 = max_x + margin_m, y0 = min_y - margin_m, y1 = max_y + margin_m;
  if (x0 == x1 && y0 == y1) return ConvexRegion({{x0, y0}});
  if (x0 == x1 || y0 == y1) return ConvexRegion({{x0, y0}, {x1, y1}});
  return ConvexRegion({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

double ConvexRegion::area() const { return vertices_.size() < 3 ? 0.0 : std::abs(signedArea(vertices_)); }

bool ConvexRegion::rowInterval(double y, double* x_min, double* x_max) const {
  if (vertices_.empty() || !(y >= min_y_ && y <= max_y_)) return false;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const std::size_t V = vertices_.size();
  if (V == 1) {
    lo = hi = vertices_[0].x_m;
  }
  for (std::size_t k = 0; V > 1 && k < V; ++k) {
    const Point2& a = vertices_[k];
    const Point2& b = vertices_[(k + 1) % V];
    if ((a.y_m <= y && y <= b.y_m) || (b.y_m <= y && y <= a.y_m)) {
      if (a.y_m == b.y_m) {
        lo = std::min({lo, a.x_m, b.x_m});
        hi = std::max({hi, a.x_m, b.x_m});
      } else {
        const double x = a.x_m + (y - a.y_m) * (b.x_m - a.x_m) / (b.y_m - a.y_m);
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
  }
  if (!(lo <= hi)) return false;
  *x_min = std::max(lo, min_x_);
  *x_max = std::min(hi, max_x_);
  return true;
}

bool ConvexRegion::contains(double x, double y) const {
  double lo, hi;
  return rowInterval(y, &lo, &hi) && x >= lo && x <= hi;
}

// ---- HingeSet ---------------------------------------------------------------------------------------

HingeSet::HingeSet(const ConvexRegion& region, double s) {
  requirePositive("HingeSet hinge_spacing_m", s);
  if (region.empty()) return;
  const double dj0 = std::ceil(region.minY() / s), dj1 = std::floor(region.maxY() / s);
  if (dj1 < dj0) return;
  // One entry per lattice row: refuse regions no scan can make (a sensor's range is far below
  // this), and indices beyond int32 (checked in double, before any cast).
  if (dj1 - dj0 > kMaxRows || !(std::abs(dj0) < kMaxIndex) || !(std::abs(dj1) < kMaxIndex) ||
      !(std::abs(region.minX() / s) < kMaxIndex) || !(std::abs(region.maxX() / s) < kMaxIndex)) {
    throw std::invalid_argument("HingeSet: region [" + std::to_string(region.minX()) + ", " +
                                std::to_string(region.maxX()) + "] x [" + std::to_string(region.minY()) + ", " +
                                std::to_string(region.maxY()) + "] m is too large for the hinge lattice");
  }
  const auto j0 = static_cast<std::int32_t>(dj0), j1 = static_cast<std::int32_t>(dj1);
  j_min_ = j0;
  rows_.reserve(static_cast<std::size_t>(j1 - j0 + 1));
  for (std::int32_t j = j0; j <= j1; ++j) {
    double lo, hi;
    std::pair<std::int32_t, std::int32_t> row{1, 0};
    if (region.rowInterval(j * s, &lo, &hi)) {
      row = {static_cast<std::int32_t>(std::ceil(lo / s)), static_cast<std::int32_t>(std::floor(hi / s))};
      if (row.second >= row.first) size_ += static_cast<std::size_t>(row.second - row.first + 1);
    }
    rows_.push_back(row);
  }
}

void HingeSet::forEach(const std::function<void(const HingeIndex&)>& f) const {
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    for (std::int32_t i = rows_[r].first; i <= rows_[r].second; ++i) f(HingeIndex{i, j_min_ + static_cast<std::int32_t>(r)});
  }
}

// ---- HingeSelector ----------------------------------------------------------------------------------

void HingeSelector::Config::validate() const {
  if (hull_margin_m) requireNonNegative("HingeSelector::Config::hull_margin_m", *hull_margin_m);
  requireField(sensing_radius_m > 0.0 && !std::isnan(sensing_radius_m), "HingeSelector::Config::sensing_radius_m",
               "> 0", sensing_radius_m);
  requireField(max_arc_step_rad > 0.0 && max_arc_step_rad <= 0.5 * kPi, "HingeSelector::Config::max_arc_step_rad",
               "in (0, pi/2]", max_arc_step_rad);
}

HingeSelector::HingeSelector(const Config& config, const SparseBhm::Config& bhm) : config_(config) {
  config_.validate();
  bhm.validate();
  hinge_spacing_m_ = bhm.hinge_spacing_m;
  kernel_radius_m_ = bhm.cutoffRadius();
  margin_m_ = config_.hull_margin_m ? *config_.hull_margin_m : kernel_radius_m_;
  max_abs_coordinate_m_ = SparseBhm(bhm).maxAbsCoordinateM();
}

HingeSelection HingeSelector::select(const std::vector<LabelledPoint>& points, const Point2& origin) const {
  if (!std::isfinite(origin.x_m) || !std::isfinite(origin.y_m)) {
    throw std::invalid_argument("HingeSelector::select: the sensor origin has a non-finite coordinate");
  }
  HingeSelection sel;
  sel.mode = config_.mode;
  std::vector<Point2> pts;
  pts.reserve(points.size());
  const bool unlimited = config_.sensing_radius_m >= kUnlimitedRadiusM;  // skip a hypot per point
  for (std::size_t n = 0; n < points.size(); ++n) {
    const LabelledPoint& p = points[n];
    if (!std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
      throw std::invalid_argument("HingeSelector::select: training point " + std::to_string(n) +
                                  " has a non-finite coordinate");
    }
    if (std::abs(p.x_m) > max_abs_coordinate_m_ || std::abs(p.y_m) > max_abs_coordinate_m_) {
      throw std::invalid_argument("HingeSelector::select: training point " + std::to_string(n) +
                                  " is beyond the hinge lattice's reach of +-" + std::to_string(max_abs_coordinate_m_) +
                                  " m");
    }
    if (unlimited || distance({p.x_m, p.y_m}, origin) <= config_.sensing_radius_m) {
      pts.push_back({p.x_m, p.y_m});
    } else {
      ++sel.excluded_points;
    }
  }
  sel.hull_points = pts.size();
  if (pts.empty()) return sel;

  // The changed hinges lie within min(m, r_c) of the hull when every point built it (their
  // kernels reach at most r_c), else within m; cells they influence lie r_c further out.
  const double reach = sel.excluded_points == 0 ? std::min(margin_m_, kernel_radius_m_) : margin_m_;
  if (config_.mode == HingeSelectionMode::kBox) {
    double x0 = pts[0].x_m, x1 = x0, y0 = pts[0].y_m, y1 = y0;
    for (const Point2& p : pts) {
      x0 = std::min(x0, p.x_m);
      x1 = std::max(x1, p.x_m);
      y0 = std::min(y0, p.y_m);
      y1 = std::max(y1, p.y_m);
    }
    sel.margin_m = margin_m_ + kRegionSlackM;
    sel.selection_region = ConvexRegion::box(x0, y0, x1, y1, sel.margin_m);
    sel.reprediction_region = ConvexRegion::box(x0, y0, x1, y1, reach + kernel_radius_m_ + kRegionSlackM);
  } else {
    const std::vector<Point2> candidates = hullCandidates(pts);
    const std::vector<Point2> hull = convexHullCcw(candidates, origin);
    const std::vector<Edge> hull_edges = edgesOf(hull);
    double excess = 0.0;  // float round-off of OpenCV's hull, measured in double
    for (const Point2& p : candidates) excess = std::max(excess, distanceToHull(p, hull_edges, hull));
    sel.margin_m = margin_m_ + excess + kRegionSlackM;
    sel.selection_region = ConvexRegion::enlargedHull(hull, sel.margin_m, config_.max_arc_step_rad);
    sel.reprediction_region = ConvexRegion::enlargedHull(hull, reach + excess + kernel_radius_m_ + kRegionSlackM,
                                                         config_.max_arc_step_rad);
  }
  if (config_.mode != HingeSelectionMode::kAll) sel.hinges = HingeSet(sel.selection_region, hinge_spacing_m_);
  return sel;
}

}  // namespace hilbert_explorer
