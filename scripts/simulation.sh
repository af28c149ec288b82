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
# One run is noisy (250 missions in the last 10 episodes): the same scenarios with the draws
# of seeds 1..SEEDS, the team unchanged.
seeds=${SIMULATION_SEEDS:-20}
echo "app,seed,mode,first5,last10" >"$out/seeds.csv"
for app in A B C D; do
  for ((seed = 1; seed <= seeds; seed++)); do
    "$cli" simulate --scenario "examples/online/$app.yaml" --seed "$seed" |
      sed -n "s/^[A-D]: \([a-z]*\) *success rate \([0-9.]*\) in the first [0-9]* episodes, \([0-9.]*\) in the last.*/$app,$seed,\1,\2,\3/p" \
        >>"$out/seeds.csv"
  done
done
/usr/bin/python3 - "$out/seeds.csv" "$seeds" >>"$summary.tmp" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print(f"\nOver the draws of seeds 1-{sys.argv[2]} (mean; accommodation / oracle: mean, lowest, seeds at 0.95 or more):\n")
print("| app | accommodation, last 10 | oracle, last 10 | accommodation / oracle | none, first 5 | none, last 10 |")
print("|---|---|---|---|---|---|")
for app in "ABCD":
    by = {}
    for r in rows:
        if r["app"] == app:
            by.setdefault(r["seed"], {})[r["mode"]] = (float(r["first5"]), float(r["last10"]))
    ratio = [m["accommodation"][1] / m["oracle"][1] for m in by.values() if m["oracle"][1] > 0]
    mean = lambda mode, i: statistics.mean(m[mode][i] for m in by.values())
    print(f"| {app} | {mean('accommodation', 1):.3f} | {mean('oracle', 1):.3f} | {statistics.mean(ratio):.3f}, "
          f"{min(ratio):.3f}, {sum(x >= 0.95 for x in ratio)}/{len(ratio)} | {mean('none', 0):.3f} | {mean('none', 1):.3f} |")
PY
mv "$summary.tmp" "$summary"
cat "$summary"
