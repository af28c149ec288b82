"""Helpers shared by scripts/results_md.py: CSV cells, selections, markdown tables."""
import json
import statistics

APPS = ["A", "B", "C", "D"]


def num(r, k):
    try:
        return float(r[k]) if r.get(k, "") != "" else None
    except ValueError:
        return None


def param(r, k, d=None):
    return json.loads(r["params"] or "{}").get(k, d)


def sel(rows, **kw):
    out = []
    for r in rows:
        if all((r[k] == v) if not callable(v) else v(r) for k, v in kw.items()):
            out.append(r)
    return out


def mean(vals):
    vals = [v for v in vals if v is not None]
    return statistics.mean(vals) if vals else None


def ms(v):
    return "none" if v is None else (f"{v * 1000:.3g} ms" if v < 1 else f"{v:.3g} s")


def sizes(rows):
    return sorted({int(r["robots"]) for r in rows})


def table(header, lines):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in line) + " |" for line in lines]
    return "\n".join(out) + "\n"


def images(figs, ids):
    present = [i for i in ids if i in figs]
    out = []
    for k in range(0, len(present), 2):
        pair = present[k:k + 2]
        out.append("| " + " | ".join(f"Figure {i[3:].replace('_', '.').lstrip('0').replace('5.0', '5.')}" for i in pair) + " |")
        out.append("|" + "---|" * len(pair))
        out.append("| " + " | ".join(f"![{i}](results/{i}.png) [svg](results/{i}.svg)" for i in pair) + " |")
        out.append("")
    return "\n".join(out) + "\n"
