#!/usr/bin/python3
"""Plots the dissertation's Figures 5.2-5.35 from the CSVs of `sbcorla experiment`.

  plot_experiments.py --out DIR CSV [CSV ...]

Run it with Debian's python3 (python3-matplotlib). For every figure whose rows are in the
CSVs it writes DIR/fig5_XX.png and DIR/fig5_XX.svg, prints "fig5_XX: series, series, ..."
and records the plotted points in DIR/figures.json (read by scripts/results_md.py).
Rows are chosen by their `series` column (the studies of experiments/ name them). Time
figures show the mean over seeds with min-max error bars; a point where no run found a
solution is named in the legend ("none at 15, 20") and, on time figures, drawn as an x at
the time limit ("off the chart").
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.fonttype"] = "none"  # legend and axis text stay text in the SVG
import matplotlib.pyplot as plt  # noqa: E402

APPS = ["A", "B", "C", "D"]
NAMES = {"A": "transportation", "B": "box pushing", "C": "formation", "D": "limited resource"}
STYLE = {"EL": ("tab:green", "s"), "CA": ("tab:blue", "o"), "RA": ("tab:orange", "^"), "ECA": ("tab:red", "D"),
         "exact": ("black", "*"), "team size": ("grey", "")}


def num(row, key):
    v = row.get(key, "")
    try:
        return float(v) if v != "" else None
    except ValueError:
        return None


def param(row, key, default=None):
    return json.loads(row["params"] or "{}").get(key, default)


def load(paths):
    rows = []
    for p in paths:
        with open(p, newline="") as f:
            for r in csv.DictReader(f):
                r["_dir"] = os.path.dirname(os.path.abspath(p))
                rows.append(r)
    return rows


def pick(rows, series=None, app=None, kind=None, algorithm=None, where=None):
    out = []
    for r in rows:
        if series is not None and r["series"] != series:
            continue
        if app is not None and r["app"] != app:
            continue
        if kind is not None and r["kind"] != kind:
            continue
        if algorithm is not None and r["algorithm"] != algorithm:
            continue
        if where is not None and not where(r):
            continue
        out.append(r)
    return out


def points(rows, x, y):
    """x -> [y values] (None kept, to tell 'no solution' from 'no run')."""
    by = {}
    for r in rows:
        by.setdefault(x(r), []).append(y(r))
    return dict(sorted(by.items()))


class Figure:
    def __init__(self, out, fid, title, panels=1, size=None):
        self.out, self.fid, self.title = out, fid, title
        cols = 1 if panels == 1 else 2
        rws = 1 if panels <= 2 else 2
        self.fig, axes = plt.subplots(rws, cols, figsize=size or ((8, 5.5) if panels == 1 else (12, 4.5 * rws)),
                                      squeeze=False)
        self.axes = list(axes.flat)
        self.series = {}

    def line(self, ax, label, rows, x, y, stats=True, limit=None, style=None, linestyle="-"):
        pts = points(rows, x, y)
        if not pts:
            return
        xs, ys, lo, hi, none = [], [], [], [], []
        for xv, vals in pts.items():
            good = [v for v in vals if v is not None]
            if not good:
                none.append(xv)
                continue
            m = sum(good) / len(good)
            xs.append(xv), ys.append(m), lo.append(m - min(good)), hi.append(max(good) - m)
        color, marker = STYLE.get(style or label, (None, "o"))
        text = label + (f" (none at {', '.join(f'{v:g}' for v in none)})" if none else "")
        if stats and len(pts) and max(len(v) for v in pts.values()) > 1:
            ax.errorbar(xs, ys, yerr=[lo, hi], label=text, color=color, marker=marker, linestyle=linestyle, capsize=3)
        else:
            ax.plot(xs, ys, label=text, color=color, marker=marker, linestyle=linestyle)
        if none and limit is not None:
            ax.plot(none, [limit] * len(none), linestyle="none", marker="x", markersize=10, color=color or "black",
                    label=f"{label}: no solution within {limit:g} s")
        key = f"{ax.get_title() or 'main'}: {label}"
        self.series[key] = {"x": xs, "y": ys, "none": none}

    def save(self, xlabel, ylabel, logx=False, logy=False):
        for ax in self.axes:
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            if logx:
                ax.set_xscale("log")
            if logy:
                ax.set_yscale("log")
            ax.grid(alpha=0.3, which="both")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8)
        self.fig.suptitle(self.title)
        self.fig.tight_layout()
        for ext in ("png", "svg"):
            self.fig.savefig(os.path.join(self.out, f"{self.fid}.{ext}"), dpi=110)
        plt.close(self.fig)
        labels = sorted({k.split(": ", 1)[1] for k in self.series})
        print(f"{self.fid}: {', '.join(labels)}")
        return {"title": self.title, "xlabel": xlabel, "ylabel": ylabel, "series": self.series}


def robots(r):
    return int(r["robots"])


def limit_of(rows):
    return max((float(r["time_limit"]) for r in rows), default=None)


def time_figures(rows, out, done):
    def pre(r):
        if r["kind"] == "solve":
            return num(r, "parse_s") + num(r, "preprocess_s") if num(r, "preprocess_s") is not None else None
        return num(r, "parse_s") + num(r, "el_preprocess_s") if num(r, "el_preprocess_s") is not None else None

    t = pick(rows, series="time")
    if not t:
        return
    pre_figs = {"A": ["fig5_02", "fig5_03"], "B": ["fig5_04"], "C": ["fig5_05"], "D": ["fig5_06", "fig5_07"]}
    online = {"A": "fig5_08", "B": "fig5_09", "C": "fig5_10", "D": "fig5_11"}
    for app in APPS:
        a = pick(t, app=app)
        if not a:
            continue
        for i, fid in enumerate(pre_figs[app]):
            only_asymtre = fid == "fig5_03"
            logy = fid == "fig5_07"
            f = Figure(out, fid, f"Pre-processing time, application {app} ({NAMES[app]})"
                       + (": CA and RA" if only_asymtre else "") + (", log scale" if logy else ""))
            if not only_asymtre:
                f.line(f.axes[0], "EL", pick(a, kind="learn_then_eca"), robots, pre)
            for alg in ("ca", "ra"):
                f.line(f.axes[0], alg.upper(), pick(a, kind="solve", algorithm=alg), robots, pre)
            done[fid] = f.save("robots", "seconds (parsing + pre-processing)", logy=logy)
        for fid, logy in ((online[app], False), ("fig5_12", True)) if app == "D" else ((online[app], False),):
            f = Figure(out, fid, f"Time to the first online solution, application {app} ({NAMES[app]})"
                       + (", log scale" if logy else ""))
            for label, kind, alg in (("ECA", "learn_then_eca", "eca"), ("CA", "solve", "ca"), ("RA", "solve", "ra")):
                sel = pick(a, kind=kind, algorithm=alg)
                f.line(f.axes[0], label, sel, robots, lambda r: num(r, "first_online_s"), limit=limit_of(sel))
            done[fid] = f.save("robots", "seconds to the first solution (after pre-processing)", logy=logy)


def slope(xs, ys):
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y > 0]
    if len(pts) < 2:
        return float("nan")
    mx, my = sum(p[0] for p in pts) / len(pts), sum(p[1] for p in pts) / len(pts)
    den = sum((p[0] - mx) ** 2 for p in pts)
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / den if den else float("nan")


def el_time_figures(rows, out, done):
    e = pick(rows, series="el-time")
    if not e:
        return
    per_gen = lambda r: num(r, "per_generation_s")  # noqa: E731
    f = Figure(out, "fig5_13", "EL: time to evolve one generation (population 500)")
    for app in APPS:
        f.line(f.axes[0], app, pick(e, app=app, where=lambda r: robots(r) <= 25), robots, per_gen, style="x")
    done["fig5_13"] = f.save("robots", "seconds per generation")
    f = Figure(out, "fig5_14", "EL: time for one generation, A and B up to the largest teams, log-log")
    for app in ("A", "B"):
        sel = pick(e, app=app)
        pts = points(sel, robots, per_gen)
        xs = [x for x in pts if x >= 25 and any(v is not None for v in pts[x])]
        ys = [sum(v for v in pts[x] if v is not None) / len([v for v in pts[x] if v is not None]) for x in xs]
        f.line(f.axes[0], f"{app} (slope from 25 robots: {slope(xs, ys):.2f})", sel, robots, per_gen, style="x")
    done["fig5_14"] = f.save("robots", "seconds per generation", logx=True, logy=True)
    f = Figure(out, "fig5_15", "Harvesting first-level chunks and building second-level chunks", panels=4)
    for ax, app in zip(f.axes, APPS):
        ax.set_title(f"({'abcd'[APPS.index(app)]}) application {app}")
        sel = pick(e, app=app, where=lambda r: robots(r) <= 25)
        f.line(ax, "first-level chunks (harvest)", sel, robots, lambda r: num(r, "harvest_s"), style="ECA")
        f.line(ax, "second-level chunks", sel, robots, lambda r: num(r, "second_level_s"), style="CA")
    done["fig5_15"] = f.save("robots", "seconds")


def trace_figures(rows, out, done):
    for fid, app in (("fig5_16", "A"), ("fig5_17", "B")):
        sel = [r for r in pick(rows, series="trace", app=app) if r["trace_file"] and r["seed"] == "1"]
        if not sel:
            continue
        r = sel[0]
        with open(os.path.join(r["_dir"], r["trace_file"]), newline="") as fh:
            tr = list(csv.DictReader(fh))
        f = Figure(out, fid, f"EL during the search, application {app}, {r['robots']} robots (seed 1)", panels=4)
        for ax, (key, title) in zip(f.axes, (("best_fitness", "(a) fitness"), ("cost", "(b) cost"),
                                             ("complexity", "(c) complexity (edges)"),
                                             ("assigned", "(d) robots that accomplish the task"))):
            ax.set_title(title)
            f.line(ax, title.split(") ")[1], tr, lambda t: int(t["generation"]), lambda t, k=key: float(t[k]),
                   stats=False, style="EL")
        done[fid] = f.save("generation", "value")


def assigned_figures(rows, out, done):
    el = lambda r: num(r, "el_assigned")  # noqa: E731
    eca = lambda r: num(r, "assigned")  # noqa: E731
    team = lambda r: float(r["robots"])  # noqa: E731
    d = pick(rows, series="assigned-default")
    if d:
        f = Figure(out, "fig5_18", "Assigned robots: EL (off-line) and ECA (online), default connection rates 0.8",
                   panels=4)
        for ax, app in zip(f.axes, APPS):
            ax.set_title(f"({'abcd'[APPS.index(app)]}) application {app}")
            sel = pick(d, app=app)
            f.line(ax, "EL", sel, robots, el)
            f.line(ax, "ECA", sel, robots, eca, linestyle="--")
            f.line(ax, "team size", sel, robots, team, linestyle=":")
        done["fig5_18"] = f.save("robots", "assigned robots")
    for fid, series, app, what in (("fig5_19", "assigned-rates095", "C", "connection rates 0.95 (C)"),
                                   ("fig5_20", "assigned-intra1", "D", "intra-robot rate 1.0 (D)")):
        sel = pick(rows, series=series, app=app)
        if not sel:
            continue
        f = Figure(out, fid, f"Assigned robots, EL and ECA, {what}")
        f.line(f.axes[0], "EL", sel, robots, el)
        f.line(f.axes[0], "ECA", sel, robots, eca, linestyle="--")
        f.line(f.axes[0], "team size", sel, robots, team, linestyle=":")
        done[fid] = f.save("robots", "assigned robots")


def cost_figures(rows, out, done):
    c = pick(rows, series="costs")
    complete_cost = lambda r: num(r, "cost") if r["complete"] == "true" else None  # noqa: E731
    for fid, app in zip(("fig5_21", "fig5_22", "fig5_23", "fig5_24"), APPS):
        a = pick(c, app=app)
        if not a:
            continue
        f = Figure(out, fid, f"Solution costs, application {app} ({NAMES[app]}); complete solutions only")
        for label, kind, alg in (("ECA", "learn_then_eca", "eca"), ("CA", "solve", "ca"), ("RA", "solve", "ra"),
                                 ("exact", "solve", "exact")):
            f.line(f.axes[0], label, pick(a, kind=kind, algorithm=alg), robots, complete_cost)
        done[fid] = f.save("robots", "cost of the team solution")


def sensitivity_figures(rows, out, done):
    el = lambda r: num(r, "el_assigned")  # noqa: E731
    for fid, app in zip(("fig5_25", "fig5_26", "fig5_27", "fig5_28"), APPS):
        sel = [r for r in rows if r["series"].startswith("rates-") and r["app"] == app]
        if not sel:
            continue
        n = sel[0]["robots"]
        f = Figure(out, fid, f"EL assigned robots against connection rates, application {app}, {n} robots")
        f.line(f.axes[0], "inter-robot rate (intra 0.8)", pick(sel, series="rates-inter"),
               lambda r: param(r, "cs_connect_rate"), el, style="CA")
        f.line(f.axes[0], "intra-robot rate (inter 0.8)", pick(sel, series="rates-intra"),
               lambda r: param(r, "connect_rate"), el, style="CA", linestyle="--")
        f.line(f.axes[0], "both rates", pick(sel, series="rates-both"), lambda r: param(r, "connect_rate"), el,
               style="RA", linestyle=":")
        done[fid] = f.save("connection rate", "assigned robots (EL)")
    w = pick(rows, series="weights")
    if w:
        f = Figure(out, "fig5_29", "EL assigned robots against the complexity weight (w_u = 0.8 - w_x, w_c = 0.2)",
                   panels=4)
        for ax, app in zip(f.axes, APPS):
            ax.set_title(f"({'abcd'[APPS.index(app)]}) application {app}")
            f.line(ax, "EL", pick(w, app=app), lambda r: param(r, "weight_complexity"), el)
        done["fig5_29"] = f.save("complexity weight w_x", "assigned robots (EL)")
    m = pick(rows, series="mutation")
    for fid, key, ylabel in (("fig5_30", "el_cost", "cost of EL's solution"),
                             ("fig5_31", "el_edges", "complexity (edges) of EL's solution"),
                             ("fig5_32", "el_assigned", "assigned robots (EL)")):
        if not m:
            break
        f = Figure(out, fid, f"EL for different mutation rates: {ylabel}", panels=4)
        rates = sorted({param(r, "mutation_rate", 0.005) for r in m})
        for ax, app in zip(f.axes, APPS):
            ax.set_title(f"({'abcd'[APPS.index(app)]}) application {app}")
            for i, rate in enumerate(rates):
                f.line(ax, f"mutation rate {rate:g}", pick(m, app=app, where=lambda r, x=rate: param(
                    r, "mutation_rate", 0.005) == x), robots, lambda r, k=key: num(r, k), style="x",
                       linestyle=["-", "--", ":", "-.", "-"][i % 5])
        done[fid] = f.save("robots", ylabel)
    g = pick(rows, series="gen-long")
    gd = pick(rows, series="gen-default")
    if g:
        for fid, key, ylabel in (("fig5_33", "generations", "generations"),
                                 ("fig5_34", "max_no_improvement", "most generations in a row without improvement")):
            f = Figure(out, fid, f"EL with MAX_GENERATION 1000, MAX_NO_IMPROVEMENT 200: {ylabel}")
            for app in ("A", "B"):
                f.line(f.axes[0], f"application {app}", pick(g, app=app), robots, lambda r, k=key: num(r, k),
                       style="x", linestyle="-" if app == "A" else "--")
            done[fid] = f.save("robots", ylabel)
        f = Figure(out, "fig5_35", "Assigned robots: 1000/200 generations against the defaults 100/20", panels=2,
                   size=(12, 4.5))
        for ax, app in zip(f.axes, ("A", "B")):
            ax.set_title(f"({'ab'[('A', 'B').index(app)]}) application {app}")
            f.line(ax, "EL 1000/200", pick(g, app=app), robots, el, style="EL")
            f.line(ax, "EL 100/20", pick(gd, app=app), robots, el, style="EL", linestyle="--")
            f.line(ax, "ECA 1000/200", pick(g, app=app), robots, lambda r: num(r, "assigned"), style="ECA")
            f.line(ax, "ECA 100/20", pick(gd, app=app), robots, lambda r: num(r, "assigned"), style="ECA",
                   linestyle="--")
        done["fig5_35"] = f.save("robots", "assigned robots")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--out", required=True, help="directory for fig5_XX.png/.svg and figures.json")
    ap.add_argument("csv", nargs="+", help="CSV files written by sbcorla experiment")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = load(a.csv)
    done = {}
    for make in (time_figures, el_time_figures, trace_figures, assigned_figures, cost_figures, sensitivity_figures):
        make(rows, a.out, done)
    with open(os.path.join(a.out, "figures.json"), "w") as f:
        json.dump(done, f, indent=1, sort_keys=True)
    if not done:
        sys.exit("no figure: the CSVs hold no row of a known series")


if __name__ == "__main__":
    main()
