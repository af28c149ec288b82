#!/usr/bin/python3
"""The docs/results.md section of `sbcorla tune`: EL tuned per application against Table A.3's
defaults on unseen teams (docs/tuning.md). scripts/results_md.py calls section_tuned(); alone,

  tuning_md.py --report docs/results/el_tune-quick-report.json CSV...

prints the section, computed from the test rows of the CSVs (series test-default and
test-tuned: the tune's own CSV or experiments/tuned_vs_default.yaml's) and, for the settings and
the importance of each parameter, the tune's report.
"""
import argparse
import csv
import json
import os
import statistics

from results_common import APPS, ms, sel, table  # noqa: E402

REPORT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results",
                      "el_tune-quick-report.json")


def _served(r):
    return 0 if r["valid"] != "true" else int(r["assigned"])


def _fmt(v, digits=3):
    return "–" if v is None else f"{v:.{digits}g}"


def _setting(v):
    return ("true" if v else "false") if isinstance(v, bool) else f"{v:.3g}" if isinstance(v, float) else str(v)


def _same(report):
    """Which applications chose the same candidate: how much their traits changed the answer."""
    by = {}
    for a in APPS:
        if a in report["apps"]:
            by.setdefault(report["apps"][a]["best"], []).append(a)
    kappa = {k: _setting(report["apps"][v[0]]["params_spelled_out"].get("connect_rate")) for k, v in by.items()}
    groups = "; ".join(f"{', '.join(v)}: candidate {k} (κ = {kappa[k]})" for k, v in by.items())
    return f"The applications chose {len(by)} different candidates ({groups})."


