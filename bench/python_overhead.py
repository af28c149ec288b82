#!/usr/bin/env python3
"""What sbcorla.solve costs beyond the search: the call's wall time against the search's own
time (stats elapsed_s), beside the command's search time on the same problem and settings.
A measurement, not a test.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--cli build/bin/sbcorla] [--out CSV]

Problems: the dissertation's example and A-100 (generate('A', 100, 1)); RA with a fixed seed
and trial budget, so that every run does the same work. One CSV row per (problem, side):
medians over the runs of the call's wall time, the search's elapsed_s, their difference (the
overhead: checks, the solver's construction, the worker thread, validation, the result
object; the least of the runs beside the median, since a loaded machine delays the wake-up of
the waiting thread), and, for Python, converting the result (to_dict, to_json)."""

import argparse
import csv
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import sbcorla

ROOT = pathlib.Path(__file__).resolve().parents[1]


def python_side(problem, runs, **kwargs):
    calls, searches, overheads, to_dict, to_json = [], [], [], [], []
    sbcorla.solve(problem, **kwargs)  # warm up (first allocation of the registry, page faults)
    for _ in range(runs):
        began = time.perf_counter()
        r = sbcorla.solve(problem, **kwargs)
        call = time.perf_counter() - began
        search = r.stats["elapsed_s"]
        calls.append(call)
        searches.append(search)
        overheads.append(call - search)
        began = time.perf_counter()
        r.solution.to_dict()
        to_dict.append(time.perf_counter() - began)
        began = time.perf_counter()
        r.solution.to_json()
        to_json.append(time.perf_counter() - began)
    return calls, searches, overheads, to_dict, to_json


def cli_side(cli, team, task, runs, args):
    calls, searches = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "s.json"
        for _ in range(runs):
            began = time.perf_counter()
            subprocess.run([cli, "solve", "--team", str(team), "--task", str(task), "--out", str(out), *args],
                           check=True, capture_output=True)
            calls.append(time.perf_counter() - began)
            searches.append(json.loads(out.read_text())["stats"]["elapsed_s"])
    return calls, searches


def ms(values):
    return round(1000 * statistics.median(values), 4)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", default=os.environ.get("SBCORLA_CLI", str(ROOT / "build" / "bin" / "sbcorla")))
    parser.add_argument("--out", default=str(ROOT / "out" / "bench" / "python_overhead.csv"))
    parser.add_argument("--runs", type=int, default=20)
    o = parser.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        a100 = sbcorla.generate("A", 100, 1)
        a100.write(pathlib.Path(tmp) / "A100")
        cases = [
            ("dissertation", ROOT / "examples" / "dissertation" / "team.yaml",
             ROOT / "examples" / "dissertation" / "task.yaml", {"seed": 5, "trials": 200}, o.runs),
            ("A-100", pathlib.Path(tmp) / "A100" / "team.yaml", pathlib.Path(tmp) / "A100" / "task.yaml",
             {"seed": 1, "trials": 5}, max(5, o.runs // 2)),
        ]
        rows = []
        for name, team, task, settings, runs in cases:
            problem = sbcorla.load_problem(team, task)
            calls, searches, overheads, to_dict, to_json = python_side(problem, runs, algo="ra", time_limit=600,
                                                                       **settings)
            rows.append({"problem": name, "robots": problem.robot_count, "side": "python", "runs": runs,
                         "call_ms": ms(calls), "search_ms": ms(searches), "overhead_ms": ms(overheads),
                         "overhead_min_ms": round(1000 * min(overheads), 4), "to_dict_ms": ms(to_dict), "to_json_ms": ms(to_json)})
            if os.path.exists(o.cli):
                args = ["--algo", "ra", "--time-limit", "600"] + [x for k, v in settings.items()
                                                                   for x in (f"--{k}", str(v))]
                calls, searches = cli_side(o.cli, team, task, runs, args)
                rows.append({"problem": name, "robots": problem.robot_count, "side": "command", "runs": runs,
                             "call_ms": ms(calls), "search_ms": ms(searches),
                             "overhead_ms": ms([c - s for c, s in zip(calls, searches)]),
                             "overhead_min_ms": round(1000 * min(c - s for c, s in zip(calls, searches)), 4),
                             "to_dict_ms": "",
                             "to_json_ms": ""})
    # The machine's own hand-off between two threads (a Python thread started and joined), the
    # floor of any call that waits for a worker: on a loaded machine its tail is the scheduler's.
    handoffs = []
    for _ in range(o.runs * 5):
        event = threading.Event()
        thread = threading.Thread(target=event.set)
        began = time.perf_counter()
        thread.start()
        event.wait()
        thread.join()
        handoffs.append(time.perf_counter() - began)
    rows.append({"problem": "(none)", "robots": 0, "side": "python thread hand-off", "runs": len(handoffs),
                 "call_ms": ms(handoffs), "search_ms": 0, "overhead_ms": ms(handoffs),
                 "overhead_min_ms": round(1000 * min(handoffs), 4), "to_dict_ms": "", "to_json_ms": ""})
    pathlib.Path(o.out).parent.mkdir(parents=True, exist_ok=True)
    with open(o.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    for row in rows:
        print(", ".join(f"{k}={v}" for k, v in row.items()))
    print("wrote", o.out)


if __name__ == "__main__":
    sys.exit(main())
