#!/usr/bin/env bash
# Formatting check (clang-format) and static analysis (clang-tidy, every warning an error)
# over the sources; CI runs it. Usage: scripts/lint.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp' 'fuzz/*.cpp' 'fuzz/*.hpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i $files
else
  clang-format --dry-run -Werror $files
fi
[ -f build/release/compile_commands.json ] || bash scripts/build.sh release
# The compile commands carry GCC's flags; clang does not know some of its warning options.
git ls-files 'src/*.cpp' 'fuzz/entries.cpp' | xargs -P "$(nproc)" -n 4 \
  clang-tidy -p build/release --quiet --extra-arg=-Wno-unknown-warning-option 2>/dev/null
echo "lint: clang-format and clang-tidy clean"
