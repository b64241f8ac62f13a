#!/usr/bin/env bash
# Formatting check (clang-format) and static analysis (clang-tidy, every warning an error)
# over the sources. Usage:
#   scripts/lint.sh              every file (about 15 min on 2 cores; run before each stop)
#   scripts/lint.sh --since REV  clang-format on every file, clang-tidy on the sources
#                                changed since REV (a changed header brings every source of
#                                its folder); CI runs this with the commit of the last full
#                                lint, recorded in .ci/lint-base
#   scripts/lint.sh --fix        clang-format -i every file
set -euo pipefail
cd "$(dirname "$0")/.."
files=$(git ls-files 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp' 'fuzz/*.cpp' 'fuzz/*.hpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i $files
  exit 0
fi
clang-format --dry-run -Werror $files
tidy=$(git ls-files 'src/*.cpp' 'fuzz/entries.cpp')
base=""
if [ "${1:-}" = "--since" ]; then base="${2:?--since needs a revision}"; fi
if [ -n "$base" ] && ! git cat-file -e "${base}^{commit}" 2>/dev/null; then
  # A shallow clone without the base: lint everything.
  echo "lint: $base is not in this clone; clang-tidy on every source"
elif [ -n "$base" ]; then
  changed=$(git diff --name-only "$base" -- src fuzz/entries.cpp)
  dirs=$( { printf '%s\n' $changed | grep -E '\.(hpp|in)$' || true; } | xargs -r -n 1 dirname |
         sort -u)
  tidy=$( { printf '%s\n' $changed | grep -E '\.cpp$' || true;
            for d in $dirs; do git ls-files "$d/*.cpp"; done; } | sort -u |
          while read -r f; do [ -f "$f" ] && echo "$f"; done)
  echo "lint: clang-tidy on $(printf '%s\n' $tidy | grep -c . || true) source(s) changed since $base"
fi
[ -f build/release/compile_commands.json ] || bash scripts/build.sh release
# The compile commands carry GCC's flags; clang does not know some of its warning options.
if [ -n "$tidy" ]; then
  printf '%s\n' $tidy | xargs -P "$(nproc)" -n 4 \
    clang-tidy -p build/release --quiet --extra-arg=-Wno-unknown-warning-option 2>/dev/null
fi
echo "lint: clang-format and clang-tidy clean"
