#!/usr/bin/env bash
# The simulation study (docs/online_simulation.md): runs the shipped scenarios
# examples/online/{A,B,C,D}.yaml with accommodation, without it and with the oracle, and
# writes docs/results/online/: APP.csv, APP.png (+ .svg) per application and summary.md.
#   scripts/simulation.sh [BUILD_DIR]     (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
cli="$build/bin/sbcorla"
[ -x "$cli" ] || { echo "simulation: $cli not found (cmake --build $build --target sbcorla_cli)" >&2; exit 1; }
out=docs/results/online
mkdir -p "$out"
summary="$out/summary.md"
{
  echo "| app | mode | first 5 episodes | last 10 episodes |"
  echo "|---|---|---|---|"
} >"$summary.tmp"
ratios=()
for app in A B C D; do
  "$cli" simulate --scenario "examples/online/$app.yaml" --out "$out/$app.csv" | tee "$out/$app.txt"
  /usr/bin/python3 scripts/plot_simulation.py "$out/$app.csv" "$out/$app.png" --title "application $app: success rate by episode"
  # "A: accommodation success rate 0.612 in the first 5 episodes, 0.957 in the last 10"
  sed -n 's/^\([A-D]\): \([a-z]*\) *success rate \([0-9.]*\) in the first [0-9]* episodes, \([0-9.]*\) in the last.*/| \1 | \2 | \3 | \4 |/p' \
    "$out/$app.txt" >>"$summary.tmp"
  ratios+=("$(sed -n 's/^[A-D]: accommodation \/ oracle over the last 10 episodes: //p' "$out/$app.txt")")
  rm "$out/$app.txt"
done
{
  echo
  echo "| app | accommodation / oracle (last 10 episodes) |"
  echo "|---|---|"
  i=0
  for app in A B C D; do
    echo "| $app | ${ratios[$i]} |"
    i=$((i + 1))
  done
} >>"$summary.tmp"
mv "$summary.tmp" "$summary"
cat "$summary"
