"""Prints a table of solution files (algorithm, status, time to first solution, cost,
assigned robots, valid) and writes the best one's algorithm name on stdout's last line.

usage: solution_table.py DIR ALGO=yes|NO ...   (reads DIR/ALGO.json for each)
The best is the first in the spec's order: more assigned robots, then lower cost, then
higher success probability."""
import json
import sys


def main():
    directory, entries = sys.argv[1], sys.argv[2:]
    rows = []
    for entry in entries:
        algo, valid = entry.split("=")
        with open(f"{directory}/{algo}.json", encoding="utf-8") as f:
            doc = json.load(f)
        stats = doc.get("stats", {})
        first = stats.get("first_solution_s", -1)
        rows.append({
            "algo": algo,
            "status": stats.get("status", "?"),
            "first": f"{first:.4f}" if first is not None and first >= 0 else "none",
            "cost": doc["cost"],
            "assigned": len(doc["assigned"]),
            "p": doc["success_probability"],
            "valid": valid,
        })
    header = f"{'algorithm':<10} {'status':<10} {'first solution (s)':>18} {'cost':>8} {'assigned':>9} {'valid':>6}"
    print(header, file=sys.stderr)
    print("-" * len(header), file=sys.stderr)
    for r in rows:
        print(f"{r['algo']:<10} {r['status']:<10} {r['first']:>18} {r['cost']:>8.6g} {r['assigned']:>9} {r['valid']:>6}",
              file=sys.stderr)
    candidates = [r for r in rows if r["valid"] == "yes" and r["assigned"] > 0]
    best = min(candidates, key=lambda r: (-r["assigned"], r["cost"], -r["p"])) if candidates else rows[0]
    print(best["algo"])


if __name__ == "__main__":
    main()
