#pragma once
/// \file map_loader.h
/// Ground-truth maps from images, read exactly as ROS (1) map_server reads them, either through a
/// map_server YAML file or from a bare image plus options.
///
/// Pixel semantics (map_server `image_loader.cpp`, reproduced bit for bit):
/// - the image is read with OpenCV (`IMREAD_UNCHANGED`: PNG, PGM/PPM, JPEG, BMP, TIFF, ...; grey,
///   colour, with or without alpha; 16-bit images keep their high byte, as map_server's libpng does, palettes are expanded);
/// - per pixel, `avg` = mean of the channels: in `trinary` mode ALL channels including alpha are
///   averaged (map_server's documented quirk), in `scale` mode alpha is left out;
/// - `negate`: avg = 255 - avg;  then p = (255 - avg) / 255;
/// - p > occupied_thresh -> 100 (occupied); p < free_thresh -> 0 (free); otherwise -1 (unknown) in
///   trinary mode; in scale mode -1 if alpha == 0, else 1 + 98 (p - free) / (occ - free)
///   truncated (1..99);
/// - image row 0 is the top of the map: grid row iy = height - 1 - image row, so cell (0, 0) is the
///   lower-left pixel, whose outer corner is at `origin` (x, y) and the grid is rotated by the
///   origin's yaw about that corner (as an OccupancyGrid's info.origin).
///
/// Extensions beyond map_server (off by default where they would change map_server's answer):
/// - start marker: in colour images, pixels of `start_marker_rgb` (within a tolerance) become free
///   and their centroid gives the default start pose (the dungeon maps' yellow patch);
/// - a YAML key `start: [x, y, theta]` (ignored by map_server) gives the start pose explicitly.
///
/// With map_server's default thresholds the dungeon maps (RGBA, grey 127 obstacle, 195 free) read
/// as: 195 -> free, 127 -> unknown (alpha averaged in), marker -> free. The simulator treats unknown
/// ground truth as solid by default, which is what those maps mean.
///
/// Errors are one-line std::runtime_error (file problems) or std::invalid_argument (bad options),
/// naming the file and the problem.

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "hilbert_explorer/geometry/grid_geometry.h"
#include "hilbert_explorer/geometry/occupancy_grid.h"
#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

/// The largest map image read, in pixels (10,000 x 10,000: 500 m square at 5 cm). Larger images
/// are refused with a one-line error rather than allocated: mapFromImage checks the matrix, and
/// loadMapImage reads the size from the header of PNG, PGM/PPM/PBM and BMP files before decoding
/// (for other formats OpenCV refuses more than 2^30 pixels itself, then mapFromImage checks).
constexpr std::size_t kMaxMapImagePixels = 100'000'000;
/// The largest |origin| a map may give, metres: UTM coordinates stay below 1e7 m; a larger value
/// is a typo (or a unit error), and far enough out the cell centres round into each other.
constexpr double kMaxMapOriginM = 1e9;

/// map_server's `mode` key. (`raw` exists in map_server but gives no ground truth: rejected.)
enum class MapMode { kTrinary, kScale };

/// How to interpret a map image: the fields of a map_server YAML plus the extensions above.
struct MapImageOptions {
  double resolution_m = 0.05;  ///< metres per pixel (> 0); required in a YAML
  Pose2 origin;                ///< pose of the lower-left pixel's outer corner (map_server `origin`)
  bool negate = false;         ///< map_server `negate`
  double occupied_thresh = 0.65;  ///< map_server `occupied_thresh`, in [0, 1]
  double free_thresh = 0.196;     ///< map_server `free_thresh`, in [0, occupied_thresh]
  MapMode mode = MapMode::kTrinary;
  bool detect_start_marker = true;  ///< colour images only; see the file comment
  std::array<std::uint8_t, 3> start_marker_rgb = {255, 216, 0};  ///< the dungeon maps' yellow
  int start_marker_tolerance = 24;  ///< max |difference| per channel, 0..255
  std::optional<Pose2> start;       ///< explicit start pose in the map frame (overrides a marker)

