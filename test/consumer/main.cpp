// Links the installed library and uses it end to end; exits non-zero if anything is off.
#include <hilbert_explorer/mapping/baselines.h>
#include <hilbert_explorer/mapping/sparse_bhm.h>
#include <hilbert_explorer/version.h>

#include <cstdio>

int main() {
  namespace he = hilbert_explorer;
  he::LaserScan scan;
  scan.angle_min_rad = -1.0;
  scan.angle_increment_rad = 0.01;
  scan.range_max_m = 10.0;
  scan.ranges_m.assign(200, 3.0);
  he::SparseBhm map;
  const he::ScanToTrainingData to_points;
  for (int k = 0; k < 3; ++k) map.update(to_points(scan).points);
  he::OctoMapBaseline octo;  // also links OctoMap through the package config
  octo.insert(to_points.usableBeams(scan));
  const double p_free = map.predict(1.5, 0.0).p_occupied, p_wall = map.predict(3.0, 0.0).p_occupied;
  const bool ok = p_free < 0.5 && p_wall > 0.5 && octo.numLeafNodes() > 0;
  std::printf("consumer: hilbert_explorer %s: p(1.5, 0) = %.3f, p(3, 0) = %.3f: %s\n", he::versionString(), p_free,
              p_wall, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
