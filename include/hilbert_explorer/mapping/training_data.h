#pragma once
/// \file training_data.h
/// Turning a 2D laser scan into labelled points for a Hilbert map.
///
/// Convention (Ott & Ramos): the end point of a beam that returned is occupied (label 1); free
/// points (label 0) are placed along the beam, `max(1, floor(d / free_sample_spacing_m))` of them
/// for a beam of usable length d, one in each of its n equal strata, evenly spaced d/n apart:
///   - shifted (the default): the comb of n points is shifted along the beam by one seeded random
///     offset per beam, the same fraction of every stratum, so that across beams and scans the
///     free points reach right up to the hits, where the free space just in front of a wall must
///     be learnt. On the Hilbert-map accuracy protocol (held-out free points uniform along the
///     beams) it scores a higher AUC than the strata centres at the same cost (docs/benchmarks.md,
///     "Mapping"); independent jitter per stratum scores the same but leaves gaps of up to 2 d/n
///     inside a beam;
///   - stratified: at the strata centres (the former default), never closer than d / (2n) to the
///     hit.
/// Deterministic either way: the offsets of a scan come from `seed` and the scan itself (its stamp
/// and pose), so the same scan always gives the same points, in any order of calls.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// One labelled point in the map frame.
struct LabelledPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  bool occupied = false;
};

/// One usable beam of a scan: from the sensor to its end point (the hit, or the point at max range
/// for a no-return beam used as free space).
struct UsableBeam {
  Point2 origin;
  Point2 end;
  double length_m = 0.0;
  bool hit = false;  ///< true: `end` is an obstacle; false: free all the way, nothing seen
};

/// What ScanToTrainingData made of one scan, with counts of what it refused and why.
struct TrainingData {
  std::vector<LabelledPoint> points;
  std::size_t beams_used = 0;          ///< beams that gave at least one point
  std::size_t dropped_invalid = 0;     ///< NaN, inf or negative ranges
  std::size_t dropped_below_min = 0;   ///< ranges below the sensor's / config's minimum
  std::size_t dropped_no_return = 0;   ///< no-return / beyond-max beams when they are not used
  std::size_t dropped() const { return dropped_invalid + dropped_below_min + dropped_no_return; }
};

/// Scan -> labelled points. Beams with NaN, inf, negative or below-minimum ranges are dropped and
/// counted, never trained on. A beam that returned nothing (flagged, or range >= max_range_m) gives
/// free points up to min(`max_range_m`, the scan's `range_max_m` when > 0) when
/// `free_space_from_no_return`, else it is dropped (the Intel benchmark protocol drops beams beyond
/// 40 m). A CARMEN log does not record the sensor's range (its no-return value, 81.83 m, is not
/// one), so set `max_range_m` to the real sensor range when mapping such a log.
///
/// Cost: O(beams + points).
class ScanToTrainingData {
 public:
  /// Where a beam's free points lie within their strata (see the file comment).
  enum class FreePointPlacement { kShifted, kStratified };

  struct Config {
    double min_range_m = 0.0;              ///< ranges below max(this, scan.range_min_m) are dropped
    double max_range_m = 30.0;             ///< usable range; longer beams count as no-return
    /// One free point per this much beam length (>= 1 per beam). 1.5 m: a log where many scans see
    /// every stretch learns free space as well as with denser points, at less cost
    /// (docs/benchmarks.md, "Mapping"); a single scan then reads free only near its points (the
    /// explorer uses 0.5 m for that reason).
    double free_sample_spacing_m = 1.5;
    bool free_space_from_no_return = true; ///< use no-return beams as free space up to max_range_m
    FreePointPlacement free_point_placement = FreePointPlacement::kShifted;
    std::uint64_t seed = 1;                ///< of the offsets (kShifted only)
    /// Extra free points just in front of each hit: this many per beam that hit, each at a seeded
    /// distance uniform on [near_hit_free_min_m, near_hit_free_max_m] before the hit (beams no
    /// longer than the distance get none). They come from a stream of their own, so the comb is
    /// the same with or without them. 0 (the default): none; they gained no held-out accuracy for
    /// more points (docs/benchmarks.md, "Mapping"): the shifted comb already gives a free density
    /// uniform along the beam right up to the hit.
    int near_hit_free_points = 0;
    double near_hit_free_min_m = 0.1;      ///< nearest to the hit, m (> 0)
    double near_hit_free_max_m = 0.3;      ///< farthest from the hit, m (>= near_hit_free_min_m)
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  ScanToTrainingData() = default;
  explicit ScanToTrainingData(const Config& config);

  /// Labelled points of one scan. Throws std::invalid_argument if `scan.no_return` is non-empty
  /// with a length different from `scan.ranges_m`.
  TrainingData operator()(const LaserScan& scan) const;

  /// The beams that operator() uses, with the same rules; `counts` (optional) receives the
  /// dropped counts. Shared with the occupancy-grid and OctoMap baselines so every mapper sees the
  /// same data.
  std::vector<UsableBeam> usableBeams(const LaserScan& scan, TrainingData* counts = nullptr) const;

  /// How far a no-return beam of `scan` is free space: max_range_m, or the sensor's own
  /// range_max_m when that is shorter (nothing was seen up to it either).
  double noReturnFreeLengthM(const LaserScan& scan) const;

  const Config& config() const { return config_; }

 private:
  Config config_;
};

/// "shifted" or "stratified".
std::string toString(ScanToTrainingData::FreePointPlacement placement);
/// Parses "shifted" or "stratified"; throws std::invalid_argument naming the bad value otherwise.
ScanToTrainingData::FreePointPlacement parseFreePointPlacement(const std::string& name);

}  // namespace hilbert_explorer
