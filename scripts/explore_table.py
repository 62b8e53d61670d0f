#!/usr/bin/env python3
"""Per-difficulty table of a hilbert-bench run on the dungeon maps (docs/benchmarks.md).

Usage: scripts/explore_table.py OUT_DIR   (OUT_DIR holds results.csv and runs/*/summary.json)

Per planner: maps reaching 95 %, the median path to 95 % over all maps and per difficulty (the map
name's prefix: easy_, medium_, complex_), the median path to 99 %, collisions, the median over the
runs of each run's median cycle CPU time (and the median of the runs' p90s), and the median of the
runs' median plan time. Path medians are over the runs that reached the level.
"""
import csv
import json
import pathlib
import statistics
import sys


def percentile(values, q):
    v = sorted(values)
    if not v:
        return float("nan")
    k = (len(v) - 1) * q
    lo, hi = int(k), min(int(k) + 1, len(v) - 1)
    return v[lo] + (v[hi] - v[lo]) * (k - lo)


def med(values):
    return statistics.median(values) if values else float("nan")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: explore_table.py OUT_DIR")
    out = pathlib.Path(sys.argv[1])
    rows = list(csv.DictReader(open(out / "results.csv")))
    if not rows:
        sys.exit(f"explore_table.py: {out / 'results.csv'} has no runs")
    summaries = {}
    for path in (out / "runs").glob("*/summary.json"):
        s = json.load(open(path))
        summaries[(s["map"], s["planner"], int(s["seed"]))] = s
    print("| planner | reaching 95 % | path to 95 %: all | easy | medium | complex | path to 99 % | collisions "
          "| cycle CPU ms median (median of run p90s) | plan ms median |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for planner in sorted({r["planner"] for r in rows}):
        runs = [r for r in rows if r["planner"] == planner]
        p95 = [float(r["path_m_95"]) for r in runs if r["path_m_95"]]
        by = {d: [float(r["path_m_95"]) for r in runs if r["path_m_95"] and r["map"].startswith(d + "_")]
              for d in ("easy", "medium", "complex")}
        p99 = [float(r["path_m_99"]) for r in runs if r["path_m_99"]]
        coll = sum(int(r["collisions"]) for r in runs)
        sums = [summaries.get((r["map"], planner, int(r["seed"]))) for r in runs]
        sums = [s for s in sums if s]
        cpu = [s["cycle_cpu_ms_median"] for s in sums if s.get("cycle_cpu_ms_median") is not None]
        cpu90 = [s["cycle_cpu_ms_p90"] for s in sums if s.get("cycle_cpu_ms_p90") is not None]
        plan = [s["plan_ms_median"] for s in sums if s.get("plan_ms_median") is not None]
        print(f"| {planner} | {len(p95)} / {len(runs)} | {med(p95):.1f} | {med(by['easy']):.1f} | {med(by['medium']):.1f} "
              f"| {med(by['complex']):.1f} | {med(p99):.1f} ({len(p99)} runs) | {coll} "
              f"| {med(cpu):.1f} ({med(cpu90):.1f}) | {med(plan):.1f} |")


if __name__ == "__main__":
    main()
