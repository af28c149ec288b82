"""The scale benchmark's plot: per application, robots served (share of the team) and the
time past the limit, per solver, against team size. Usage: plot_scale.py SCALE.csv OUT.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(path, out):
    rows = list(csv.DictReader(open(path)))
    apps = sorted({r["app"] for r in rows})
    algos = list(dict.fromkeys(r["algo"] for r in rows))
    fig, axes = plt.subplots(2, len(apps), figsize=(4 * len(apps), 7), squeeze=False)
    for col, app in enumerate(apps):
        for algo in algos:
            pts = sorted((int(r["robots"]), r) for r in rows if r["app"] == app and r["algo"] == algo)
            if not pts:
                continue
            xs = [n for n, _ in pts]
            served = [int(r["assigned"] or 0) / n for n, r in pts]
            over = [float(r["overrun_s"]) for _, r in pts]
            axes[0][col].plot(xs, served, marker="o", label=algo)
            axes[1][col].plot(xs, over, marker="o", label=algo)
        axes[0][col].set_title(f"application {app}")
        axes[0][col].set_ylabel("robots served (share)")
        axes[1][col].set_ylabel("wall time - limit (s)")
        for row in (0, 1):
            axes[row][col].set_xscale("log")
            axes[row][col].set_xlabel("robots")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=100)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
