#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the paper's baseline case.
# For now (until the pump simulation lands) this validates the case and prints the resolved
# inputs and derived quantities.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
./build/release/pistongap check cases/zhao2021_baseline.toml
