#include "hilbert_explorer/mapping/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hilbert_explorer/config_check.h"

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

}  // namespace hilbert_explorer
