#!/usr/bin/env bash
# The online repair benchmark of issue 19: 1,000 random events (leave, join, sensor failed or
# repaired) on teams of 25 and 100 robots of applications A-D; the repair's latency (p50, p99,
# max), robots changed per event, robots served, and the repaired plan's cost against the
# portfolio's ("hybrid", from scratch) after 5 s on 10 sampled events. Every plan is validated
# and checked for robots that left. Writes docs/results/online/repair.csv (one row per event)
# and docs/results/online/repair.md (the summary). Timings are measurements of this machine.
#   scripts/online_bench.sh [--robots 25,100] [--apps A,B,C,D] [--events 1000] [--seed 1]
#                           [--portfolio-seconds 5] [--portfolio-samples 10] [--dir docs/results/online]
set -euo pipefail
cd "$(dirname "$0")/.."
robots=25,100 apps=A,B,C,D events=1000 seed=1 seconds=5 samples=10 dir=docs/results/online
while [ $# -gt 0 ]; do
  case "$1" in
    --robots) robots=$2 ;; --apps) apps=$2 ;; --events) events=$2 ;; --seed) seed=$2 ;;
    --portfolio-seconds) seconds=$2 ;; --portfolio-samples) samples=$2 ;; --dir) dir=$2 ;;
    *) echo "error: unknown option $1 (see the comment at the top of $0)" >&2; exit 2 ;;
  esac
  shift 2
done
bin=build/bin/bench_online
[ -x "$bin" ] || { echo "error: $bin: not built (scripts/setup.sh bench_online)" >&2; exit 2; }
mkdir -p "$dir"
table="$(mktemp)"; trap 'rm -f "$table"' EXIT
"$bin" --robots "$robots" --apps "$apps" --events "$events" --seed "$seed" --portfolio-seconds "$seconds" \
  --portfolio-samples "$samples" --out "$dir/repair.csv" >"$table"
{
  echo "# Online repair: $events random events per team"
  echo
  echo "scripts/online_bench.sh: applications $apps at $robots robots (seed $seed), events ~30% leave,"
  echo "~30% join, ~40% sensor failed/repaired, team kept between half and 1.5 times its size. Latency is the"
  echo "plan version's (from the event to the repaired plan). Cost / portfolio: the repaired plan's cost over"
  echo "that of \"hybrid\" run from scratch for $seconds s on the same problem, on $samples sampled events where both"
  echo "serve the same robots. Machine: $(nproc) cores, $(date -u +%Y-%m-%d)."
  echo
  cat "$table"
} >"$dir/repair.md"
cat "$dir/repair.md"
