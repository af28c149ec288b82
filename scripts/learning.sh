#!/usr/bin/env bash
# Does learning pay? Trains one repository on applications A-D at 10 and 15 robots (3 seeds
# each, the portfolio as teacher), then solves unseen teams (seed 101) at 25, 50 and 100
# robots with the chunk searches, CA, and as the reference the hybrid with a long limit and
# the members it had before ECA3 joined it (search and ECA: ca, ra, sensors, el, eca, exact).
# Writes DIR/learning.csv (one row per run) and DIR/learning.md (the table of docs/chunks.md).
#   scripts/learning.sh [--out DIR] [--sbcorla BIN] [--teacher-seconds 10] [--solve-seconds 5]
#                       [--reference-seconds 60] [--runs 5] [--apps "A B C D"] [--sizes "25 50 100"]
#                       [--reuse-repository]   (keep DIR/scs.db from an earlier run: solve only)
set -euo pipefail
cd "$(dirname "$0")/.."
out=out/learning sb=build/bin/sbcorla teach=10 solve=5 ref=60 runs=5 apps="A B C D" sizes="25 50 100" reuse=
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --sbcorla) sb="$2"; shift 2 ;;
    --teacher-seconds) teach="$2"; shift 2 ;;
    --solve-seconds) solve="$2"; shift 2 ;;
    --reference-seconds) ref="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --apps) apps="$2"; shift 2 ;;
    --sizes) sizes="$2"; shift 2 ;;
    --reuse-repository) reuse=1; shift ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "error: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ -x "$sb" ]] || { echo "error: $sb is not built (scripts/setup.sh sbcorla_cli)" >&2; exit 2; }
mkdir -p "$out"
repo="$out/scs.db"
if [[ -z "$reuse" || ! -f "$repo" ]]; then
  rm -f "$repo" "$repo-wal" "$repo-shm"
  for app in $apps; do
    for n in 10 15; do
      for seed in 1 2 3; do
        d="$out/train/$app$n-$seed"
        "$sb" generate --app "$app" --robots "$n" --seed "$seed" --out "$d" >/dev/null
        "$sb" learn --team "$d/team.yaml" --task "$d/task.yaml" --repo "$repo" --algo hybrid \
                    --time-limit "$teach" --out "$d/teacher.json" 2>/dev/null | tail -2 | tr '\n' ' '
        echo "<- $app$n seed $seed"
      done
    done
  done
fi
csv="$out/learning.csv"
echo "app,robots,algo,run,first_s,cost,assigned,valid" > "$csv"
row() {  # app n algo run solution.json
  local valid=yes
  "$sb" check --team "$t/team.yaml" --task "$t/task.yaml" --solution "$5" >/dev/null 2>&1 || valid=no
  /usr/bin/python3 - "$@" "$valid" >> "$csv" <<'PY'
import json, sys
app, n, algo, run, path, valid = sys.argv[1:]
s = json.load(open(path))
first = s["stats"].get("first_solution_s")
print(f"{app},{n},{algo},{run},{'' if first is None else first},{s['cost']},{len(s['assigned'])},{valid}")
PY
}
for app in $apps; do
  for n in $sizes; do
    t="$out/test/$app$n"
    "$sb" generate --app "$app" --robots "$n" --seed 101 --out "$t" >/dev/null
    for algo in eca eca2 eca3 ca; do
      repeat=1
      [[ "$n" == 100 ]] && repeat="$runs"
      for ((run = 1; run <= repeat; run++)); do
        r=(); [[ "$algo" == ca ]] || r=(--repo "$repo")
        "$sb" solve --team "$t/team.yaml" --task "$t/task.yaml" --algo "$algo" "${r[@]}" \
                    --time-limit "$solve" --out "$t/$algo-$run.json" >/dev/null 2>&1
        row "$app" "$n" "$algo" "$run" "$t/$algo-$run.json"
      done
    done
    "$sb" solve --team "$t/team.yaml" --task "$t/task.yaml" --algo hybrid --repo "$repo" \
                --set members=ca,ra,sensors,el,eca,exact --time-limit "$ref" --out "$t/hybrid.json" >/dev/null 2>&1
    row "$app" "$n" hybrid 1 "$t/hybrid.json"
    echo "solved $app$n"
  done
done
/usr/bin/python3 scripts/learning_table.py "$csv" > "$out/learning.md"
cat "$out/learning.md"
