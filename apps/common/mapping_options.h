#pragma once
// The mapping flags of hilbert-map and hilbert-realtime-bench, written once: the BHM's settings and
// how a scan becomes training points. The flags write straight into the structs given, so the
// defaults shown by --help are theirs (a program that changes a default sets it before the call).
#include <string>

#include <CLI/CLI.hpp>

#include "hilbert_explorer/mapping/sparse_bhm.h"
#include "hilbert_explorer/mapping/training_data.h"

namespace hilbert_explorer {

/// --hinge-spacing --gamma --kernel-cutoff --prior-variance --em-iterations --bias (SparseBhm),
/// --max-range --min-range --free-spacing --near-hit-free-points/-min/-max (ScanToTrainingData),
/// and the two choices kept as text until parsed: --free-points (shifted | stratified) into
/// `free_points`, --no-return (free | drop) into `no_return`.
void addMappingOptions(CLI::App& app, SparseBhm::Config& bhm, ScanToTrainingData::Config& training, std::string& free_points,
                       std::string& no_return);

/// Lays the two text choices onto `training` (free_space_from_no_return, free_point_placement)
/// and validates both structs; throws std::invalid_argument naming the bad value or field.
void applyMappingChoices(const std::string& free_points, const std::string& no_return, SparseBhm::Config& bhm,
                         ScanToTrainingData::Config& training);

}  // namespace hilbert_explorer
