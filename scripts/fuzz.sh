#!/usr/bin/env bash
# Fuzzes the parsers with libFuzzer under ASan + UBSan (docs/reliability.md).
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET ...]
# TARGET is case, pose, sweep, table, set or units (default: all); SECONDS defaults to 20
# (CI runs 10: 6 targets x 10 s = 1 minute). The seed corpus is fuzz/seeds/<target> plus the
# shipped files of cases/; what a run adds to the corpus stays in build/fuzz/corpus/<target>
# (a later run continues from it). A crash, a timeout (10 s per input) or memory above
# 2 GB stops that target, leaves the input in build/fuzz/artifacts/<target>/ and fails the
# script: copy the input into fuzz/regressions/<target>/ once fixed, where the corpus test
# (FuzzCorpus.*) keeps replaying it. A summary line per target gives inputs tried,
# corpus size and outcome.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(case pose sweep table set units)
bash scripts/setup.sh
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
status=0
for t in "${targets[@]}"; do
  corpus=build/fuzz/corpus/$t
  artifacts=build/fuzz/artifacts/$t
  mkdir -p "$corpus" "$artifacts"
  # Seed folders that exist (git keeps no empty folder: case, pose and sweep are seeded
  # from cases/ below).
  seeds=()
  for d in fuzz/seeds/$t fuzz/regressions/$t; do
    [ -d "$d" ] && seeds+=("$d")
  done
  case $t in
    case) cp cases/zhao2021_*.toml "$corpus"/ 2>/dev/null || true ;;
    pose) cp cases/example_pose.toml "$corpus"/ ;;
    sweep) cp cases/zhao2021_tilt.toml cases/zhao2021_cylinder_length.toml "$corpus"/ ;;
  esac
  log=build/fuzz/$t.log
  set +e
  "./build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    "$corpus" ${seeds[@]+"${seeds[@]}"} >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  size=$(ls "$corpus" | wc -l)
  crashes=$(ls "$artifacts" | grep -c '^crash-' || true)
  hangs=$(ls "$artifacts" | grep -c '^timeout-' || true)
  ooms=$(ls "$artifacts" | grep -c '^oom-' || true)
  echo "fuzz $t: ${seconds} s, ${runs:-0} inputs, corpus $size, crashes $crashes, timeouts $hangs, out-of-memory $ooms (exit $rc)"
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "fuzz $t: failed; the last lines of $log:"
    tail -n 30 "$log"
  fi
done
exit $status
