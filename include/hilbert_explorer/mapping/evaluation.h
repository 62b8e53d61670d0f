#pragma once
/// \file evaluation.h
/// Held-out accuracy of occupancy maps, the way Hilbert-map papers measure it: hold out some scans,
/// map the rest, predict at the held-out scans' occupied and free points, report ROC-AUC.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace hilbert_explorer {

/// Area under the ROC curve of `scores` (higher = more likely occupied) against `labels`
/// (1 occupied, 0 free), with ties counted as half (Mann-Whitney U). Returns NaN when one class is
/// empty. Throws std::invalid_argument on a size mismatch or a NaN score. O(n log n).
double rocAuc(const std::vector<double>& scores, const std::vector<std::uint8_t>& labels);

/// Held-out mask: every k-th scan (indices k-1, 2k-1, ...) is held out. k >= 2.
std::vector<bool> holdoutEveryK(std::size_t num_scans, std::size_t k);

/// Held-out mask: round(fraction * num_scans) scans in consecutive blocks of `block_length`
/// (the last one shorter), the blocks spread evenly over the log (Ott's "10% in blocks of 40").
/// fraction in (0, 1), block_length >= 1.
std::vector<bool> holdoutBlocks(std::size_t num_scans, double fraction, std::size_t block_length);

}  // namespace hilbert_explorer
