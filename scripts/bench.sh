#!/usr/bin/env bash
# Builds and runs the benchmarks, writing CSV to out/bench/:
#   out/bench/bench_io.csv   parsing/writing/generating/validating (Google Benchmark)
#   out/bench/asymtre.csv    CA and RA on A-D at 5-25 robots under a time limit
#   scripts/bench.sh [TIME_LIMIT_SECONDS (default 5)]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
mkdir -p out/bench
build/bin/bench_io --benchmark_out=out/bench/bench_io.csv --benchmark_out_format=csv
build/bin/bench_asymtre --time-limit "${1:-5}" --out out/bench/asymtre.csv
