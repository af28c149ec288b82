#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for SECONDS (default
# 60) on its seed corpus. Crashes are kept in BUILD_DIR/artifacts/ and make the script fail.
#   scripts/fuzz.sh [SECONDS] [BUILD_DIR]
# Without BUILD_DIR, build-fuzz/ is configured with coverage of every target. With it, the
# tree must be configured with clang and -DSBCORLA_BUILD_FUZZ=ON already (scripts/test.sh
# builds its sanitizer tree so).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=${2:-build-fuzz}
jobs=$(nproc 2>/dev/null || echo 2)
if [ -z "${2:-}" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$out" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSBCORLA_BUILD_FUZZ=ON \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
    -DSBCORLA_SANITIZE=address,undefined -DSBCORLA_BUILD_TESTS=OFF -DSBCORLA_BUILD_BENCH=OFF >/dev/null
elif ! grep -q "^SBCORLA_BUILD_FUZZ:BOOL=ON" "$out/CMakeCache.txt" 2>/dev/null; then
  echo "fuzz: $out is not configured with -DSBCORLA_BUILD_FUZZ=ON" >&2
  exit 1
fi
cmake --build "$out" -j"$jobs" --target fuzz_problem_reader fuzz_solution_reader fuzz_chunk_import fuzz_online_events fuzz_cli
mkdir -p "$out"/artifacts
status=0
run() {  # target seeds dict
  local corpus="$out/corpus/$1"
  mkdir -p "$corpus"
  local extra=()
  [ "$1" = fuzz_solution_reader ] && extra+=(tests/data/conformance/cases)
  # The command prints its answers on stdout: keep them out of the log.
  [ "$1" = fuzz_cli ] && extra+=(-close_fd_mask=1)
  echo "== $1: ${seconds}s =="
  if ! "$out"/bin/"$1" "$corpus" "$2" "${extra[@]}" -dict="$3" -max_total_time="$seconds" \
       -max_len=8192 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
       -artifact_prefix="$out"/artifacts/"$1"- 2> "$out"/"$1".log; then
    status=1
    echo "$1: FAILED, see $out/$1.log and $out/artifacts/" >&2
    tail -40 "$out"/"$1".log >&2
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+.*DONE" "$out"/"$1".log || true
}
run fuzz_problem_reader fuzz/seeds/team fuzz/problem.dict
run fuzz_solution_reader fuzz/seeds/solution fuzz/solution.dict
run fuzz_chunk_import fuzz/seeds/chunks fuzz/chunks.dict
run fuzz_online_events fuzz/seeds/online fuzz/online.dict
run fuzz_cli fuzz/seeds/cli fuzz/cli.dict
exit $status
