#!/usr/bin/env bash
# The scale benchmark: every solver on applications A-D at 25 to 10,000 robots under one time
# limit, through the command a user runs. One CSV row per (application, robots, solver): wall
# time against the limit, time to the first solution, peak resident memory, robots served,
# cost, the lower bound on that cost a solver proved and its gap, why it stopped and what it
# skipped. Timings are measurements of this machine, not test verdicts.
#   scripts/scale.sh [--sizes 25,100,250,500,1000] [--apps ABCD] [--algos ca,ra,...]
#                    [--time-limit 10] [--out out/bench/scale.csv] [--sbcorla build/bin/sbcorla]
#                    [--memory-limit MB] [--cap-gb 6] [--sigterm SECONDS] [--learn-time 60]
# --memory-limit passes --memory-limit to every run. --cap-gb caps each run's virtual memory
# with prlimit (default 6 GB: a run that ignores its budget fails instead of taking the
# machine down). --sigterm sends SIGTERM that many seconds into each run and records how long
# after it the command ended (signal_to_exit_s) and whether the plan written is valid
# (`sbcorla check`). --learn-time is the seconds EL learns ECA's and ECA3's repository
# from a 15-robot team. Sizes up to 10,000: scripts/scale.sh --sizes 2500,5000,10000.
# A plot beside the CSV (scale.png) shows served robots and the overrun per solver.
set -euo pipefail
cd "$(dirname "$0")/.."
sizes=25,100,250,500,1000 apps=ABCD algos=ca,ra,sensors,el,eca,eca3,exact,hybrid limit=10
out=out/bench/scale.csv sb=build/bin/sbcorla memlimit="" capgb=6 sigterm="" learntime=60
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) sizes=$2 ;; --apps) apps=$2 ;; --algos) algos=$2 ;; --time-limit) limit=$2 ;;
    --out) out=$2 ;; --sbcorla) sb=$2 ;; --memory-limit) memlimit=$2 ;; --cap-gb) capgb=$2 ;;
    --sigterm) sigterm=$2 ;; --learn-time) learntime=$2 ;;
    *) echo "error: unknown option $1 (see the comment at the top of $0)" >&2; exit 2 ;;
  esac
  shift 2
done
[ -x "$sb" ] || { echo "error: $sb: no sbcorla binary (build it: scripts/setup.sh sbcorla_cli)" >&2; exit 2; }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
tmp="$out.part"
echo "app,robots,algo,time_limit_s,wall_s,overrun_s,first_solution_s,peak_rss_mb,assigned,robots_total,cost,cost_lower_bound,gap,stopped_by,exit,skipped,signal_to_exit_s,valid" > "$tmp"
cap=(); [ "$capgb" = 0 ] || cap=(prlimit --as=$((capgb * 1024 * 1024 * 1024)) --)
limits=(); [ -z "$memlimit" ] || limits=(--memory-limit "$memlimit")
for app in $(echo "$apps" | grep -o .); do
  # A repository for ECA, learned from a 15-robot team of the same application.
  "$sb" generate --app "$app" --robots 15 --seed 3 --out "$work/learn$app" >/dev/null
  "$sb" learn --team "$work/learn$app/team.yaml" --task "$work/learn$app/task.yaml" --repo "$work/$app.db" \
    --out "$work/learn$app/el.json" --seed 1 --time-limit "$learntime" >/dev/null 2>&1 || true
  for n in ${sizes//,/ }; do
    d="$work/$app$n"; "$sb" generate --app "$app" --robots "$n" --seed 1 --out "$d" >/dev/null
    for algo in ${algos//,/ }; do
      extra=(); case "$algo" in eca | eca3 | hybrid) extra=(--repo "$work/$app.db") ;; esac
      sol="$d/$algo.json"; rm -f "$sol"
      set +e
      /usr/bin/time -f "%e %M" -o "$d/time" "${cap[@]}" "$sb" solve --team "$d/team.yaml" --task "$d/task.yaml" \
        --algo "$algo" --time-limit "$limit" --out "$sol" "${extra[@]}" "${limits[@]}" >/dev/null 2>"$d/err" &
      pid=$!
      signalled=""
      if [ -n "$sigterm" ]; then
        sleep "$sigterm"
        # The command is time's child (prlimit execs it): signal it, not time.
        child=$(pgrep -P "$pid" | head -1)
        signalled=$(date +%s.%N)
        [ -n "$child" ] && kill -TERM "$child" 2>/dev/null
      fi
      wait "$pid"
      code=$?
      ended=$(date +%s.%N)
      valid=""
      if [ -n "$sigterm" ]; then
        "$sb" check --team "$d/team.yaml" --task "$d/task.yaml" --solution "$sol" >/dev/null 2>&1 && valid=yes || valid=no
      fi
      set -e
      read -r wall rss < <(tail -1 "$d/time")
      /usr/bin/python3 - "$sol" "$app" "$n" "$algo" "$limit" "$wall" "$rss" "$code" "$signalled" "$ended" "$valid" \
        >> "$tmp" <<'PY'
import json, sys
sol, app, n, algo, limit, wall, rss, code, signalled, ended, valid = sys.argv[1:]
try:
    d = json.load(open(sol)); st = d.get("stats", {})
    first = st.get("first_solution_s"); first = "" if first is None else f"{first:.4f}"
    skipped = " | ".join(st.get("skipped", [])).replace(",", ";")
    # The bound and gap of the solvers that prove one (exact, hybrid); empty for the others.
    bound, gap = st.get("cost_lower_bound"), st.get("gap")
    row = [first, f"{int(rss) / 1024:.1f}", str(len(d.get("assigned", []))), n, f"{d.get('cost', 0):.6g}",
           "" if bound is None else f"{bound:.6g}", "" if gap is None else f"{gap:.4f}", st.get("stopped_by", "")]
except (OSError, ValueError):
    row, skipped = ["", f"{int(rss) / 1024:.1f}", "", n, "", "", "", "no_file"], ""
after = f"{float(ended) - float(signalled):.3f}" if signalled else ""
print(",".join([app, n, algo, limit, wall, f"{float(wall) - float(limit):.3f}"] + row + [code, f'"{skipped}"', after,
                                                                                          valid]))
PY
      echo "$app$n $algo: $(tail -1 "$tmp")" >&2
    done
  done
done
mv "$tmp" "$out"
/usr/bin/python3 scripts/plot_scale.py "$out" "${out%.csv}.png" || echo "warning: no plot (python3-matplotlib missing?)" >&2
echo "wrote $out"
