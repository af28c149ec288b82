#!/usr/bin/python3
"""Plots for EL (run with Debian's python3, which has python3-matplotlib).

  plot_el.py trace TRACE.csv OUT.png [TITLE]
      fitness, cost, complexity and assigned robots over generations, like the
      dissertation's Figures 5.16-5.17 (the CSV of `sbcorla learn --trace`).
  plot_el.py generations EL.csv OUT.png
      time per generation against team size for each application, like Figures
      5.13-5.14 (the CSV of bench_el), on log-log axes with the fitted growth exponent.
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def trace(path, out, title):
    rows = read(path)
    g = [int(r["generation"]) for r in rows]
    panels = [("best_fitness", "(a) fitness"), ("cost", "(b) cost"), ("complexity", "(c) complexity (edges)"),
              ("assigned", "(d) robots assigned")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (key, label) in zip(axes.flat, panels):
        ax.plot(g, [float(r[key]) for r in rows], marker=".", linewidth=1)
        ax.set_title(label)
        ax.set_xlabel("generation")
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


def slope(xs, ys):
    lx = [math.log(x) for x in xs]
    ly = [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    den = sum((a - mx) ** 2 for a in lx)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / den if den else float("nan")


def generations(path, out):
    rows = read(path)
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for app in sorted({r["app"] for r in rows}):
        pts = {}
        for r in rows:
            if r["app"] == app:
                pts.setdefault(int(r["robots"]), []).append(float(r["per_generation_s"]))
        xs = sorted(pts)
        ys = [max(1e-6, sum(pts[x]) / len(pts[x])) for x in xs]
        big = [(x, y) for x, y in zip(xs, ys) if x >= 25]
        k = slope([x for x, _ in big], [y for _, y in big]) if len(big) >= 2 else float("nan")
        ax.plot(xs, ys, marker="o", label=f"{app} (growth ~ n^{k:.2f} from 25 robots)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("robots")
    ax.set_ylabel("seconds per generation")
    ax.set_title("EL: time for one generation (population 500, Table A.3 defaults)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "trace":
        trace(sys.argv[2], sys.argv[3], sys.argv[4] if len(sys.argv) > 4 else sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "generations":
        generations(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
