#pragma once
/// \file map_list.h
/// A benchmark set of maps in one YAML file: each map's path, the resolution of a bare image and
/// the start, so every tool runs a map the same way (hilbert-bench --map-list; the project's
/// realistic set is data/benchmarks/realistic.yaml).
///
/// ```yaml
/// root: ../../../shared/data/maps   # optional; relative to the file's folder (default: the folder)
/// maps:
///   - name: willow                  # unique; names the runs (default: the map's file stem)
///     map: other/willow-full.pgm    # relative to root (or absolute); YAML or image
///     resolution_m: 0.1             # bare images only: metres per pixel (> 0)
///     start: [20.0, 30.0]           # optional [x, y] or [x, y, theta], map frame
/// ```
/// Errors are one-line std::runtime_error naming the file, the entry and the problem (a missing
/// key, a duplicate name, a bad number); the map files themselves are not opened here.
#include <optional>
#include <string>
#include <vector>

#include "hilbert_explorer/types.h"

namespace hilbert_explorer {

struct MapListEntry {
  std::string name;
  std::string path;                   ///< resolved against the root
  std::optional<double> resolution_m; ///< for bare images
  std::optional<Pose2> start;
};

/// Reads a map list. `root_override`, when not empty, replaces the file's `root`.
std::vector<MapListEntry> loadMapList(const std::string& path, const std::string& root_override = "");

}  // namespace hilbert_explorer
