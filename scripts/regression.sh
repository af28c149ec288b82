#!/usr/bin/env bash
# Every deterministic solver on fixed teams (the dissertation's example and applications A-D
# at 5-25 robots, seed 7) under iteration budgets, not time: one CSV row per (team, solver)
# with status, robots served and cost. Two binaries, side by side, show whether a change
# kept every answer (a refactoring must).
#   scripts/regression.sh SBCORLA OUT_DIR                 -> OUT_DIR/results.csv
#   scripts/regression.sh --compare OLD.csv NEW.csv       -> the rows that differ; exit 1 if any
set -uo pipefail
if [ "${1:-}" = "--compare" ]; then
  /usr/bin/env python3 - "$2" "$3" <<'PY'
import csv, sys
old = {(r["instance"], r["algo"]): r for r in csv.DictReader(open(sys.argv[1]))}
new = {(r["instance"], r["algo"]): r for r in csv.DictReader(open(sys.argv[2]))}
keys = ("status", "assigned", "cost")
diff = [k for k in new if k in old and tuple(old[k][c] for c in keys) != tuple(new[k][c] for c in keys)]
for k in diff:
    print(",".join(k), *(old[k][c] for c in keys), "->", *(new[k][c] for c in keys))
print(f"{len(new) - len(diff)} of {len(new)} rows the same, {len(diff)} differ")
sys.exit(1 if diff else 0)
PY
  exit $?
fi
sb="$(realpath "$1")"; out="$2"; mkdir -p "$out/gen" "$out/sol"
ex="$(cd "$(dirname "$0")/.." && pwd)/examples/dissertation"
inst=("diss:$ex/team.yaml:$ex/task.yaml")
for app in A B C D; do for n in 5 10 15 20 25; do
  d="$out/gen/$app$n"; "$sb" generate --app $app --robots $n --seed 7 --out "$d" >/dev/null
  inst+=("$app$n:$d/team.yaml:$d/task.yaml")
done; done
# A repository learned deterministically (EL with a seed and a generation budget) for the chunk searches.
rm -f "$out/scs.db"
for app in A B C D; do
  d="$out/gen/learn${app}10"; "$sb" generate --app $app --robots 10 --seed 3 --out "$d" >/dev/null
  "$sb" learn --team "$d/team.yaml" --task "$d/task.yaml" --repo "$out/scs.db" --out "$d/el.json" --seed 1 \
              -p 100 -g 30 --keep-going --time-limit 300 >/dev/null 2>&1
done
echo "instance,algo,status,assigned,cost,stopped_by" > "$out/results.csv"
row() {  # name algo args...
  local name=$1 algo=$2; shift 2
  local f="$out/sol/$name-$algo.json"
  "$sb" solve "$@" --algo "$algo" --out "$f" >/dev/null 2>"$out/sol/$name-$algo.err"
  /usr/bin/env python3 - "$f" "$name" "$algo" >> "$out/results.csv" <<'PY'
import json, sys
try:
    j = json.load(open(sys.argv[1])); s = j.get("stats", {})
    print(f'{sys.argv[2]},{sys.argv[3]},{s.get("status")},{len(j.get("assigned", []))},{round(j.get("cost", 0), 6)},{s.get("stopped_by")}')
except Exception as e:
    print(f"{sys.argv[2]},{sys.argv[3]},ERROR,,,{e}")
PY
}
for i in "${inst[@]}"; do
  IFS=: read -r name team task <<<"$i"
  base=(--team "$team" --task "$task" --time-limit 120)
  row "$name" ca "${base[@]}" --trials 300
  row "$name" ra "${base[@]}" --trials 300 --seed 3
  row "$name" sensors "${base[@]}" --seed 2 --trials 20 --set random_trials=20 --set patience=5
  row "$name" el "${base[@]}" --seed 3 -p 60 -g 15 --keep-going
  row "$name" eca "${base[@]}" --repo "$out/scs.db"
  row "$name" era "${base[@]}" --repo "$out/scs.db" --seed 4 --trials 200
  row "$name" eca2 "${base[@]}" --repo "$out/scs.db"
  # The exact solver where it proves the optimum well within its limit.
  case $name in diss|?5|C*|D1?) row "$name" exact "${base[@]}" ;; esac
done
echo "wrote $out/results.csv"
