#!/usr/bin/env bash
# The main job: set everything up, then run the whole learning loop on an embedded example.
#   1. the portfolio plans for one team of application A (15 robots); its chunks and coalition
#      templates go into a local SQLite repository (EL's trace is drawn too);
#   2. a different, larger team (25 robots, never seen) is solved online with ECA, ECA v.2, the
#      coalition search ECA3, CA, RA, the sensor-set local search, the exact solver and the hybrid
#      portfolio (the default);
#   3. a table compares them (time to first solution, cost, assigned robots, valid per the
#      validator), and the best solution is written as JSON and drawn as SVG.
# Everything goes to out/main/.   scripts/main.sh [SECONDS_PER_SOLVER (default 5)]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh sbcorla_cli   # the main job builds only what it runs
sb=build/bin/sbcorla
limit="${1:-5}"
out=out/main
rm -rf "$out"
mkdir -p "$out"

echo
echo "== 0. The dissertation's example (Tables 3.1/3.2): its hand-built optimum passes the validator =="
"$sb" check --team examples/dissertation/team.yaml --task examples/dissertation/task.yaml \
            --solution examples/dissertation/solution.json --dot "$out/dissertation.dot" | head -1

echo
echo "== 1. Learn: the portfolio on application A, 15 robots (seed 3); chunks and coalitions into $out/scs.db =="
"$sb" generate --app A --robots 15 --seed 3 --out "$out/learn-A15" >/dev/null
"$sb" learn --team "$out/learn-A15/team.yaml" --task "$out/learn-A15/task.yaml" --repo "$out/scs.db" \
            --algo hybrid --time-limit 20 --out "$out/learn-A15/hybrid.json"
echo "   (EL, Algorithm 3, on the same team for its trace: into a scratch repository)"
"$sb" learn --team "$out/learn-A15/team.yaml" --task "$out/learn-A15/task.yaml" --repo "$out/el-scratch.db" \
            --trace "$out/learn-A15/el_trace.csv" --out "$out/learn-A15/el.json" --seed 1 --keep-going --time-limit 60
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 scripts/plot_el.py trace "$out/learn-A15/el_trace.csv" "$out/learn-A15/el_trace.png" \
    "EL, application A, 15 robots" && echo "EL's trace: $out/learn-A15/el_trace.png"
fi

echo
echo "== 2. Reuse: a team never seen in learning (application A, 25 robots, seed 8), ${limit} s per solver =="
team="$out/solve-A25/team.yaml" task="$out/solve-A25/task.yaml"
"$sb" generate --app A --robots 25 --seed 8 --out "$out/solve-A25" >/dev/null
algos=(eca eca2 eca3 ca ra sensors exact hybrid)
for algo in "${algos[@]}"; do
  repo=()
  case "$algo" in eca|eca2|eca3|hybrid) repo=(--repo "$out/scs.db") ;; esac
  "$sb" solve --team "$team" --task "$task" --algo "$algo" "${repo[@]}" --time-limit "$limit" \
              --out "$out/solve-A25/$algo.json" 2>"$out/solve-A25/$algo.log" | head -1
done

echo
echo "== 3. Side by side (valid: sbcorla check on each solution) =="
valid=()
for algo in "${algos[@]}"; do
  if "$sb" check --team "$team" --task "$task" --solution "$out/solve-A25/$algo.json" >/dev/null; then
    valid+=("$algo=yes")
  else
    valid+=("$algo=NO")
  fi
done
best=$(/usr/bin/python3 scripts/solution_table.py "$out/solve-A25" "${valid[@]}")
cp "$out/solve-A25/$best.json" "$out/best.json"
"$sb" check --team "$team" --task "$task" --solution "$out/best.json" --dot "$out/best.dot" >/dev/null
echo
echo "Best: $best -> $out/best.json, drawn in $out/best.svg (graphviz) / $out/best.dot"
echo "Also in $out/: the chunk repository scs.db, EL's trace and plot, each solver's solution and log."
