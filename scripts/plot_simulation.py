#!/usr/bin/python3
"""Plots the success rate by episode from the CSV of `sbcorla simulate`.

  plot_simulation.py CSV PNG [--title TITLE]

Run it with Debian's python3 (python3-matplotlib). One line per mode (accommodation,
none, oracle): missions succeeded / robots in the team, by episode, with the mean of the
last 10 episodes in the legend. Also writes the SVG beside the PNG.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"accommodation": ("tab:green", "o", "with accommodation"),
         "none": ("tab:red", "s", "without accommodation"),
         "oracle": ("black", "", "oracle (knows the true probabilities)")}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    series = {}
    with open(a.csv, newline="") as f:
        for r in csv.DictReader(f):
            series.setdefault(r["mode"], []).append((int(r["episode"]), float(r["success_rate"])))
    fig, ax = plt.subplots(figsize=(7, 4))
    for mode, points in series.items():
        points.sort()
        xs = [p[0] for p in points]
        ys = [p[1] for p in points]
        tail = ys[-10:]
        color, marker, label = STYLE.get(mode, ("grey", "", mode))
        ax.plot(xs, ys, color=color, marker=marker, markersize=3, linewidth=1.2,
                label=f"{label}: last 10 mean {sum(tail) / len(tail):.3f}")
    ax.set_xlabel("episode")
    ax.set_ylabel("mission success rate (missions / robots)")
    ax.set_ylim(0, 1.02)
    ax.grid(True, alpha=0.3)
    ax.set_title(a.title or os.path.splitext(os.path.basename(a.csv))[0])
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    fig.savefig(os.path.splitext(a.png)[0] + ".svg")
    plt.close(fig)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
