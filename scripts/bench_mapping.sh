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
# Reported protocol: held-out free points drawn at random along each held-out beam (Hilbert-map
# protocol, --holdout-points random, the default); the stratified one as a check. Times are the
# real-time map's whole per-scan cost (scan -> points + hinge selection + BHM update + fused-map
# refresh) next to OctoMap's insertPointCloud of the same beams at 0.05 m, same run.
# The earlier defaults (0.25 m hinges, gamma 27, cut-off 1e-3, 1 m free spacing), run beside the
# current ones so that the choice of defaults can be checked in the same run.
earlier="--hinge-spacing 0.25 --gamma 27 --kernel-cutoff 0.001"
echo "| split | held-out free points | kernel | free spacing | whole per scan median / p90 (ms) | of which BHM update | OctoMap insert median (ms) | log-odds median (ms) | AUC BHM | AUC fused map | AUC OctoMap | AUC log-odds | CG runs at cap |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
run() {  # split points spacing [kernel options]
  local name
  name=$(echo "$1 $2 $3 ${4:-}" | tr -c 'a-z0-9' '_')
  # shellcheck disable=SC2086  # the split and kernel options are word lists
  "$map" --carmen "$log" --out "$out/$name" $1 --holdout-points "$2" --max-range 40 --no-return drop \
    --free-spacing "$3" ${4:-} --baselines > "$out/$name.json"
  /usr/bin/python3 - "$out/$name.json" "$1" "$2" "$3" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); t = d["time_per_scan"]; h = d["held_out"]; w = t["realtime_map"]["total"]; c = d["config"]
kernel = f"{c['hinge_spacing_m']:g} m / {c['gamma']:g} / {c['kernel_cutoff']:g}"
print(f"| {sys.argv[2]} | {sys.argv[3]} | {kernel} | {sys.argv[4]} m | {w['median_ms']:.3f} / {w['p90_ms']:.3f} | "
      f"{t['bhm_update']['median_ms']:.3f} | {t['octomap_insert']['median_ms']:.3f} | {t['log_odds_grid']['median_ms']:.3f} | "
      f"{h['auc_bhm']:.4f} | {h['auc_fused_map']:.4f} | {h['auc_octomap']:.4f} | {h['auc_log_odds_grid']:.4f} | {d['cg_runs_at_iteration_cap']} |")
PY
}
for split in "--holdout-every 10" "--holdout-blocks 0.1"; do
  for fs in ${HE_FREE_SPACINGS:-2 1.5 1}; do run "$split" random "$fs"; done
  run "$split" random 1 "$earlier"
done
run "--holdout-every 10" stratified 1.5
run "--holdout-every 10" stratified 1 "$earlier"
echo
# The real-time map's modes in lockstep with OctoMap (the anchor), whole Intel log, defaults.
"$root/build/apps/hilbert-realtime-bench" --out "$out/realtime.json" > /dev/null
/usr/bin/python3 - "$out/realtime.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1])); o = d["octomap"]; om = o["insert_point_cloud"]["median_ms"]
print("| mode | whole per scan median / p90 (ms) | first 100 | last 100 | x OctoMap (median) | parts, last 100: points + select + update + refresh | AUC BHM | AUC fused map | total bytes | CG runs at cap |")
print("|---|---|---|---|---|---|---|---|---|---|")
for name in ("hull", "box", "all"):
    m = d["modes"].get(name)
    if not m: continue
    t = m["per_scan_total"]; p = m["per_scan_parts_last_100"]
    f = lambda x: f"{x['median_ms']:.3f}"
    print(f"| {name} | {t['run']['median_ms']:.3f} / {t['run']['p90_ms']:.3f} | {f(t['first_100'])} | {f(t['last_100'])} | "
          f"{t['run']['median_ms'] / om:.2f} | {f(p['scan_to_points'])} + {f(p['select'])} + {f(p['update'])} + {f(p['repredict'])} | "
          f"{m['held_out_auc']['bhm']:.4f} | {m['held_out_auc']['fused_map']:.4f} | {m['memory_end']['total_bytes'] / 1e6:.2f} MB | {m['cg_runs_at_iteration_cap']} |")
print(f"| OctoMap 0.05 m insertPointCloud (same scans, lockstep) | {om:.3f} / {o['insert_point_cloud']['p90_ms']:.3f} | | | 1 | | {o['held_out_auc']:.4f} | | | |")
PY
echo
# The speed target (issue 8): hull mode alone with OctoMap in lockstep, the defaults and the earlier
# defaults, interleaved, ${HE_HULL_RUNS:-5} runs each; the ratio of the whole per-scan medians.
echo "| kernel, free spacing | hull whole per scan median (ms), runs | OctoMap insert median (ms), runs | ratio per run | median ratio | AUC BHM | AUC fused map |"
echo "|---|---|---|---|---|---|---|"
for k in $(seq 1 "${HE_HULL_RUNS:-5}"); do
  "$root/build/apps/hilbert-realtime-bench" --modes hull --out "$out/hull_default_$k.json" > /dev/null
  # shellcheck disable=SC2086
  "$root/build/apps/hilbert-realtime-bench" --modes hull $earlier --free-spacing 1 --out "$out/hull_earlier_$k.json" > /dev/null
done
/usr/bin/python3 - "$out" "${HE_HULL_RUNS:-5}" <<'PY'
import json, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
for tag, name in (("default", "defaults"), ("earlier", "earlier defaults")):
    runs = [json.load(open(f"{out}/hull_{tag}_{k}.json")) for k in range(1, n + 1)]
    c = runs[0]["config"]  # the label from what was run, so it cannot go stale
    label = f"{c['hinge_spacing_m']:g} m / {c['gamma']:g} / {c['kernel_cutoff']:g}, {c['free_sample_spacing_m']:g} m ({name})"
    h = [r["modes"]["hull"]["per_scan_total"]["run"]["median_ms"] for r in runs]
    o = [r["octomap"]["insert_point_cloud"]["median_ms"] for r in runs]
    ratio = [a / b for a, b in zip(h, o)]
    auc = runs[0]["modes"]["hull"]["held_out_auc"]
    print(f"| {label} | {' / '.join(f'{x:.3f}' for x in h)} | {' / '.join(f'{x:.3f}' for x in o)} | "
          f"{' / '.join(f'{x:.3f}' for x in ratio)} | **{statistics.median(ratio):.3f}** | {auc['bhm']:.4f} | {auc['fused_map']:.4f} |")
PY
echo
bench="$root/build/test/bench/bench_bhm"
[[ -x $bench ]] && "$bench" --benchmark_counters_tabular=true
