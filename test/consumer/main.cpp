// Links the installed library and uses it end to end; exits non-zero if anything is off.
#include <hilbert_explorer/types.h>
#include <hilbert_explorer/version.h>

#include <cstdio>

int main() {
  hilbert_explorer::LaserScan scan;
  scan.range_max_m = 10.0;
  scan.ranges_m = {1.0, 10.0};
  const bool ok = !scan.isNoReturn(0) && scan.isNoReturn(1);
  std::printf("consumer: hilbert_explorer %s %s\n", hilbert_explorer::versionString(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