def section_tuned(rows, say, report_path=REPORT):
    d, t = sel(rows, series="test-default"), sel(rows, series="test-tuned")
    if not d or not t:
        return
    report = json.load(open(report_path)) if report_path and os.path.exists(report_path) else None
    say("## EL tuned per application against Table A.3's defaults (`sbcorla tune`)\n")
    say("The dissertation's future work asks how EL's parameters relate to an application's traits. "
        "`sbcorla tune` (docs/tuning.md) searches them per application by successive halving: candidates drawn "
        "from the default space (population, κ, ρ, γ, δ, selection, tournament rate, the cost, complexity and "
        "robots weights) and Table A.3's defaults, ranked team by team by EL's solution (fewer robots unserved, "
        "then the lower cost), the best half kept each round on twice the training teams, the defaults kept "
        "throughout. The tuned settings and the defaults then ran on teams the tuning never saw "
        "(other seeds), paired, one evaluation thread a run, 2 runs at a time.\n")
    if report:
        tr, te = report["train"], report["test"]
        sched = ", ".join(f"{s['candidates']} on {s['seeds']}" for s in report["schedule"])
        say(f"Tuned with `sbcorla tune --study experiments/tune/el_tune.yaml --variant {report['variant']}` "
            f"(tune seed {report['tune_seed']}; training teams of {', '.join(map(str, tr['robots']))} robots, "
            f"seeds {tr['seeds'][0]}-{tr['seeds'][-1]}, {tr['time_limit']:g} s a run; rounds: {sched} seeds); "
            f"test teams of {', '.join(map(str, te['robots']))} robots, seeds {', '.join(map(str, te['seeds']))}, "
            f"{te['time_limit']:g} s a run. The comparison again: `sbcorla experiment --study "
            "experiments/tuned_vs_default.yaml`.\n")
    lines = []
    for app in APPS:
        da, ta = sel(d, app=app), sel(t, app=app)
        if not da or not ta:
            continue
        key = lambda r: (r["robots"], r["seed"])  # noqa: E731
        tb = {key(r): r for r in ta}
        pairs = [(r, tb[key(r)]) for r in da if key(r) in tb]
        both = [(x, y) for x, y in pairs if x["complete"] == "true" == y["complete"] and x["valid"] == "true" ==
                y["valid"] and float(x["cost"]) > 0]
        ratio = statistics.mean(float(y["cost"]) / float(x["cost"]) for x, y in both) if both else None
        robots = sum(int(x["robots"]) for x, _ in pairs)
        sd, st = sum(_served(x) for x, _ in pairs), sum(_served(y) for _, y in pairs)
        cd, ct = (sum(r["complete"] == "true" for r in s) for s in ([x for x, _ in pairs], [y for _, y in pairs]))
        td = statistics.mean(float(x["total_s"]) for x, _ in pairs)
        tt = statistics.mean(float(y["total_s"]) for _, y in pairs)
        best = report["apps"].get(app, {}).get("best") if report else None
        lines.append([app, "defaults" if best == 0 else (f"#{best}" if best is not None else "?"), len(pairs),
                      len(both), _fmt(ratio), f"{st}/{sd} of {robots}", f"{ct}/{cd}", f"{ms(tt)} / {ms(td)}",
                      _fmt(tt / td if td > 0 else None)])
    say("Tuned against the defaults on the unseen teams (tuned/default; cost ratio: mean over the teams both "
        "served completely of tuned cost / default cost, below 1 is cheaper; time: EL's mean time a team):\n")
    say(table(["app", "tuned", "teams", "both complete", "cost ratio", "robots served", "complete", "time",
               "time ratio"], lines))
    cheaper = [line[0] for line in lines if line[4] != "–" and float(line[4]) < 1]
    served = [line[0] for line in lines if int(line[5].split("/")[0]) >= int(line[5].split("/")[1].split(" ")[0])]
    say(f"- Cheaper solutions with the tuned settings (cost ratio below 1) for {', '.join(cheaper) or 'none'} of "
        f"{len(lines)} applications; at least as many robots served for {', '.join(served) or 'none'}. Times are of "
        "one evaluation thread on a 2-core machine that other builds shared: noisy in absolute terms; the ratio "
        "compares runs made side by side in the same study.\n")
    gens = {s_: sum(int(r["iterations"]) == 1 for r in rs) for s_, rs in (("tuned", t), ("default", d))}
    say(f"- EL stopped in its initial population (no generation: a complete solution among the random genomes) in "
        f"{gens['tuned']} of {len(t)} tuned runs and {gens['default']} of {len(d)} default ones.\n")
    if not report:
        return
    defaults = report["defaults"]
    keys = [s["key"] for s in report["space"]]
    say("The tuned settings (training mean rank, tuned/defaults, over every training team):\n")
    rows_ = []
    for k in keys:
        rows_.append([f"`{k}`", _setting(defaults.get(k))] +
                     [_setting(report["apps"][a]["params_spelled_out"].get(k)) if a in report["apps"] else ""
                      for a in APPS])
    rows_.append(["mean rank", ""] + [f"{report['apps'][a]['train']['best']['mean_rank']:.2f}/"
                                      f"{report['apps'][a]['train']['defaults']['mean_rank']:.2f}"
                                      if a in report["apps"] else "" for a in APPS])
    say(table(["parameter", "Table A.3", "A", "B", "C", "D"], rows_))
    say("How much each parameter mattered (round 1, every candidate on the same teams): the spread of the "
        "binned mean rank as a share of all candidates' spread (Spearman ρ of value and rank: positive, higher "
        f"values ranked worse). Indications from {len(report['candidates'])} candidates, not effects measured "
        "one at a time:\n")
    imp = []
    for k in keys:
        cells = []
        for a in APPS:
            e = next((p for p in report["apps"].get(a, {}).get("importance", []) if p["key"] == k), None)
            cells.append("" if e is None else f"{e['spread']:.2f}" +
                         ("" if e["spearman"] is None else f" ({e['spearman']:+.2f})"))
        imp.append([f"`{k}`"] + cells)
    imp.sort(key=lambda line: -max(float(c.split(" ")[0]) if c else 0 for c in line[1:]))
    say(table(["parameter", "A", "B", "C", "D"], imp))
    top = {a: report["apps"][a]["importance"][0] for a in APPS if report["apps"].get(a, {}).get("importance")}
    say("- Mattered most: " + "; ".join(f"{a}: `{p['key']}` ({p['spread']:.2f}, ρ {p['spearman']:+.2f})"
                                       if p["spearman"] is not None else f"{a}: `{p['key']}`"
                                       for a, p in top.items()) + ".\n")
    say("- Why (hand-written, from this run): the intra-robot connection rate κ decides. Near 1 a random genome "
        "connects almost every schema within each robot, so pruning finds a complete solution in the initial "
        "population, and a small population then suffices: EL stops at once, faster and, here, cheaper. At "
        "Table A.3's κ = 0.8 robots' own chains of schemas are often broken and EL has to evolve them "
        "(compare the sensitivity figures 5.25-5.28, where κ = 0.1 leaves robots unserved everywhere and "
        "the most robots are served at 0.8 or more, and the dissertation's best rate 0.9). The other "
        "parameters' spreads are of the size random candidates give; the fitness weights matter little "
        "because the cost and complexity terms saturate at these sizes (MAX_COST 30, docs/evolve.md). "
        f"{_same(report)}\n" if top and all(p["key"] == "connect_rate" for p in top.values()) else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--report", default=REPORT)
    ap.add_argument("csv", nargs="+")
    a = ap.parse_args()
    rows = []
    for p in a.csv:
        with open(p, newline="") as f:
            rows += list(csv.DictReader(f))
    parts = []
    section_tuned(rows, parts.append, a.report)
    print("\n".join(parts))


if __name__ == "__main__":
    main()
