#pragma once
/// \file safety_governor.h
/// The explorer's collision monitor (explorer.h, "Per control step"): every command the path
/// follower gives is checked `lookahead_s` ahead along its arc before it reaches the robot.
///
/// - **The view**: if the robot's disc (without the planning margin) would leave known-free space,
///   off the way the robot came (MapView::isDrivenPassable, which the path search plans through),
///   the same turn is tried at half and a quarter of the speed, then turning on the spot (always
///   safe for a disc); a straight command that is unsafe even slowly stops the robot, to replan. A
///   robot whose disc already overlaps blocked view cells may take an arc that ends no nearer to
///   them (else it could only turn: with laser noise the smooth map narrows a 0.85 m corridor
///   below the disc, and a robot in it could go neither on nor back); the raw hits' checks below
///   still guard the walls themselves.
/// - **Raw hits**: the map smooths away what is smaller than its kernel (a chair leg, a
///   single-cell speck of a floor plan), and the view would drive the robot into it. So the raw
///   laser hits of the last two scans within `hit_range_m` of the sensor that lie in the open (a
///   view cell that is free and not next to a blocked one: walls the view knows are the view
///   check's, with their margin, and a door jamb passed close by is no obstacle) are checked too:
///   an arc that brings the disc within `hit_margin_m` of one, nearer than it is now, is unsafe
///   whatever the view says. The hits that stopped the robot are handed back to be marked
///   (obstacle_memory.h), so the next cycle plans round them.
/// - **Contacts** (`contact_check`): the other raw hits within `hit_range_m`, next to walls the view
///   holds, are checked for contact only: an arc that brings the disc (with `contact_margin_m`, 1 cm) onto one,
///   nearer than it is now, is unsafe. The smooth map rounds a thin wall's end (a door jamb, a wall
///   that ends where the map turns to unmapped space) and the disc would clip it; they are never
///   marked (a mark on a jamb would close the doorway).
/// - **Steering round a hit** (`deflected`): a command stopped for a raw hit may instead turn a
///   little more or less, up to `max_deflection_radps`, at its speed or half of it, where the arc
///   is clear of the view, the contacts and the hits: a local planner's admissible arc. The map
///   places a small thing (a speck, a chair leg) a few centimetres off, so a path planned past it
///   at the margin meets its hits with laser noise; a stop marks the hits, the mark closes a
///   narrow passage for its memory and the robot turns back, to come again when it expires, until
///   the goals beyond are given up (docs/benchmarks.md, "Realistic maps", fourth round).
/// O(hits x 5 arc samples) per command; `deflected` tries 16 arcs.
#include <optional>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

class MapView;

/// Whether `p` lies in a view cell that is free and none of whose 8 neighbours is blocked (true
/// without a view): where the view holds nothing, so a laser hit there is something it lacks. A
/// hit beside a blocked cell lies on the face of something the view holds (a wall, a speck).
bool inTheOpen(const MapView* view, const Point2& p);

class SafetyGovernor {
 public:
  struct Config {
    double robot_radius_m = 0.2;           ///< > 0: the disc checked (no planning margin)
    double lookahead_s = 0.4;              ///< >= 0 (0: no check)
    double hit_range_m = 1.0;              ///< >= 0: hits this close to the sensor are checked (0: none)
    double hit_margin_m = 0.03;            ///< >= 0: kept between the disc and a hit
    double max_angular_speed_radps = 1.5;  ///< >= 0: the turn on the spot
    bool contact_check = true;             ///< check the hits next to known walls for contact (file comment)
    /// >= 0: the contact check's margin: a laser hit lies on a cell's face, and with none the
    /// disc may come to touch it (docs/benchmarks.md, "Realistic maps", second round).
    double contact_margin_m = 0.01;
    /// >= 0: the most `deflected` adds to or takes from a command's turn, in four steps (0: never).
    double max_deflection_radps = 1.0;
    /// Throws std::invalid_argument naming the bad field.
    void validate() const;
  };

  /// What became of one command.
  struct Verdict {
    VelocityCommand command;          ///< what to give the robot
    bool intervened = false;          ///< slowed, turned on the spot or stopped (a safety stop)
    bool for_hit = false;             ///< ... where a raw hit was in the way (a hit stop)
    bool replan = false;              ///< the next step should plan again
    std::vector<Point2> hits_to_mark; ///< the hits that stopped every arc (mark them)
  };

  explicit SafetyGovernor(const Config& config);

  /// Keeps the raw hits of `scan` (on the explorer's grids) within hit_range_m of the sensor that
  /// lie in the open of `view` (all of them without a view) as the newest scan's; the previous
  /// newest scan's stay checked too. O(beams).
  void takeHits(const LaserScan& scan, const MapView* view);
  /// `cmd` at `pose`, checked against `view` and the kept hits (file comment). O(hits).
  Verdict govern(const Pose2& pose, const VelocityCommand& cmd, const MapView& view) const;
  /// For a command `govern` stopped for a hit or a contact: the arc nearest to it (the least
  /// change of turn, at its speed before half of it; between two equal changes, the one that ends
  /// farther from the nearest kept hit or contact) that the view, the contacts and the hits all
  /// allow; turns are clamped to max_angular_speed_radps.
  /// Nothing when none is (file comment). O(16 x hits x 5).
  std::optional<VelocityCommand> deflected(const Pose2& pose, const VelocityCommand& cmd, const MapView& view) const;
  /// The kept hits in the open that the arc (v, omega) from `pose` brings within the disc plus
  /// hit_margin_m, nearer than they are now; empty when the arc is clear of them.
  std::vector<Point2> hitsInTheWay(const Pose2& pose, double v_mps, double omega_radps) const;
  /// Whether the arc brings the disc onto a kept hit next to a known wall (contact_check).
  bool contactInTheWay(const Pose2& pose, double v_mps, double omega_radps) const;
  const Config& config() const { return config_; }

 private:
  Config config_;
  std::vector<Point2> hits_, previous_hits_;  ///< in the open, of the newest scan and the one before
  std::vector<Point2> contacts_, previous_contacts_;  ///< next to known walls, the same two scans
  /// The checks of an arc, in order: the view (the disc's end in known-free space, or no nearer
  /// to blocked cells when `inside`, at clearance `clear_now_m` now), a contact, laser hits. The
  /// first it fails, with the hits in the way when that is the one; kClear if it passes all.
  struct ArcCheck {
    enum Failure { kClear, kView, kContact, kHits } fails = kClear;
    std::vector<Point2> hits;
  };
  ArcCheck checkArc(const Pose2& pose, double v_mps, double omega_radps, const MapView& view, bool inside,
                    double clear_now_m) const;
  /// Of `hits`, those the arc brings within `reach_m` of the disc's centre, nearer than now.
  std::vector<Point2> inTheWay(const std::vector<Point2>* const (&hits)[2], const Pose2& pose, double v_mps, double omega_radps,
                               double reach_m, bool first_only) const;
};

}  // namespace hilbert_explorer
