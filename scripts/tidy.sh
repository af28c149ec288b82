#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy, warnings as errors) over the library, the command, the
# benchmarks and the Python module, with the compile commands of build/ (scripts/setup.sh makes it).
#   scripts/tidy.sh [BUILD_DIR (default build)]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
jobs=$(nproc 2>/dev/null || echo 2)
runner=$(command -v run-clang-tidy-14 || command -v run-clang-tidy || true)
[ -n "$runner" ] || { echo "tidy: run-clang-tidy not found (apt-get install clang-tidy)" >&2; exit 1; }
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json (run scripts/setup.sh)" >&2; exit 1; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! "$runner" -p "$build" -quiet -j "$jobs" "$(pwd)/(src|apps|bench|python/src)/.*\.cpp$" >"$log" 2>&1 \
   || grep -q "error:" "$log"; then
  grep -E "error:|note:" "$log" | sed 's/\x1b\[[0-9;]*m//g' | sort -u | head -100 >&2
  echo "tidy: clang-tidy found problems (above)" >&2
  exit 1
fi
echo "tidy: clang-tidy clean on $(grep -c '"file"' "$build/compile_commands.json") compile commands' sources of src/, apps/, bench/, python/src/"
