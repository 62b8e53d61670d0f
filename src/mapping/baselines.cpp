#include "hilbert_explorer/mapping/baselines.h"

#include <algorithm>
#include <cmath>

#include <octomap/OcTree.h>

#include "hilbert_explorer/config_check.h"

namespace hilbert_explorer {

void LogOddsGrid::Config::validate() const {
  geometry.validate();
  requireField(log_odds_occupied > 0.0, "LogOddsGrid::Config::log_odds_occupied", "> 0", log_odds_occupied);
  requireField(log_odds_free < 0.0, "LogOddsGrid::Config::log_odds_free", "< 0", log_odds_free);
  requireField(clamp_min < 0.0 && clamp_max > 0.0, "LogOddsGrid::Config::clamp_min/clamp_max",
               "negative / positive", clamp_min);
}

LogOddsGrid::LogOddsGrid(const Config& config) : config_(config) {
  config_.validate();
  log_odds_.assign(static_cast<std::size_t>(config_.geometry.size_x) * config_.geometry.size_y, 0.0f);
}

void LogOddsGrid::insert(const std::vector<UsableBeam>& beams) {
  const GridGeometry& g = config_.geometry;
  if (stamp_.empty()) {
    stamp_.assign(log_odds_.size(), 0);
    hit_.assign(log_odds_.size(), 0);
  }
  ++scan_stamp_;
  touched_.clear();
  auto touch = [&](std::size_t idx, bool hit) {
    if (stamp_[idx] != scan_stamp_) {
      stamp_[idx] = scan_stamp_;
      hit_[idx] = 0;
      touched_.push_back(idx);
    }
    if (hit) hit_[idx] = 1;
  };
  for (const UsableBeam& b : beams) {
    const int end_x = g.cellX(b.end.x_m), end_y = g.cellY(b.end.y_m);
    traverseGrid(g, b.origin, b.end, [&](int ix, int iy, double, double) {
      if (b.hit && ix == end_x && iy == end_y) return false;
      touch(g.index(ix, iy), false);
      return true;
    });
    if (b.hit && g.contains(end_x, end_y)) touch(g.index(end_x, end_y), true);
  }
  const auto lo = static_cast<float>(config_.clamp_min), hi = static_cast<float>(config_.clamp_max);
  for (std::size_t idx : touched_) {
    float& l = log_odds_[idx];
    l = hit_[idx] ? std::min(hi, l + static_cast<float>(config_.log_odds_occupied))
                  : std::max(lo, l + static_cast<float>(config_.log_odds_free));
  }
}

double LogOddsGrid::probability(double x_m, double y_m) const {
  const GridGeometry& g = config_.geometry;
  const int ix = g.cellX(x_m), iy = g.cellY(y_m);
  if (!g.contains(ix, iy)) return 0.5;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds_[g.index(ix, iy)])));
}

struct OctoMapBaseline::Impl {
  explicit Impl(double res) : tree(res) {}
  octomap::OcTree tree;
};

OctoMapBaseline::OctoMapBaseline(double resolution_m) {
  requirePositive("OctoMapBaseline resolution_m", resolution_m);
  impl_ = std::make_unique<Impl>(resolution_m);
}
OctoMapBaseline::~OctoMapBaseline() = default;
OctoMapBaseline::OctoMapBaseline(OctoMapBaseline&&) noexcept = default;
OctoMapBaseline& OctoMapBaseline::operator=(OctoMapBaseline&&) noexcept = default;

void OctoMapBaseline::insert(const std::vector<UsableBeam>& beams) {
  if (beams.empty()) return;
  octomap::Pointcloud cloud;
  const octomap::point3d origin(static_cast<float>(beams.front().origin.x_m),
                                static_cast<float>(beams.front().origin.y_m), 0.0f);
  for (const UsableBeam& b : beams) {
    const octomap::point3d end(static_cast<float>(b.end.x_m), static_cast<float>(b.end.y_m), 0.0f);
    if (b.hit) {
      cloud.push_back(end);
    } else {
      // A no-return beam is free all the way (insertRay would mark its end occupied).
      octomap::KeyRay ray;
      if (impl_->tree.computeRayKeys(origin, end, ray)) {
        for (const octomap::OcTreeKey& key : ray) impl_->tree.updateNode(key, false);
      }
      impl_->tree.updateNode(end, false);
    }
  }
  impl_->tree.insertPointCloud(cloud, origin);
}

double OctoMapBaseline::probability(double x_m, double y_m) const {
  const octomap::OcTreeNode* n = impl_->tree.search(x_m, y_m, 0.0);
  return n ? n->getOccupancy() : 0.5;
}

std::size_t OctoMapBaseline::numLeafNodes() const { return impl_->tree.getNumLeafNodes(); }

}  // namespace hilbert_explorer
