#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) in build-fuzz/ and runs each for
# SECONDS (default 60) on its seed corpus. Crashes are kept in build-fuzz/artifacts/ and
# make the script fail.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
jobs=$(nproc 2>/dev/null || echo 2)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSBCORLA_BUILD_FUZZ=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DSBCORLA_SANITIZE=address,undefined -DSBCORLA_BUILD_TESTS=OFF -DSBCORLA_BUILD_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$jobs" --target fuzz_problem_reader fuzz_solution_reader fuzz_cli
mkdir -p build-fuzz/artifacts
status=0
run() {  # target seeds dict
  local corpus="build-fuzz/corpus/$1"
  mkdir -p "$corpus"
  local extra=()
  [ "$1" = fuzz_solution_reader ] && extra+=(tests/data/conformance/cases)
  # The command prints its answers on stdout: keep them out of the log.
  [ "$1" = fuzz_cli ] && extra+=(-close_fd_mask=1)
  echo "== $1: ${seconds}s =="
  if ! build-fuzz/bin/"$1" "$corpus" "$2" "${extra[@]}" -dict="$3" -max_total_time="$seconds" \
       -max_len=8192 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
       -artifact_prefix=build-fuzz/artifacts/"$1"- 2> build-fuzz/"$1".log; then
    status=1
    echo "$1: FAILED, see build-fuzz/$1.log and build-fuzz/artifacts/" >&2
    tail -40 build-fuzz/"$1".log >&2
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+.*DONE" build-fuzz/"$1".log || true
}
run fuzz_problem_reader fuzz/seeds/team fuzz/problem.dict
run fuzz_solution_reader fuzz/seeds/solution fuzz/solution.dict
run fuzz_cli fuzz/seeds/cli fuzz/cli.dict
exit $status
