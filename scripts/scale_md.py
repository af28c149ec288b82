#!/usr/bin/env python3
"""Markdown tables of a scale.sh CSV for docs/scale.md.

    scripts/scale_md.py out/bench/scale.csv

One table of robots served and overrun (wall time less the limit; "<=0" when the run ended
within it) per team and solver, one of peak memory and first solutions, and, when the CSV
has SIGTERM columns, one of the time from the signal to the end and the plan's validity.
"""
import csv
import sys


def main(path):
    rows = list(csv.DictReader(open(path)))
    algos = list(dict.fromkeys(r["algo"] for r in rows))
    teams = list(dict.fromkeys((r["app"], r["robots"]) for r in rows))
    at = {(r["app"], r["robots"], r["algo"]): r for r in rows}
    signals = any(r.get("signal_to_exit_s") for r in rows)

    def cell(r, what):
        if r is None:
            return ""
        if what == "served":
            over = float(r["overrun_s"])
            return f"{r['assigned'] or 0} · " + ("≤0" if over <= 0 else f"+{over:.2f}")
        if what == "memory":
            first = r["first_solution_s"]
            return f"{float(r['peak_rss_mb']):.0f} MB" + (f" · {float(first):.3f} s" if first else " · none")
        if what == "signal":
            return f"{r['signal_to_exit_s'] or '-'} s · {r['valid'] or '-'}"
        return ""

    kinds = ["signal"] if signals else ["served", "memory"]
    titles = {"served": "robots served · overrun (s)", "memory": "peak memory · first solution",
              "signal": "SIGTERM to exit · plan valid"}
    for kind in kinds:
        print(f"\n{titles[kind]}:\n")
        print("| team | " + " | ".join(algos) + " |")
        print("|---" * (len(algos) + 1) + "|")
        for app, n in teams:
            print(f"| {app}-{n} | " + " | ".join(cell(at.get((app, n, a)), kind) for a in algos) + " |")
    over = [r for r in rows if float(r["overrun_s"]) > max(0.1, 0.02 * float(r["time_limit_s"]))]
    print(f"\n{len(rows) - len(over)} of {len(rows)} runs within max(0.1 s, 2%) of the limit"
          + ("" if not over else ": over are " + ", ".join(f"{r['app']}-{r['robots']} {r['algo']} +{float(r['overrun_s']):.2f}" for r in over)))
    peak = max(rows, key=lambda r: float(r["peak_rss_mb"]))
    print(f"largest peak: {peak['app']}-{peak['robots']} {peak['algo']} {float(peak['peak_rss_mb']):.0f} MB")


if __name__ == "__main__":
    main(sys.argv[1])
