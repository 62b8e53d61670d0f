#!/usr/bin/env python3
"""Per-map table of hilbert-bench runs on the realistic set (docs/benchmarks.md, "Realistic maps").

Usage: scripts/real_table.py DIR [DIR ...]   (each DIR holds runs, possibly in sub-folders, with a
summary.json each; typically out/bench_explore/real and out/bench_explore/real_noise)

Per map, planner and noise setting: the runs, how many reached 95 %, the least final coverage, the
median path to 95 % over the runs that reached it, collision events, contact time, and the stop
reasons. Then, per noise setting, the targets of the real-buildings issue: every run of
pareto-mcts, nearest-frontier and explore-lite at >= 95 % with zero collisions, and the geometric
mean over the maps of pareto-mcts's median path to 95 % over nearest frontier's.
"""
import collections
import json
import math
import pathlib
import statistics
import sys

TARGET_PLANNERS = ("pareto-mcts", "nearest-frontier")
OWN_STOP_PLANNERS = ("explore-lite",)  # may stop early, "no_frontiers", as the original does


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: real_table.py DIR [DIR ...]")
    runs = collections.defaultdict(list)
    for d in sys.argv[1:]:
        for path in sorted(pathlib.Path(d).rglob("summary.json")):
            s = json.load(open(path))
            noise = "noise" if s.get("noise_stddev_m", 0) > 0 or s.get("dropout_probability", 0) > 0 else "noise-free"
            runs[(s["map"], s["planner"], noise)].append(s)
    if not runs:
        sys.exit("real_table.py: no summary.json found")
    print("| map | planner | laser | runs | reaching 95 % | least coverage % | path to 95 % (m) | collisions | contact s | stops |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (m, p, n), rs in sorted(runs.items()):
        p95 = [r["path_m_95"] for r in rs if r.get("path_m_95") is not None]
        stops = collections.Counter(r["stop_reason"] for r in rs)
        med = f"{statistics.median(p95):.1f}" if p95 else "-"
        print(f"| {m} | {p} | {n} | {len(rs)} | {len(p95)} | {100 * min(r['final_coverage'] for r in rs):.1f} | {med} "
              f"| {sum(r['collisions'] for r in rs)} | {sum(r.get('contact_time_s', 0.0) for r in rs):.1f} "
              f"| {', '.join(f'{k} {v}' for k, v in sorted(stops.items()))} |")
    print()
    for n in ("noise-free", "noise"):
        keys = [k for k in runs if k[2] == n]
        if not keys:
            continue
        bad = [(m, p, r["seed"], round(100 * r["final_coverage"], 1), r["collisions"]) for (m, p, nn), rs in runs.items()
               if nn == n and p in TARGET_PLANNERS for r in rs if r["final_coverage"] < 0.95 or r["collisions"] > 0]
        total = sum(len(rs) for (m, p, nn), rs in runs.items() if nn == n and p in TARGET_PLANNERS)
        print(f"{n}: {total - len(bad)} of {total} runs of {', '.join(TARGET_PLANNERS)} at >= 95 % with 0 collisions"
              + (f"; not: {bad}" if bad else ""))
        own = [r for (m, p, nn), rs in runs.items() if nn == n and p in OWN_STOP_PLANNERS for r in rs]
        if own:
            early = [r for r in own if r["final_coverage"] < 0.95]
            wrong = [(r["map"], r["seed"], r["stop_reason"]) for r in early if r["stop_reason"] != "no_frontiers"]
            print(f"{n}: {', '.join(OWN_STOP_PLANNERS)}: {len(own) - len(early)} of {len(own)} runs at >= 95 %, "
                  f"{len(early)} stopped early ({len(early) - len(wrong)} 'no_frontiers', its own stop), "
                  f"{sum(r['collisions'] for r in own)} collisions" + (f"; other stops: {wrong}" if wrong else ""))
        ratios = []
        for m in sorted({k[0] for k in keys}):
            a = [r["path_m_95"] for r in runs.get((m, "pareto-mcts", n), []) if r.get("path_m_95") is not None]
            b = [r["path_m_95"] for r in runs.get((m, "nearest-frontier", n), []) if r.get("path_m_95") is not None]
            if a and b:
                ratios.append((m, statistics.median(a) / statistics.median(b)))
        if ratios:
            gm = math.exp(sum(math.log(r) for _, r in ratios) / len(ratios))
            print(f"{n}: pareto-mcts / nearest-frontier, median path to 95 %: "
                  + ", ".join(f"{m} {r:.2f}" for m, r in ratios) + f"; geometric mean {gm:.3f}")


if __name__ == "__main__":
    main()
