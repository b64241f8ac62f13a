#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, runs the paper's baseline
# case (Zhao et al. 2021, docs/model.md §10) until the revolution is periodic, and draws the
# paper's figures and the run report. Results: results/baseline (timeseries.csv,
# summary.json, snapshots/, figures/, report.md, report.html). Extra arguments are passed to
# `pistongap run` (e.g. --set film.elements_axial=20).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
status=0
./build/release/pistongap run cases/zhao2021_baseline.toml --out results/baseline --overwrite "$@" || status=$?
# A failed or non-periodic run keeps what it computed; plot that too, then report the failure.
if [[ -f results/baseline/summary.json ]]; then
  ./build/release/pistongap plot results/baseline --quiet
  echo "figures in results/baseline/figures, report in results/baseline/report.md"
fi
exit "$status"
