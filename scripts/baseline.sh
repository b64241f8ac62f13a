#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the paper's baseline
# case (Zhao et al. 2021, MODEL.md §10) until the revolution is periodic, writing the time
# series, summary and field snapshots to results/baseline. Extra arguments are passed to
# `pistongap run` (e.g. --set film.elements_axial=20).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
./build/release/pistongap run cases/zhao2021_baseline.toml --out results/baseline "$@"
