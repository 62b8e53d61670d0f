#!/usr/bin/env bash
# Reproduces the Intel-log mapping table of docs/benchmarks.md: hilbert-map on both held-out splits
# with the baselines (same beams, same split, one run each), then the Google Benchmarks.
# Needs ../shared/data/logs/intel.gfs.log and a Release build in build/ (scripts/demo.sh makes one).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
log="$root/../shared/data/logs/intel.gfs.log"
[[ -f $log ]] || { echo "bench_mapping.sh: $log not found (the shared data set sits beside the project)" >&2; exit 1; }
map="$root/build/apps/hilbert-map"
[[ -x $map ]] || { echo "bench_mapping.sh: build first (scripts/demo.sh or cmake --build build)" >&2; exit 1; }
out="$root/out/bench_mapping"
mkdir -p "$out"
echo "| split | free spacing | BHM update median / p90 (ms) | OctoMap insert median (ms) | log-odds median (ms) | AUC BHM | AUC OctoMap | AUC log-odds |"
echo "|---|---|---|---|---|---|---|---|"
for split in "--holdout-every 10" "--holdout-blocks 0.1"; do
  for fs in 2 1; do
    name=$(echo "$split $fs" | tr -c 'a-z0-9' '_')
    "$map" --carmen "$log" --out "$out/$name" $split --max-range 40 --no-return drop --free-spacing "$fs" \
      --baselines > "$out/$name.json"
    /usr/bin/python3 - "$out/$name.json" "$split" "$fs" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["time_per_scan"]; h = d["held_out"]
print(f"| {sys.argv[2]} | {sys.argv[3]} m | {t['bhm_update']['median_ms']:.3f} / {t['bhm_update']['p90_ms']:.3f} | "
      f"{t['octomap_insert']['median_ms']:.3f} | {t['log_odds_grid']['median_ms']:.3f} | {h['auc_bhm']:.4f} | "
      f"{h['auc_octomap']:.4f} | {h['auc_log_odds_grid']:.4f} |")
PY
  done
done
echo
bench="$root/build/test/bench/bench_bhm"
[[ -x $bench ]] && "$bench" --benchmark_counters_tabular=true
