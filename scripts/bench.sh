#!/usr/bin/env bash
# Builds and runs the benchmarks, writing CSV to out/bench/ (one file per benchmark binary).
#   scripts/bench.sh [extra Google Benchmark flags, e.g. --benchmark_filter=Parse]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
mkdir -p out/bench
for b in build/bin/bench_*; do
  name=$(basename "$b")
  "$b" --benchmark_out="out/bench/$name.csv" --benchmark_out_format=csv "$@"
  echo "wrote out/bench/$name.csv"
done
