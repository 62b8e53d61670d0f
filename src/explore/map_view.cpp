#include "hilbert_explorer/explore/map_view.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/explore/beam_coverage.h"
#include "hilbert_explorer/explore/driven_space.h"
#include "hilbert_explorer/geometry/grid_traversal.h"

namespace hilbert_explorer {

void MapViewConfig::validate() const {
  requireField(occupied_min_p > 0.5 && occupied_min_p < 1.0, "MapViewConfig::occupied_min_p", "in (0.5, 1)",
               occupied_min_p);
  requireField(free_max_p > 0.0 && free_max_p < 0.5, "MapViewConfig::free_max_p", "in (0, 0.5)", free_max_p);
  requireNonNegative("MapViewConfig::wall_band_m", wall_band_m);
  requirePositive("MapViewConfig::robot_radius_m", robot_radius_m);
  requireNonNegative("MapViewConfig::clearance_margin_m", clearance_margin_m);
  requireField(passage_margin_m >= 0.0 && passage_margin_m <= clearance_margin_m, "MapViewConfig::passage_margin_m",
               "in [0, clearance_margin_m]", passage_margin_m);
}

// ---- FrontierDynamicsMemory -------------------------------------------------------------------------

FrontierDynamicsMemory::FrontierDynamicsMemory(const FusedMap::Config& map_config, double decay_per_scan)
    : resolution_m_(map_config.resolution_m), decay_(decay_per_scan), blocks_(map_config.block_size_cells) {
  map_config.validate();
  requireField(decay_per_scan >= 0.0 && decay_per_scan <= 1.0, "FrontierDynamicsMemory decay_per_scan", "in [0, 1]",
               decay_per_scan);
}

void FrontierDynamicsMemory::update(const FusedMap& map, const ConvexRegion& region) {
  ++scan_;
  if (region.empty()) return;
  const GridGeometry g = map.cellWindow(region.minX(), region.minY(), region.maxX(), region.maxY());
  const cv::Mat fd = map.window(g).frontier_dynamics;
  const std::int32_t cx0 = static_cast<std::int32_t>(std::lround(g.origin_x_m / resolution_m_));
  const std::int32_t cy0 = static_cast<std::int32_t>(std::lround(g.origin_y_m / resolution_m_));
  const std::int32_t B = blocks_.blockSize();
  const auto area = static_cast<std::size_t>(blocks_.blockArea());
  for (int r = 0; r < g.size_y; ++r) {
    const float* row = fd.ptr<float>(r);
    for (int c = 0; c < g.size_x; ++c) {
      if (row[c] <= 0.0f) continue;  // nothing to raise; the lazy decay handles the rest
      const std::int32_t cx = cx0 + c, cy = cy0 + r;
      bool added = false;
      const std::int32_t b = blocks_.findOrAdd(floorDiv(cx, B), floorDiv(cy, B), &added);
      if (added) {
        value_.resize(value_.size() + area, 0.0f);
        stamp_.resize(stamp_.size() + area, scan_);
      }
      const auto slot = static_cast<std::size_t>(blocks_.slot(b, cx, cy));
      const double old = value_[slot] * std::pow(decay_, static_cast<double>(scan_ - stamp_[slot]));
      value_[slot] = static_cast<float>(std::max(old, static_cast<double>(row[c])));
      stamp_[slot] = scan_;
    }
  }
}

cv::Mat FrontierDynamicsMemory::window(const GridGeometry& grid) const {
  cv::Mat out(grid.size_y, grid.size_x, CV_32F, cv::Scalar(0.0f));
  // A few distinct ages per window: cache decay^age.
  std::vector<float> factor;
  forEachInWindow(blocks_, std::llround(grid.origin_x_m / resolution_m_), std::llround(grid.origin_y_m / resolution_m_), grid.size_x,
                  grid.size_y, [&](std::int64_t r, std::int64_t c, std::int64_t s) {
                    const auto slot = static_cast<std::size_t>(s);
                    const std::uint32_t age = scan_ - stamp_[slot];
                    if (age >= factor.size()) {
                      const std::size_t old = factor.size();
                      factor.resize(age + 1);
                      for (std::size_t k = old; k <= age; ++k) factor[k] = static_cast<float>(std::pow(decay_, static_cast<double>(k)));
                    }
                    out.ptr<float>(static_cast<int>(r))[c] = value_[slot] * factor[age];
                  });
  return out;
}

// ---- MapView ----------------------------------------------------------------------------------------

MapView::MapView(const FusedMap& map, const FrontierDynamicsMemory* fd_memory, const MapViewConfig& config, double pad_m,
                 const std::vector<Point2>& seen_obstacles, const BeamCoverage* beam_coverage, const DrivenSpace* driven)
    : config_(config) {
  config_.validate();
  requireNonNegative("MapView pad_m", pad_m);
  const GridGeometry ext = map.extent();
  if (ext.size_x == 0 || ext.size_y == 0) {
    geometry_ = map.cellWindow(-pad_m, -pad_m, pad_m, pad_m);
  } else {
    geometry_ = map.cellWindow(ext.origin_x_m - pad_m, ext.origin_y_m - pad_m, ext.origin_x_m + ext.widthM() + pad_m,
                               ext.origin_y_m + ext.heightM() + pad_m);
  }
  FusedMapWindow w = map.window(geometry_);
  p_ = w.p_occupied;
  variance_ = w.variance;
  entropy_ = w.entropy;
  fd_ = fd_memory ? fd_memory->window(geometry_) : cv::Mat(geometry_.size_y, geometry_.size_x, CV_32F, cv::Scalar(0.0f));
  class_.create(geometry_.size_y, geometry_.size_x, CV_8U);
  frontier_class_.create(geometry_.size_y, geometry_.size_x, CV_8U);
  blocked_.create(geometry_.size_y, geometry_.size_x, CV_8U);
  const auto occ = static_cast<float>(config_.occupied_min_p), fre = static_cast<float>(config_.free_max_p);
  // Cells within the wall band of an occupied cell: the occupied mask dilated by a disc.
  cv::Mat occupied = cv::Mat::zeros(geometry_.size_y, geometry_.size_x, CV_8U);
  for (int r = 0; r < geometry_.size_y; ++r) {
    const float* p = p_.ptr<float>(r);
    std::uint8_t* o = occupied.ptr<std::uint8_t>(r);
    for (int c = 0; c < geometry_.size_x; ++c) o[c] = p[c] >= occ ? 1 : 0;
  }
  for (const Point2& q : seen_obstacles) {
    const int ix = geometry_.cellX(q.x_m), iy = geometry_.cellY(q.y_m);
    if (geometry_.contains(ix, iy)) occupied.at<std::uint8_t>(iy, ix) = 2;  // 2: occupied by a mark, whatever p says
  }
  // The band is the dilation of the occupied mask, marks (2) included: a mark blocks its band too.
  // A mark is one laser hit on something the map has not learned (a chair leg, a speck the map
  // smooths away), of unknown extent; its cell alone let plans pass close by it, and explore-lite
  // then stood at a speck of the warehouse turning for 340 s (82.2 %; 99.1 % with the band).
  cv::Mat near_wall;
  if (config_.wall_band_m > 0.0) {
    cv::dilate(occupied, near_wall, footprintKernel(geometry_.resolution_m, config_.wall_band_m + 0.5 * geometry_.resolution_m));
  } else {
    near_wall = occupied;
  }
  // Cells no beam reached (beam_coverage.h); all count as reached without the coverage.
  const cv::Mat beams = beam_coverage && config_.free_needs_a_beam ? beam_coverage->window(geometry_)
                                                                   : cv::Mat(geometry_.size_y, geometry_.size_x, CV_8U, cv::Scalar(1));
  for (int r = 0; r < geometry_.size_y; ++r) {
    const float* p = p_.ptr<float>(r);
    const std::uint8_t* k = w.predicted.ptr<std::uint8_t>(r);
    const std::uint8_t* beam = beams.ptr<std::uint8_t>(r);
    const std::uint8_t* wall = near_wall.ptr<std::uint8_t>(r);
    const std::uint8_t* mark = near_wall.ptr<std::uint8_t>(r);  // 2 within the band of a mark
    std::uint8_t* cls = class_.ptr<std::uint8_t>(r);
    std::uint8_t* fcls = frontier_class_.ptr<std::uint8_t>(r);
    std::uint8_t* blk = blocked_.ptr<std::uint8_t>(r);
    for (int c = 0; c < geometry_.size_x; ++c) {
      CellClass cc;
      if (mark[c] == 2) {
        cc = CellClass::kOccupied;
      } else if (k[c] == 0) {
        cc = CellClass::kUnknown;
      } else if (p[c] >= occ) {
        cc = CellClass::kOccupied;
      } else if (p[c] <= fre) {
        cc = CellClass::kFree;
      } else {
        cc = wall[c] ? CellClass::kUncertain : CellClass::kUnknown;
      }
      // For the frontiers: a free cell no beam reached is unknown, except near a wall, where it is
      // the wall's own band (the end face of a wall seen edge-on is no frontier: nothing is behind
      // it to see). Motion keeps the map's own classes.
      CellClass fc = cc;
      if (cc == CellClass::kFree && !beam[c]) fc = wall[c] ? CellClass::kUncertain : CellClass::kUnknown;
      fcls[c] = static_cast<std::uint8_t>(fc);
      cls[c] = static_cast<std::uint8_t>(cc);
      blk[c] = cc == CellClass::kFree ? 0 : 1;
      ++counts_[static_cast<int>(cc)];
    }
  }
  distance_ = distanceToSolidCentres(blockedMask(), /*border_is_solid=*/true);
  driven_ = cv::Mat::zeros(geometry_.size_y, geometry_.size_x, CV_8U);
  if (driven && config_.driven_space_passable && driven->cells() > 0) {
    // The robot's own disc, not the passage disc: an uncertain band beside the way back does not
    // close it, an occupied cell (a wall the map grew into the way, an obstacle mark) does.
    const cv::Mat d = driven->window(geometry_);
    const auto offsets = footprintOffsets(geometry_.resolution_m, config_.robot_radius_m);
    for (int r = 0; r < geometry_.size_y; ++r) {
      const std::uint8_t* dr = d.ptr<std::uint8_t>(r);
      for (int c = 0; c < geometry_.size_x; ++c) {
        if (!dr[c]) continue;
        const bool clear = std::all_of(offsets.begin(), offsets.end(), [&](const std::pair<int, int>& o) {
          const int x = c + o.first, y = r + o.second;
          return geometry_.contains(x, y) && class_.at<std::uint8_t>(y, x) != static_cast<std::uint8_t>(CellClass::kOccupied);
        });
        if (clear) driven_.at<std::uint8_t>(r, c) = 255;
      }
    }
  }
}

bool MapView::isPassable(const Point2& q) const { return isSafe(q, config_.passageRadiusM()) || isDrivenPassable(q); }

bool MapView::isDrivenPassable(const Point2& q) const {
  const int ix = geometry_.cellX(q.x_m), iy = geometry_.cellY(q.y_m);
  return geometry_.contains(ix, iy) && driven_.at<std::uint8_t>(iy, ix) != 0;
}

CellClass MapView::classAt(const Point2& q) const {
  const int ix = geometry_.cellX(q.x_m), iy = geometry_.cellY(q.y_m);
  if (!geometry_.contains(ix, iy)) return CellClass::kUnknown;
  return static_cast<CellClass>(class_.at<std::uint8_t>(iy, ix));
}

std::optional<double> MapView::castRay(const Point2& origin, double angle_rad, double max_range_m) const {
  if (!(max_range_m >= 0.0) || !std::isfinite(max_range_m) || !std::isfinite(angle_rad)) {
    throw std::invalid_argument("MapView::castRay: max_range_m and angle_rad must be finite, range >= 0");
  }
  const Point2 end{origin.x_m + max_range_m * std::cos(angle_rad), origin.y_m + max_range_m * std::sin(angle_rad)};
  const auto occupied = static_cast<std::uint8_t>(CellClass::kOccupied);
  std::optional<double> hit;
  traverseGrid(geometry_, origin, end, [&](int ix, int iy, double t_enter, double) {
    if (class_.at<std::uint8_t>(iy, ix) != occupied) return true;
    hit = t_enter;
    return false;
  });
  return hit;
}

double MapView::clearanceM(const Point2& q) const {
  const int ix = geometry_.cellX(q.x_m), iy = geometry_.cellY(q.y_m);
  if (!geometry_.contains(ix, iy)) return 0.0;
  return distance_.at<float>(iy, ix);
}

bool MapView::isSafe(const Point2& c, double radius_m) const {
  const int ix = geometry_.cellX(c.x_m), iy = geometry_.cellY(c.y_m);
  if (!geometry_.contains(ix, iy)) return false;
  // d = distance from the cell's centre to the nearest blocked centre (the border ring counts).
  // For any blocked square S: dist(c, S) >= d - res sqrt 2 (c is within res/sqrt 2 of its cell
  // centre, S's points within res/sqrt 2 of its centre), and dist(c, S*) <= d + res / sqrt 2 for
  // the nearest one. Only in between is the exact test needed.
  const double d = distance_.at<float>(iy, ix);
  const double res = geometry_.resolution_m;
  constexpr double kSqrt2 = 1.41421356237309504880;
  // float rounding of the field: a hair of slack on both sides keeps the bounds conservative.
  constexpr double kFieldTol = 1e-4;
  if (d - res * kSqrt2 - kFieldTol >= radius_m) return true;
  if (d + res / kSqrt2 + kFieldTol < radius_m) return false;
  return !diskCollides(blockedMask(), c, radius_m);
}

}  // namespace hilbert_explorer
