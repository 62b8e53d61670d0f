# hilbert-soak's settings for the documented soak (docs/benchmarks.md, "Soak"): the defaults, but no
# wall-clock cap on a Pareto-MCTS plan, so that every round of `--same-seed` is the same mission
# whatever the machine's load (with the cap, a loaded core finishes fewer iterations per plan).
mcts:
  max_plan_s: 0
