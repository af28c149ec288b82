"""The table of scripts/learning.sh: per application and size, each solver's median time to
the first solution, cost and robots served, and each chunk search's cost over the hybrid's."""
import csv
import statistics
import sys
from collections import defaultdict

rows = list(csv.DictReader(open(sys.argv[1])))
runs = defaultdict(list)
for r in rows:
    runs[(r["app"], int(r["robots"]), r["algo"])].append(r)
algos = ["eca", "eca2", "eca3", "ca", "hybrid"]
print("| team | " + " | ".join(algos) + " |")
print("|---|" + "---|" * len(algos))
for app, n in sorted({(a, n) for a, n, _ in runs}):
    ref = runs.get((app, n, "hybrid"))
    ref_cost = float(ref[0]["cost"]) if ref else None
    cells = []
    for algo in algos:
        rs = runs.get((app, n, algo))
        if not rs:
            cells.append("-")
            continue
        firsts = [float(r["first_s"]) for r in rs if r["first_s"]]
        first = f"{statistics.median(firsts) * 1000:.1f} ms" if firsts else "none"
        cost = float(rs[0]["cost"])
        ratio = f" ({cost / ref_cost:.3f})" if ref_cost and algo != "hybrid" else ""
        bad = "" if all(r["valid"] == "yes" for r in rs) else " INVALID"
        cells.append(f"{first}, {cost:g}{ratio}, {rs[0]['assigned']}/{n}{bad}")
    print(f"| {app}-{n} | " + " | ".join(cells) + " |")
print()
print("Each cell: median time to the first solution, cost (over the hybrid's), robots served.")
