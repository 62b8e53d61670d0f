#include "hilbert_explorer/mapping/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hilbert_explorer/config_check.h"
#include "hilbert_explorer/splitmix64.h"

namespace hilbert_explorer {
double rocAuc(const std::vector<double>& scores, const std::vector<std::uint8_t>& labels) {
  if (scores.size() != labels.size()) {
    throw std::invalid_argument("rocAuc: " + std::to_string(scores.size()) + " scores for " +
                                std::to_string(labels.size()) + " labels");
  }
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), 0);
  for (double s : scores) {
    if (std::isnan(s)) throw std::invalid_argument("rocAuc: a score is NaN");
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Sum of the (tie-averaged, 1-based) ranks of the positives.
  double rank_sum = 0.0;
  std::size_t positives = 0;
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j < order.size() && scores[order[j]] == scores[order[i]]) ++j;
    const double avg_rank = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) {
      if (labels[order[k]]) {
        rank_sum += avg_rank;
        ++positives;
      }
    }
    i = j;
  }
  const std::size_t negatives = scores.size() - positives;
  if (positives == 0 || negatives == 0) return std::numeric_limits<double>::quiet_NaN();
  const double np = static_cast<double>(positives), nn = static_cast<double>(negatives);
  return (rank_sum - np * (np + 1.0) / 2.0) / (np * nn);
}

std::vector<bool> holdoutEveryK(std::size_t num_scans, std::size_t k) {
  requireField(k >= 2, "holdoutEveryK: k", ">= 2", k);
  std::vector<bool> mask(num_scans, false);
  for (std::size_t i = k - 1; i < num_scans; i += k) mask[i] = true;
  return mask;
}

std::vector<bool> holdoutBlocks(std::size_t num_scans, double fraction, std::size_t block_length) {
  requireField(fraction > 0.0 && fraction < 1.0, "holdoutBlocks: fraction", "in (0, 1)", fraction);
  requireField(block_length >= 1, "holdoutBlocks: block_length", ">= 1", block_length);
  std::vector<bool> mask(num_scans, false);
  const auto total = static_cast<std::size_t>(std::lround(fraction * static_cast<double>(num_scans)));
  if (total == 0) return mask;
  const std::size_t blocks = (total + block_length - 1) / block_length;
  // The scans not held out form blocks + 1 equal gaps (before, between and after the blocks), so
  // blocks never overlap and exactly `total` scans are held out.
  const double gap = static_cast<double>(num_scans - total) / static_cast<double>(blocks + 1);
  std::size_t held_before = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t len = std::min(block_length, total - held_before);
    const auto start = static_cast<std::size_t>(std::floor(gap * static_cast<double>(b + 1))) + held_before;
    for (std::size_t i = start; i < std::min(num_scans, start + len); ++i) mask[i] = true;
    held_before += len;
  }
  return mask;
}

std::string toString(HoldoutPlacement placement) {
  return placement == HoldoutPlacement::kRandom ? "random" : "stratified";
}

HoldoutPlacement parseHoldoutPlacement(const std::string& name) {
  if (name == "random") return HoldoutPlacement::kRandom;
  if (name == "stratified") return HoldoutPlacement::kStratified;
  throw std::invalid_argument("held-out point placement must be 'random' or 'stratified' (got '" + name + "')");
}

void HeldOutPoints::Config::validate() const {
  requireField(std::isfinite(free_spacing_m) && free_spacing_m >= 1e-3, "HeldOutPoints::Config::free_spacing_m",
               "finite and >= 0.001", free_spacing_m);
}

HeldOutPoints::HeldOutPoints() : HeldOutPoints(Config()) {}

HeldOutPoints::HeldOutPoints(const Config& config) : config_(config) { config_.validate(); }

std::vector<LabelledPoint> HeldOutPoints::operator()(const std::vector<UsableBeam>& beams, std::uint64_t scan_index,
                                                     std::vector<double>* end_distance_m) const {
  std::vector<LabelledPoint> out;
  out.reserve(beams.size() * 4);
  std::uint64_t state = streamState(config_.seed, scan_index);  // the scan's own stream
  for (const UsableBeam& b : beams) {
    if (b.hit) {
      out.push_back({b.end.x_m, b.end.y_m, true});
      if (end_distance_m != nullptr) end_distance_m->push_back(0.0);
    }
    if (!(b.length_m > 0.0)) continue;
    const double n_real = std::floor(b.length_m / config_.free_spacing_m);
    const int n = n_real < 1.0 ? 1 : static_cast<int>(std::min(n_real, 1e7));
    const double ux = (b.end.x_m - b.origin.x_m) / b.length_m, uy = (b.end.y_m - b.origin.y_m) / b.length_m;
    for (int k = 0; k < n; ++k) {
      // Stratified: the same expression as ScanToTrainingData's free points (same numbers as before).
      const double t = config_.placement == HoldoutPlacement::kRandom ? b.length_m * uniformOpen01(state)
                                                                       : b.length_m * (k + 0.5) / n;
      out.push_back({b.origin.x_m + t * ux, b.origin.y_m + t * uy, false});
      if (end_distance_m != nullptr) end_distance_m->push_back(distance(Point2{out.back().x_m, out.back().y_m}, b.end));
    }
  }
  return out;
}

}  // namespace hilbert_explorer
