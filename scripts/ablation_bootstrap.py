#!/usr/bin/env python3
"""Does the Pareto part earn its place? Pareto-MCTS against its one-objective ablations, per map.

Usage: scripts/ablation_bootstrap.py RESULTS.csv [RESULTS.csv ...]
(hilbert-bench results.csv files with pareto-mcts, mcts-entropy and mcts-weighted runs, typically
seeds 1-3 split over several files; they are pooled.)

Per map: the ratio of the seed medians of the path to 95 %, pareto-mcts / ablation (maps where a
run missed 95 % are left out and counted). Over maps: the median ratio and a percentile bootstrap
of it (10,000 resamples of the maps with replacement, fixed seed 1: the same input gives the same
interval). "Better" means the upper end of the 95 % interval is below 1.
"""
import random
import statistics
import sys

from path_ratios import load_runs

ABLATIONS = ("mcts-entropy", "mcts-weighted")
RESAMPLES = 10_000


def main():
    if len(sys.argv) < 2:
        sys.exit("usage: ablation_bootstrap.py RESULTS.csv [RESULTS.csv ...]")
    runs = load_runs(sys.argv[1:])
    maps = sorted({m for m, p in runs if p == "pareto-mcts"})
    print("| Pareto-MCTS over | maps | seeds per map (min) | median ratio | 95 % interval | better |")
    print("|---|---|---|---|---|---|")
    for ablation in ABLATIONS:
        ratios, missed, seeds = [], 0, []
        for m in maps:
            a, b = runs.get((m, "pareto-mcts")), runs.get((m, ablation))
            if not a or not b:
                continue
            if None in a or None in b:
                missed += 1
                continue
            ratios.append(statistics.median(a) / statistics.median(b))
            seeds.append(min(len(a), len(b)))
        if not ratios:
            continue
        rng = random.Random(1)
        boot = sorted(statistics.median(rng.choices(ratios, k=len(ratios))) for _ in range(RESAMPLES))
        lo, hi = boot[int(0.025 * RESAMPLES)], boot[int(0.975 * RESAMPLES) - 1]
        extra = f" (+{missed} with a miss)" if missed else ""
        verdict = "yes" if hi < 1.0 else "no"
        print(f"| {ablation} | {len(ratios)}{extra} | {min(seeds)} | {statistics.median(ratios):.3f} | "
              f"[{lo:.3f}, {hi:.3f}] | {verdict} |")


if __name__ == "__main__":
    main()
