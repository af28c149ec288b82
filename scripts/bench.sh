#!/usr/bin/env bash
# Builds and runs the benchmarks, writing CSV (and plots) to out/bench/:
#   bench_io.csv         parsing/writing/generating/validating (Google Benchmark)
#   repository.csv       the indexed chunk lookup against the full scan, 10^3-10^5 chunks (Google Benchmark)
#   asymtre.csv          CA and RA on A-D at 5-25 robots under a time limit
#   el.csv, el_generation.png   EL time per generation, A-D at 5-100 robots (Figs 5.13-5.14)
#   el_trace_A25.csv/.png, el_trace_B25.csv/.png   EL traces at 25 robots (Figs 5.16-5.17)
#   eca.csv              learn + harvest, then ECA vs CA vs RA on unseen teams (Figs 5.8-5.12, 5.21-5.24)
#   exact.csv            the exact solver (10 s and 60 s budgets: proof, bound, gap) and the cost ratios of
#                        CA, RA, EL+ECA and the hybrid to its best, A-D at 5-25 robots and C, D at 50 (issue 6)
#   scripts/bench.sh [TIME_LIMIT_SECONDS (default 5)]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh >/dev/null
mkdir -p out/bench
build/bin/bench_io --benchmark_out=out/bench/bench_io.csv --benchmark_out_format=csv
build/bin/bench_repository --benchmark_out=out/bench/repository.csv --benchmark_out_format=csv
build/bin/bench_asymtre --time-limit "${1:-5}" --out out/bench/asymtre.csv
build/bin/bench_el --out out/bench/el.csv
build/bin/bench_eca --time-limit "${1:-5}" --out out/bench/eca.csv
build/bin/bench_exact --short 10 --long 60 --heuristic "${1:-5}" --out out/bench/exact.csv
/usr/bin/python3 scripts/plot_el.py generations out/bench/el.csv out/bench/el_generation.png
for app in A B; do
  dir=out/bench/problem_${app}25
  build/bin/sbcorla generate --app "$app" --robots 25 --seed 1 --out "$dir" >/dev/null
  build/bin/sbcorla learn --team "$dir/team.yaml" --task "$dir/task.yaml" --repo out/bench/scs.db \
    --trace "out/bench/el_trace_${app}25.csv" --seed 1
  /usr/bin/python3 scripts/plot_el.py trace "out/bench/el_trace_${app}25.csv" "out/bench/el_trace_${app}25.png" \
    "EL on application $app, 25 robots, Table A.3 defaults, seed 1"
done
