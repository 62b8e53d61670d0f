#include "hilbert_explorer/explore/information.h"

#include <algorithm>
#include <cmath>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/geometry/cell_key.h"
#include "hilbert_explorer/geometry/grid_traversal.h"

namespace hilbert_explorer {

void InformationConfig::validate() const {
  requirePositive("InformationConfig::resolution_m", resolution_m);
  requireField(num_rays >= 4, "InformationConfig::num_rays", ">= 4", num_rays);
  requirePositive("InformationConfig::range_m", range_m);
}

InformationGrid::InformationGrid(const MapView& view, const InformationConfig& config) : config_(config) {
  config_.validate();
  const GridGeometry& vg = view.geometry();
  const int f = std::max(1, static_cast<int>(std::lround(config_.resolution_m / vg.resolution_m)));
  const double res = f * vg.resolution_m;
  config_.resolution_m = res;
  lattice_x0_ = static_cast<std::int64_t>(std::floor(vg.origin_x_m / res + 1e-9));
  lattice_y0_ = static_cast<std::int64_t>(std::floor(vg.origin_y_m / res + 1e-9));
  geometry_.resolution_m = res;
  geometry_.origin_x_m = static_cast<double>(lattice_x0_) * res;
  geometry_.origin_y_m = static_cast<double>(lattice_y0_) * res;
  geometry_.size_x = static_cast<int>(std::ceil((vg.origin_x_m + vg.widthM() - geometry_.origin_x_m) / res - 1e-9));
  geometry_.size_y = static_cast<int>(std::ceil((vg.origin_y_m + vg.heightM() - geometry_.origin_y_m) / res - 1e-9));
  const std::size_t n = geometry_.numCells();
  opaque_.assign(n, 0);
  entropy_.assign(n, 0.0f);
  frontier_.assign(n, 0.0f);
  const double area = vg.resolution_m * vg.resolution_m;
  const auto kUnknown = static_cast<std::uint8_t>(CellClass::kUnknown);
  const auto kOccupied = static_cast<std::uint8_t>(CellClass::kOccupied);
  for (int r = 0; r < vg.size_y; ++r) {
    const std::uint8_t* cls = view.classes().ptr<std::uint8_t>(r);
    const float* h = view.entropy().ptr<float>(r);
    const float* fd = view.frontierMemory().ptr<float>(r);
    const int cy = geometry_.cellY(vg.cellCentreY(r));
    for (int c = 0; c < vg.size_x; ++c) {
      const int cx = geometry_.cellX(vg.cellCentreX(c));
      if (!geometry_.contains(cx, cy)) continue;
      const std::size_t i = geometry_.index(cx, cy);
      if (cls[c] == kOccupied) opaque_[i] = 1;
      if (cls[c] == kUnknown) {
        entropy_[i] += static_cast<float>(h[c] * area);
        frontier_[i] += static_cast<float>(fd[c] * area);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    total_entropy_ += entropy_[i];
    total_frontier_ += frontier_[i];
  }
  // The rays' cells from the centre of cell (k, k) of a grid large enough for the range, merged
  // into a prefix tree, then flattened depth first.
  const int k = static_cast<int>(std::ceil(config_.range_m / res)) + 2;
  const GridGeometry unit{0.0, 0.0, res, 2 * k + 1, 2 * k + 1};
  const Point2 centre = unit.cellCentre(k, k);
  struct TrieNode {
    std::int32_t dx, dy;
    std::vector<std::size_t> children;
  };
  std::vector<TrieNode> trie{{0, 0, {}}};  // node 0: the origin cell
  for (int r = 0; r < config_.num_rays; ++r) {
    const double a = 2.0 * kPi * r / config_.num_rays;
    const Point2 end{centre.x_m + config_.range_m * std::cos(a), centre.y_m + config_.range_m * std::sin(a)};
    std::size_t at = 0;
    traverseGrid(unit, centre, end, [&](int ix, int iy, double, double) {
      if (ix == k && iy == k) return;
      const std::int32_t dx = ix - k, dy = iy - k;
      for (const std::size_t c : trie[at].children) {
        if (trie[c].dx == dx && trie[c].dy == dy) {
          at = c;
          return;
        }
      }
      trie.push_back({dx, dy, {}});
      trie[at].children.push_back(trie.size() - 1);
      at = trie.size() - 1;
    });
  }
  // Depth-first order of the origin's subtrees (the origin itself is visited separately).
  std::vector<std::pair<std::size_t, bool>> stack;  // (trie node, subtree finished)
  for (auto it = trie[0].children.rbegin(); it != trie[0].children.rend(); ++it) stack.emplace_back(*it, false);
  std::vector<std::size_t> open;  // flat indices of the nodes whose subtree is being written
  while (!stack.empty()) {
    const auto [node, finished] = stack.back();
    stack.pop_back();
    if (finished) {
      ray_tree_[open.back()].skip = static_cast<std::int32_t>(ray_tree_.size());
      open.pop_back();
      continue;
    }
    open.push_back(ray_tree_.size());
    ray_tree_.push_back({trie[node].dx, trie[node].dy, 0});
    stack.emplace_back(node, true);
    for (auto it = trie[node].children.rbegin(); it != trie[node].children.rend(); ++it) stack.emplace_back(*it, false);
  }
  seen_.assign(n, 0);
}

void InformationGrid::gainAt(const Point2& origin, double* entropy_nats_m2, double* frontier_m2) const {
  if (++seen_stamp_ == 0) {
    std::fill(seen_.begin(), seen_.end(), 0);
    seen_stamp_ = 1;
  }
  double e = 0.0, f = 0.0;
  castRays(origin, [&](std::int32_t cell) {
    std::uint32_t& s = seen_[static_cast<std::size_t>(cell)];
    if (s == seen_stamp_) return;
    s = seen_stamp_;
    e += entropy_[static_cast<std::size_t>(cell)];
    f += frontier_[static_cast<std::size_t>(cell)];
  });
  if (entropy_nats_m2) *entropy_nats_m2 = e;
  if (frontier_m2) *frontier_m2 = f;
}

std::int64_t InformationGrid::keyOf(std::int32_t cell) const {
  const std::int64_t cx = lattice_x0_ + cell % geometry_.size_x;
  const std::int64_t cy = lattice_y0_ + cell / geometry_.size_x;
  return static_cast<std::int64_t>(packCellKey(static_cast<std::int32_t>(cx), static_cast<std::int32_t>(cy)));
}

std::int32_t InformationGrid::cellOfKey(std::int64_t key) const {
  const auto u = static_cast<std::uint64_t>(key);
  const std::int64_t cx = cellKeyX(u), cy = cellKeyY(u);
  const std::int64_t ix = cx - lattice_x0_, iy = cy - lattice_y0_;
  if (ix < 0 || iy < 0 || ix >= geometry_.size_x || iy >= geometry_.size_y) return -1;
  return static_cast<std::int32_t>(iy * geometry_.size_x + ix);
}

}  // namespace hilbert_explorer
