#!/usr/bin/env bash
# Installs what is missing, builds (Release, build/) and runs the main job, writing pictures and a
# summary to out/. Until the exploration loop exists, the main job maps the project's own synthetic
# laser log (data/logs/office_sim.log) with the Bayesian Hilbert Map.
set -euo pipefail
source "$(dirname "$0")/common.sh"
"$HE_ROOT/scripts/install_deps.sh"
he_build "$HE_ROOT/build" -DCMAKE_BUILD_TYPE=Release -DHE_BUILD_TESTS=OFF -DHE_BUILD_BENCHMARKS=OFF
mkdir -p "$HE_ROOT/out"
"$HE_ROOT/build/apps/hilbert-map" --carmen "$HE_ROOT/data/logs/office_sim.log" --max-range 8 \
  --out "$HE_ROOT/out/demo" --holdout-every 10 --baselines
echo "demo: pictures and summary.json in out/demo/"
