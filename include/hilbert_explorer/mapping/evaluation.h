#pragma once
/// \file evaluation.h
/// Held-out accuracy of occupancy maps, the way Hilbert-map papers measure it (Ott & Ramos): hold
/// out some scans, map the rest, predict at the held-out scans' occupied and free points, report
/// ROC-AUC.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hilbert_explorer/mapping/training_data.h"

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

/// Where the free test points of a held-out beam lie.
enum class HoldoutPlacement {
  /// Uniformly at random on (0, d) along a beam of length d, seeded (the Hilbert-map protocol of
  /// Ott & Ramos; the points reach right up to the hit, where maps differ most). The default.
  kRandom,
  /// At the centres of the beam's n equal strata (d (k + 1/2) / n): deterministic, but no point
  /// lies closer than d / (2n) (about 1 m for n = floor(d/2)) to the wall the beam hit, so it is
  /// an easier test than the standard one.
  kStratified,
};
/// "random" or "stratified".
std::string toString(HoldoutPlacement placement);
/// Parses "random" or "stratified"; throws std::invalid_argument naming the bad value otherwise.
HoldoutPlacement parseHoldoutPlacement(const std::string& name);

/// Test points of held-out scans. Per usable beam (ScanToTrainingData::usableBeams, so the test
/// sees exactly the beams the maps could have used): the end point, occupied, if the beam hit,
/// and max(1, floor(d / free_spacing_m)) free points along it (Ott: one per 2 m). The count does
/// not depend on the training data's free spacing, so maps trained with different spacings are
/// scored on the same points.
///
/// Random placement is reproducible: the points of a scan depend only on `seed`, the scan's index
/// and its beams (SplitMix64, specified bit for bit: the same on every platform), not on which
/// other scans are held out or in which order they are asked for. Cost: O(beams + points).
class HeldOutPoints {
 public:
  struct Config {
    HoldoutPlacement placement = HoldoutPlacement::kRandom;
    double free_spacing_m = 2.0;  ///< one free test point per this much beam (>= 1 per beam), m
    std::uint64_t seed = 1;       ///< random placement only
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  HeldOutPoints();  ///< default Config
  explicit HeldOutPoints(const Config& config);

  /// Test points of one held-out scan's beams; `scan_index` (its index in the log) selects the
  /// scan's own random stream. With `end_distance_m`, also each point's distance to its beam's end
  /// (0 for a hit), metres, in the same order (appended).
  std::vector<LabelledPoint> operator()(const std::vector<UsableBeam>& beams, std::uint64_t scan_index,
                                        std::vector<double>* end_distance_m = nullptr) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

}  // namespace hilbert_explorer
