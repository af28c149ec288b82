#!/usr/bin/env bash
# The main job: set everything up, then show what sbcorla does: generate the applications,
# check solutions, search with CA/RA, learn chunks with EL, reuse them with ECA on a new team.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
sb=build/bin/sbcorla
mkdir -p out

echo
echo "== 1. Generate the four applications of chapter 5 (10 robots, seed 1) =="
for app in A B C D; do
  "$sb" generate --app "$app" --robots 10 --seed 1 --out "out/app-$app-10"
done

echo
echo "== 2. Check the dissertation's example (Tables 3.1/3.2) against its hand-built solution =="
"$sb" check --team examples/dissertation/team.yaml --task examples/dissertation/task.yaml \
            --solution examples/dissertation/solution.json --dot out/dissertation.dot

echo
echo "== 3. CA and RA on application A with 15 robots (5 s each), then check CA's answer =="
"$sb" generate --app A --robots 15 --seed 3 --out out/app-A-15 >/dev/null
for algo in ca ra; do
  "$sb" solve --team out/app-A-15/team.yaml --task out/app-A-15/task.yaml --algo "$algo" --time-limit 5 \
              --out "out/app-A-15/$algo.json" --dot "out/app-A-15/$algo.dot"
done
"$sb" check --team out/app-A-15/team.yaml --task out/app-A-15/task.yaml --solution out/app-A-15/ca.json | head -1

echo
echo "== 4. EL learns on application A with 15 robots; its chunks go into out/scs.db =="
"$sb" learn --team out/app-A-15/team.yaml --task out/app-A-15/task.yaml --repo out/scs.db \
            --trace out/app-A-15/el_trace.csv --out out/app-A-15/el.json --seed 1 --time-limit 60
"$sb" check --team out/app-A-15/team.yaml --task out/app-A-15/task.yaml --solution out/app-A-15/el.json | head -1
if /usr/bin/python3 -c "import matplotlib" 2>/dev/null; then
  /usr/bin/python3 scripts/plot_el.py trace out/app-A-15/el_trace.csv out/app-A-15/el_trace.png "EL, application A, 15 robots"
  echo "trace plotted: out/app-A-15/el_trace.png"
fi
"$sb" chunks list --repo out/scs.db | tail -3

echo
echo "== 5. ECA reuses those chunks on a team it has never seen (A, 12 robots, seed 8) =="
"$sb" learn --team out/app-A-10/team.yaml --task out/app-A-10/task.yaml --repo out/scs.db --seed 2 | tail -1
"$sb" generate --app A --robots 12 --seed 8 --out out/app-A-12 >/dev/null
"$sb" solve --team out/app-A-12/team.yaml --task out/app-A-12/task.yaml --algo eca --repo out/scs.db \
            --time-limit 1 --out out/app-A-12/eca.json
"$sb" check --team out/app-A-12/team.yaml --task out/app-A-12/task.yaml --solution out/app-A-12/eca.json | head -3

echo
echo "== 6. A broken solution is rejected with every rule it breaks =="
if [ -f ../shared/conformance/cases/invalid_subject_laundering.json ]; then
  "$sb" check --team ../shared/conformance/team.yaml --task ../shared/conformance/task.yaml \
              --solution ../shared/conformance/cases/invalid_subject_laundering.json || true
fi
echo
echo "Outputs are in out/ (team and task files, solutions, out/dissertation.dot and .svg, EL's trace)."
