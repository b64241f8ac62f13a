#!/usr/bin/env bash
# Formatting check (clang-format) and static analysis (clang-tidy) over the sources.
# Usage: scripts/lint.sh [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i $files
else
  clang-format --dry-run -Werror $files
fi
[ -f build/release/compile_commands.json ] || bash scripts/build.sh release
clang-tidy -p build/release --quiet $(git ls-files 'src/*.cpp') 2>/dev/null
