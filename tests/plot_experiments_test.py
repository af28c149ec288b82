#!/usr/bin/python3
"""ctest: scripts/plot_experiments.py on tests/data/experiments/fixture.csv writes a
non-empty PNG and SVG per figure, with the expected series in its report and in the SVG's
legend text. Exits 77 (skipped) when matplotlib is missing."""
import os
import subprocess
import sys
import tempfile

try:
    import matplotlib  # noqa: F401
except ImportError:
    print("matplotlib is missing: skipped")
    sys.exit(77)

source = sys.argv[1]
fixture = os.path.join(source, "tests", "data", "experiments", "fixture.csv")
expected = {
    "fig5_02": ["CA", "EL", "RA"], "fig5_03": ["CA", "RA"], "fig5_04": ["CA", "EL", "RA"],
    "fig5_05": ["CA", "EL", "RA"], "fig5_06": ["CA", "EL", "RA"], "fig5_07": ["CA", "EL", "RA"],
    "fig5_08": ["CA", "ECA", "RA"], "fig5_09": ["CA", "ECA", "RA"], "fig5_10": ["CA", "ECA", "RA"],
    "fig5_11": ["CA", "ECA", "RA"], "fig5_12": ["CA", "ECA", "RA"], "fig5_13": ["A", "B", "C", "D"],
    "fig5_15": ["first-level chunks (harvest)", "second-level chunks"],
    "fig5_16": ["fitness", "cost", "complexity (edges)", "robots that accomplish the task"],
    "fig5_17": ["fitness", "cost", "complexity (edges)", "robots that accomplish the task"],
    "fig5_18": ["ECA", "EL", "team size"], "fig5_19": ["ECA", "EL", "team size"], "fig5_20": ["ECA", "EL", "team size"],
    "fig5_21": ["CA", "ECA", "RA"], "fig5_22": ["CA", "ECA", "RA"], "fig5_23": ["CA", "ECA", "RA"],
    "fig5_24": ["CA", "ECA", "RA"],
    "fig5_25": ["inter-robot rate (intra 0.8)", "intra-robot rate (inter 0.8)", "both rates"],
    "fig5_28": ["inter-robot rate (intra 0.8)", "intra-robot rate (inter 0.8)", "both rates"],
    "fig5_29": ["EL"], "fig5_30": ["mutation rate 0", "mutation rate 0.1"], "fig5_31": ["mutation rate 0"],
    "fig5_32": ["mutation rate 0.1"], "fig5_33": ["application A", "application B"],
    "fig5_34": ["application A", "application B"], "fig5_35": ["EL 1000/200", "EL 100/20", "ECA 1000/200", "ECA 100/20"],
}
failures = []
with tempfile.TemporaryDirectory() as out:
    run = subprocess.run([sys.executable, os.path.join(source, "scripts", "plot_experiments.py"), "--out", out, fixture],
                         capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"plot_experiments.py failed ({run.returncode}):\n{run.stdout}\n{run.stderr}")
    report = dict(line.split(": ", 1) for line in run.stdout.splitlines() if line.startswith("fig5_"))
    for fid, series in expected.items():
        for ext in ("png", "svg"):
            path = os.path.join(out, f"{fid}.{ext}")
            if not os.path.exists(path) or os.path.getsize(path) == 0:
                failures.append(f"{fid}.{ext} missing or empty")
        if fid not in report:
            failures.append(f"{fid} not reported")
            continue
        svg = open(os.path.join(out, f"{fid}.svg")).read() if os.path.exists(os.path.join(out, f"{fid}.svg")) else ""
        for s in series:
            if s not in report[fid]:
                failures.append(f"{fid}: series '{s}' not drawn (drew: {report[fid]})")
            if s.replace("&", "&amp;") not in svg:
                failures.append(f"{fid}: '{s}' not in the SVG's text")
    if not os.path.getsize(os.path.join(out, "figures.json")):
        failures.append("figures.json empty")
if failures:
    sys.exit("\n".join(failures))
print(f"{len(expected)} figures checked")
