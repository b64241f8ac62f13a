#!/usr/bin/env bash
# The README's test command: installs what is missing, builds (warnings as errors) and runs
# every test (labels unit, verification, regression, e2e).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release
ctest --preset release -j "$(nproc)"