  /// Throws std::invalid_argument naming the field ("MapImageOptions::resolution_m must be ...").
  void validate() const;
};

/// A map read from an image: an OccupancyGrid plus where it came from.
///
/// `geometry`: extent and resolution; origin_x_m/origin_y_m = the origin's (x, y). With a non-zero
/// `origin_yaw_rad` the geometry is expressed in the grid frame: the map frame rotated by the yaw
/// about (origin_x_m, origin_y_m) (use mapToGrid / gridToMap). `data`: kOccupancyFree,
/// kOccupancyOccupied, kOccupancyUnknown or 1..99 (scale mode).
struct LoadedMap : OccupancyGrid {
  double origin_yaw_rad = 0.0;
  std::optional<Pose2> start;      ///< explicit (options / YAML `start`) or from the marker
  std::string start_source;        ///< "options", "yaml", "marker" or "" (none)
  std::size_t marker_cells = 0;    ///< pixels recognised as the start marker (now free)
  std::string image_path;          ///< the image actually read
  std::string yaml_path;           ///< the YAML it was named in, or ""
  std::vector<std::string> warnings;  ///< non-fatal remarks (e.g. keys map_server would require)

  /// Map frame -> grid frame (identity when origin_yaw_rad == 0).
  Point2 mapToGrid(const Point2& p_map) const;
  /// Grid frame -> map frame.
  Point2 gridToMap(const Point2& p_grid) const;
};

/// The map_server YAML fields, parsed but not yet loaded.
struct MapYaml {
  std::string image_path;   ///< resolved: relative `image` paths are relative to the YAML's folder
  MapImageOptions options;  ///< resolution, origin, negate, thresholds, mode, start
  std::vector<std::string> warnings;
};

/// Parses a map_server YAML. Required: `image`, `resolution` (> 0). `origin` (3 numbers), `negate`
/// (0/1 or bool), `occupied_thresh`, `free_thresh` are required by map_server; when absent the
/// documented defaults above are used and a warning is recorded. `mode`: trinary | scale (raw is
/// rejected). Unknown keys are ignored (as map_server does). Throws std::runtime_error
/// "map YAML 'PATH': PROBLEM". O(file size).
MapYaml parseMapYaml(const std::string& yaml_path);
/// Same, from a stream holding the YAML text; `yaml_path` names it in messages and relative
/// `image` paths are resolved against its folder (the file need not exist).
MapYaml parseMapYaml(std::istream& in, const std::string& yaml_path);

/// Loads a map_server YAML and its image (parseMapYaml + loadMapImage; the YAML's warnings are
/// kept in the result).
LoadedMap loadMapYaml(const std::string& yaml_path);

/// Loads a bare image with explicit options. Throws std::runtime_error for a missing file or one
/// OpenCV cannot read, std::invalid_argument for bad options. O(pixels).
LoadedMap loadMapImage(const std::string& image_path, const MapImageOptions& options);

/// Loads `path` as a YAML (extension .yaml / .yml) or else as a bare image with `options`.
LoadedMap loadMap(const std::string& path, const MapImageOptions& options = {});

/// Converts an in-memory image (CV_8U or CV_16U, 1, 3 or 4 channels in OpenCV's BGR(A) order) with
/// the rules above. `name` is used in messages. O(pixels).
LoadedMap mapFromImage(const cv::Mat& image, const MapImageOptions& options, const std::string& name = "image");

/// Writes `map` as map_saver does: a trinary PGM (free 254, occupied 0, unknown and scale values
/// 205) named `image_file` beside the YAML, and the YAML (image, resolution, origin, negate 0,
/// occupied_thresh 0.65, free_thresh 0.196, plus `start` if the map has one). Both are written
/// atomically (temporary file renamed). Throws std::runtime_error naming the file on failure.
void saveMapYaml(const LoadedMap& map, const std::string& yaml_path, const std::string& image_file);

}  // namespace hilbert_explorer
