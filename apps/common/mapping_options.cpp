#include "mapping_options.h"

namespace hilbert_explorer {

void addMappingOptions(CLI::App& app, SparseBhm::Config& bhm, ScanToTrainingData::Config& training, std::string& free_points,
                       std::string& no_return) {
  app.add_option("--hinge-spacing", bhm.hinge_spacing_m, "BHM hinge lattice spacing, m")->capture_default_str();
  app.add_option("--gamma", bhm.gamma, "BHM RBF precision, 1/m^2")->capture_default_str();
  app.add_option("--kernel-cutoff", bhm.kernel_cutoff, "BHM kernel truncation threshold")->capture_default_str();
  app.add_option("--prior-variance", bhm.prior_variance, "BHM initial weight variance")->capture_default_str();
  app.add_option("--em-iterations", bhm.em_iterations, "BHM EM iterations per scan")->capture_default_str();
  app.add_option("--bias", bhm.use_bias, "BHM: learn a global bias weight (true/false)")->capture_default_str();
  app.add_option("--max-range", training.max_range_m, "usable beam range, m")->capture_default_str();
  app.add_option("--min-range", training.min_range_m, "minimum beam range, m")->capture_default_str();
  app.add_option("--free-spacing", training.free_sample_spacing_m, "one free training point per this much beam, m")
      ->capture_default_str();
  app.add_option("--near-hit-free-points", training.near_hit_free_points,
                 "extra free training points per hit, just in front of it (0: none)")
      ->capture_default_str();
  app.add_option("--near-hit-free-min", training.near_hit_free_min_m, "nearest a near-hit free point lies to the hit, m")
      ->capture_default_str();
  app.add_option("--near-hit-free-max", training.near_hit_free_max_m, "farthest a near-hit free point lies from the hit, m")
      ->capture_default_str();
  app.add_option("--free-points", free_points,
                 "where a beam's free training points lie: 'shifted' (even comb, random offset per beam) or "
                 "'stratified' (strata centres)")
      ->check(CLI::IsMember({"shifted", "stratified"}))
      ->capture_default_str();
  app.add_option("--no-return", no_return, "beams beyond --max-range: 'free' (free space up to it) or 'drop' (the Intel protocol)")
      ->check(CLI::IsMember({"free", "drop"}))
      ->capture_default_str();
}

void applyMappingChoices(const std::string& free_points, const std::string& no_return, SparseBhm::Config& bhm,
                         ScanToTrainingData::Config& training) {
  training.free_space_from_no_return = no_return == "free";
  training.free_point_placement = parseFreePointPlacement(free_points);
  training.validate();
  bhm.validate();
}

}  // namespace hilbert_explorer
