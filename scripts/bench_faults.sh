#!/usr/bin/env bash
# The fault table of docs/benchmarks.md ("Soak and faults"): one hilbert-explore mission per fault
# on data/maps/rooms.yaml to 90 % coverage, seed 1, 300 MCTS iterations per plan and no
# wall-clock cap (deterministic runs), for Pareto-MCTS and nearest frontier.
#   scripts/bench_faults.sh [OUT_DIR]        (default out/bench_faults; prints the Markdown table)
set -euo pipefail
source "$(dirname "$0")/common.sh"
out=${1:-$HE_ROOT/out/bench_faults}
explore="$HE_ROOT/build/apps/hilbert-explore"
[[ -x $explore ]] || { echo "bench_faults.sh: build first (scripts/demo.sh)" >&2; exit 1; }
mkdir -p "$out"
printf "mcts.max_plan_s: 0\nmcts.iterations: 300\n" > "$out/base.yaml"
printf "mcts.max_plan_s: 0\nmcts.iterations: 300\nfaults.obstacle_ahead_m: 0.8\n" > "$out/obstacles.yaml"
obstacles="--unmapped-obstacles 3 --obstacle-at 2 --obstacle-every 3 --obstacle-size 0.3"
all="--dropout 0.2 --noise 0.02 --nan-ranges 0.1 --beam-count-change-every 5 --late-scans 0.1 --pose-jitter 0.01 --heading-jitter 0.005 --unmapped-obstacles 2 --obstacle-at 2 --obstacle-every 3 --obstacle-size 0.3"
rows=(
  "none|base|"
  "\`--dropout 0.5\`|base|--dropout 0.5"
  "\`--noise 0.05\`|base|--noise 0.05"
  "\`--nan-ranges 0.25\`|base|--nan-ranges 0.25"
  "\`--beam-count-change-every 3\`|base|--beam-count-change-every 3"
  "\`--late-scans 0.3\`|base|--late-scans 0.3"
  "\`--pose-jitter 0.02 --heading-jitter 0.01\`|base|--pose-jitter 0.02 --heading-jitter 0.01"
  "the same, \`--jitter-correlation 2\`|base|--pose-jitter 0.02 --heading-jitter 0.01 --jitter-correlation 2"
  "\`$obstacles\`, \`faults.obstacle_ahead_m: 0.8\`|obstacles|$obstacles"
  "all at once: dropout 0.2, noise 0.02, NaN 0.1, half beams every 5th, late 0.1, jitter 0.01 m / 0.005 rad, 2 obstacles 0.8 m ahead|obstacles|$all"
)
echo "| fault | planner | coverage | time s | collisions | min clearance m | invalid beams seen | scans out of order seen | half-beam scans injected / seen | obstacles | paths blocked | recoveries |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
k=0
for row in "${rows[@]}"; do
  IFS='|' read -r label cfg opts <<<"$row"
  for planner in pareto-mcts nearest-frontier; do
    dir="$out/$k-$planner"
    # shellcheck disable=SC2086  # the options are words
    "$explore" --map "$HE_ROOT/data/maps/rooms.yaml" --out "$dir" --seed 1 --planner "$planner" \
      --coverage-target 0.9 --max-time 400 --config "$out/$cfg.yaml" $opts --quiet --snapshot-every 0 >/dev/null
    python3 - "$dir/summary.json" "$label" "$planner" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); f = s["faults"]; seen = f["seen"]; inj = f["injected"]
cov = f"{s['final_coverage']:.3f}" + ("" if s["stop_reason"] == "coverage_target" else f" ({s['stop_reason']})")
print(f"| {sys.argv[2]} | {sys.argv[3]} | {cov} | {s['time_s']:.1f} | {s['collisions']} | {seen['min_clearance_m']:.3f} "
      f"| {seen['beams_invalid']} | {seen['scans_out_of_order']} | {inj['scans_other_beam_count']} / {seen['scans_other_beam_count']} "
      f"| {len(inj['obstacles'])} | {seen['paths_blocked']} | {seen['recoveries']} |")
PY
  done
  k=$((k + 1))
done
