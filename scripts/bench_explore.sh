#!/usr/bin/env bash
# Reproduces the exploration tables of docs/benchmarks.md (section "Exploration") and the pictures
# of docs/explore.md. Needs a Release build in build/ (scripts/demo.sh makes one) and, for the
# dungeon and "other" maps, the shared data set beside the project (../shared/data).
#   scripts/bench_explore.sh [dungeon] [noise] [ablation] [other] [real] [images]     (default: all)
#     dungeon  every planner on the 30 dungeon maps, noise-free laser        -> out/bench_explore/dungeon/
#     noise    the same with 0.03 m range noise and 5 % beam dropout         -> out/bench_explore/dungeon_noise/
#     ablation Pareto-MCTS with the frontier-dynamics memory off (decay 0: the last scan only) and
#              without tree reuse, on the 30 dungeon maps                   -> out/bench_explore/ablation_*/
#     other    Pareto-MCTS on willow, hospital_section and cave              -> out/bench_explore/other/
#     real     every planner on the realistic set (data/benchmarks/realistic.yaml), seeds 1-3 for the
#              tree planners (one seed for the frontier planners, which draw nothing at random),
#              noise-free and with noise; no wall-clock cap per plan   -> out/bench_explore/real{,_noise}/
#              (HE_REAL_SEEDS: seeds per run, default 3)
#     images   the office run's final figure and the fork decision            -> docs/images/
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bench="$root/build/apps/hilbert-bench"
explore="$root/build/apps/hilbert-explore"
[[ -x $bench && -x $explore ]] || { echo "bench_explore.sh: build first (scripts/demo.sh)" >&2; exit 1; }
shared="$root/../shared/data/maps"
out="$root/out/bench_explore"
mkdir -p "$out"
planners=pareto-mcts,nearest-frontier,explore-lite,frontier-tour,greedy-info,mcts-entropy,mcts-weighted
stages=("$@")
[[ ${#stages[@]} -gt 0 ]] || stages=(dungeon noise ablation other real images)
need_shared() { [[ -d $shared ]] || { echo "bench_explore.sh: $shared not found" >&2; exit 1; }; }
for stage in "${stages[@]}"; do
  case $stage in
    dungeon)
      need_shared
      "$bench" --maps "$shared/dungeon" --planners "$planners" --out "$out/dungeon" --title "dungeon, noise-free"
      cat "$out/dungeon/table.md"
      "$root/scripts/explore_table.py" "$out/dungeon" ;;
    noise)
      need_shared
      "$bench" --maps "$shared/dungeon" --planners "$planners" --noise 0.03 --dropout 0.05 \
        --out "$out/dungeon_noise" --title "dungeon, 0.03 m noise, 5 % dropout"
      cat "$out/dungeon_noise/table.md"
      "$root/scripts/explore_table.py" "$out/dungeon_noise" ;;
    ablation)
      need_shared
      # HE_ABLATIONS: which ones (default both).
      for a in "fd_memory_off:explorer.fd_memory_decay_per_scan: 0" "no_tree_reuse:mcts.reuse_tree: false"; do
        [[ " ${HE_ABLATIONS:-fd_memory_off no_tree_reuse} " == *" ${a%%:*} "* ]] || continue
        name=${a%%:*}
        mkdir -p "$out/ablation_$name"
        echo "${a#*:}" > "$out/ablation_$name.yaml"
        "$bench" --maps "$shared/dungeon" --planners pareto-mcts --config "$out/ablation_$name.yaml" \
          --out "$out/ablation_$name" --title "pareto-mcts, $name"
        cat "$out/ablation_$name/table.md"
      done ;;
    other)
      need_shared
      # Bare images: the MANIFEST's world sizes give the resolution; starts are free cells inside.
      run() {  # name image resolution start
        local start=()
        [[ -n $4 ]] && start=(--start "$4")
        "$explore" --map "$shared/other/$2" --resolution "$3" "${start[@]}" --max-time 7200 --out "$out/other/$1" --quiet >/dev/null
        /usr/bin/python3 - "$out/other/$1/summary.json" "$1" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
f = lambda v: "" if v is None else f"{v:.1f}"
print(f"| {sys.argv[2]} | {s['explorable_m2']:.0f} | {100 * s['final_coverage']:.1f} | {f(s.get('path_m_90'))} | "
      f"{f(s.get('path_m_95'))} | {f(s.get('path_m_99'))} | {s['collisions']} | {s['cycle_ms_median']:.1f} / {s['cycle_ms_p90']:.1f} | {s['stop_reason']} |")
PY
      }
      echo "| map | explorable m^2 | final coverage % | path to 90 % (m) | path to 95 % (m) | path to 99 % (m) | collisions | cycle ms median / p90 | stop |"
      echo "|---|---|---|---|---|---|---|---|---|"
      run willow willow-full.pgm 0.1 20,30 > "$out/other_willow.md" &
      run hospital_section hospital_section.png 0.0368 "" > "$out/other_hospital_section.md" &
      run cave cave.png 0.032 4,4 > "$out/other_cave.md" &
      wait
      cat "$out/other_willow.md" "$out/other_hospital_section.md" "$out/other_cave.md" ;;
    real)
      need_shared
      # Campaigns run with mcts.max_plan_s: 0: the trees' plans do not depend on the machine's load.
      mkdir -p "$out"
      echo "mcts.max_plan_s: 0" > "$out/real.yaml"
      list="$root/data/benchmarks/realistic.yaml"
      seeds=${HE_REAL_SEEDS:-3}
      trees=pareto-mcts,mcts-entropy,mcts-weighted
      frontier=nearest-frontier,explore-lite,frontier-tour,greedy-info
      "$bench" --map-list "$list" --planners "$trees" --seeds "$seeds" --config "$out/real.yaml" --max-time 3600 \
        --out "$out/real/trees" --title "realistic, noise-free, tree planners"
      "$bench" --map-list "$list" --planners "$frontier" --seeds 1 --config "$out/real.yaml" --max-time 3600 \
        --out "$out/real/frontier" --title "realistic, noise-free, frontier planners"
      "$bench" --collect "$out/real" --out "$out/real" --title "realistic, noise-free"
      "$bench" --map-list "$list" --planners "$trees,$frontier" --seeds "$seeds" --noise 0.03 --dropout 0.05 \
        --config "$out/real.yaml" --max-time 3600 --out "$out/real_noise" --title "realistic, 0.03 m noise, 5 % dropout"
      "$root/scripts/real_table.py" "$out/real" "$out/real_noise" ;;
    images)
      "$explore" --map "$root/data/maps/office.yaml" --out "$out/office" --quiet
      cp "$out/office/final.png" "$root/docs/images/explore_office_final.png"
      for p in pareto-mcts nearest-frontier; do
        "$explore" --map "$root/data/maps/fork.yaml" --planner "$p" --max-time 30 --out "$out/fork_$p" --quiet
        cp "$out/fork_$p/final.png" "$root/docs/images/fork_$p.png"
      done
      [[ -f $out/dungeon/coverage.png ]] && cp "$out/dungeon/coverage.png" "$root/docs/images/dungeon_coverage.png"
      echo "bench_explore.sh: pictures in docs/images/" ;;
    *) echo "bench_explore.sh: unknown stage '$stage' (dungeon, noise, ablation, other, real, images)" >&2; exit 1 ;;
  esac
done
