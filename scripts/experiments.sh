#!/usr/bin/env bash
# Runs every study of experiments/ (one variant), plots the dissertation's figures and
# regenerates docs/results.md:
#   scripts/experiments.sh [quick|full] [JOBS]
#     quick: about 5 minutes on 2 cores; full: the dissertation's sizes (25 minutes on 2 cores, measured)
# CSVs go to out/experiments/STUDY-VARIANT.csv (a rerun resumes them: delete a CSV to redo
# its study), figures to docs/results/, the report to docs/results.md.
set -euo pipefail
cd "$(dirname "$0")/.."
variant="${1:-quick}"
jobs="${2:-$(nproc 2>/dev/null || echo 2)}"
case "$variant" in quick | full) ;; *) echo "usage: $0 [quick|full] [JOBS]" >&2; exit 2 ;; esac
scripts/setup.sh >/dev/null
mkdir -p out/experiments docs/results
timings="out/experiments/timings-$variant.txt"
: >"$timings"
csvs=()
for study in experiments/*.yaml; do
  name="$(basename "$study" .yaml)"
  csv="out/experiments/$name-$variant.csv"
  # Wall time over every run that filled the CSV (a resumed study adds to it).
  seconds="out/experiments/$name-$variant.seconds"
  [[ -f "$csv" ]] || rm -f "$seconds"
  start=$SECONDS
  build/bin/sbcorla experiment --study "$study" --variant "$variant" --out "$csv" --jobs "$jobs"
  echo $(($(cat "$seconds" 2>/dev/null || echo 0) + SECONDS - start)) >"$seconds"
  echo "$name $(cat "$seconds")" >>"$timings"
  csvs+=("$csv")
done
rm -f docs/results/fig5_*.png docs/results/fig5_*.svg
/usr/bin/python3 scripts/plot_experiments.py --out docs/results "${csvs[@]}"
/usr/bin/python3 scripts/results_md.py --variant "$variant" --jobs "$jobs" --timings "$timings" \
  --figures docs/results/figures.json --out docs/results.md "${csvs[@]}"
echo "docs/results.md and docs/results/ regenerated from the $variant variant"
