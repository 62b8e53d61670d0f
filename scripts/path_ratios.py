#!/usr/bin/env python3
"""Per-map ratios of Pareto-MCTS's path to 95 % to every other planner's (docs/benchmarks.md).

Usage: scripts/path_ratios.py RESULTS.csv [RESULTS.csv ...]
(hilbert-bench results.csv files; several are pooled, e.g. a campaign run in parts.)

Per map and planner: the median over the seeds of the path to 95 %. A map where either planner
missed 95 % in some run is left out of that planner's row and counted beside it (a miss is a
miss, not a long path). Per planner: the geometric mean and the median of the per-map ratios
pareto-mcts / planner, and on how many maps Pareto-MCTS is shorter. Last, the efficiency issue's
row: over the best (shortest) of nearest-frontier, explore-lite and frontier-tour on each map
(those of the three that reached 95 % in every run there; the ones that were run).
"""
import collections
import csv
import math
import statistics
import sys

BASELINES = ("nearest-frontier", "explore-lite", "frontier-tour")


def load_runs(names):
    """{(map, planner): [path to 95 % per run, None where the run missed 95 %]} of results.csv files."""
    runs = collections.defaultdict(list)
    for name in names:
        with open(name, newline="") as f:
            for r in csv.DictReader(f):
                runs[(r["map"], r["planner"])].append(float(r["path_m_95"]) if r["path_m_95"] else None)
    return runs


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: path_ratios.py RESULTS.csv [RESULTS.csv ...]")
    runs = load_runs(sys.argv[1:])
    maps = sorted({m for m, _ in runs})
    planners = sorted({p for _, p in runs} - {"pareto-mcts"})

    def median(m, p):
        v = runs.get((m, p))
        return None if not v or None in v else statistics.median(v)

    print("| Pareto-MCTS over | maps | geometric mean | median | Pareto-MCTS shorter on |")
    print("|---|---|---|---|---|")
    for p in planners:
        ratios, missed = [], 0
        for m in maps:
            if (m, p) not in runs or (m, "pareto-mcts") not in runs:
                continue  # not run on this map
            a, b = median(m, "pareto-mcts"), median(m, p)
            if a is None or b is None:
                missed += 1
                continue
            ratios.append(a / b)
        if not ratios:
            continue
        geo = math.exp(sum(math.log(x) for x in ratios) / len(ratios))
        shorter = sum(x < 1.0 for x in ratios)
        extra = f" (+{missed} with a miss)" if missed else ""
        print(f"| {p} | {len(ratios)}{extra} | {geo:.3f} | {statistics.median(ratios):.3f} | {shorter} / {len(ratios)} |")
    best = []
    for m in maps:
        a = median(m, "pareto-mcts") if (m, "pareto-mcts") in runs else None
        b = [median(m, p) for p in BASELINES if (m, p) in runs]
        b = [x for x in b if x is not None]
        if a is not None and b:
            best.append(a / min(b))
    if best:
        geo = math.exp(sum(math.log(x) for x in best) / len(best))
        shorter = sum(x < 1.0 for x in best)
        print(f"| the best of {', '.join(BASELINES)} | {len(best)} | {geo:.3f} | {statistics.median(best):.3f} | "
              f"{shorter} / {len(best)} |")


if __name__ == "__main__":
    main()
