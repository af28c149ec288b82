#!/usr/bin/env python3
"""The dissertation's example (examples/dissertation: Tables 3.1 and 3.2) from Python: solved
by the portfolio, checked, and drawn with networkx and matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/dissertation.py out/dissertation.png

Each robot is a column of its schema instances (by depth in the graph) above its goal node (green
when the robot is served); arrows carry information types, dashed and red between robots."""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402

import sbcorla  # noqa: E402

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "dissertation"


def layout(problem, graph):
    """Robots left to right, 3 units apart; instances top-down by depth (the longest path from a
    source), side by side within their robot's column when they share a depth; goals last."""
    depth = {}
    for node in nx.topological_sort(graph):
        depth[node] = max((depth[p] + 1 for p in graph.predecessors(node)), default=0)
    column = {robot: i for i, robot in enumerate(problem.robot_ids)}
    rows = {}
    for node, data in graph.nodes(data=True):
        if data["kind"] == "instance":
            rows.setdefault((data["robot"], depth[node]), []).append(node)
    pos = {}
    for (robot, row), nodes in rows.items():
        for i, node in enumerate(sorted(nodes)):
            pos[node] = (column[robot] * 3.0 + (i - (len(nodes) - 1) / 2) * 1.1, -row)
    deepest = max(depth.values(), default=0)
    for robot in problem.robot_ids:
        pos["goal:" + robot] = (column[robot] * 3.0, -deepest - 1)
    return pos


def draw(problem, solution, path):
    graph = sbcorla.to_networkx(solution)
    pos = layout(problem, graph)
    fig, ax = plt.subplots(figsize=(14, 8))
    instances = [n for n, d in graph.nodes(data=True) if d["kind"] == "instance"]
    served = [n for n, d in graph.nodes(data=True) if d["kind"] == "goal" and d["assigned"]]
    unserved = [n for n, d in graph.nodes(data=True) if d["kind"] == "goal" and not d["assigned"]]
    nx.draw_networkx_nodes(graph, pos, nodelist=instances, node_color="#dde8f6", node_size=1600, ax=ax)
    nx.draw_networkx_nodes(graph, pos, nodelist=served, node_color="#8fd18f", node_shape="s", node_size=1600, ax=ax)
    nx.draw_networkx_nodes(graph, pos, nodelist=unserved, node_color="#f2b8b8", node_shape="s", node_size=1600,
                           ax=ax)
    labels = {n: (d["schema"] + ("\n" + d["role"] if d["role"] else "") + ("\nabout " + d["about"] if d["about"]
                                                                               else ""))
              if d["kind"] == "instance" else n for n, d in graph.nodes(data=True)}
    nx.draw_networkx_labels(graph, pos, labels, font_size=7, ax=ax)
    local = [(a, b) for a, b, d in graph.edges(data=True) if not d["link"]]
    links = [(a, b) for a, b, d in graph.edges(data=True) if d["link"]]
    nx.draw_networkx_edges(graph, pos, edgelist=local, node_size=1600, arrows=True, connectionstyle="arc3,rad=0.1",
                           ax=ax)
    nx.draw_networkx_edges(graph, pos, edgelist=links, node_size=1600, arrows=True, style="dashed",
                           edge_color="#c0392b", connectionstyle="arc3,rad=0.15", ax=ax)
    nx.draw_networkx_edge_labels(graph, pos, {(a, b): d["info"] for a, b, d in graph.edges(data=True)},
                                 font_size=7, label_pos=0.4, ax=ax)
    for i, robot in enumerate(problem.robot_ids):
        ax.text(i * 3.0, 0.6, f"{robot} (type {problem.robot_type(robot)})", ha="center", fontsize=9,
                fontweight="bold")
    f = solution.figures
    ax.set_title(f"{solution.algorithm}: {len(f['assigned'])} of {problem.robot_count} robots served, "
                 f"cost {f['cost']:.10g}, success probability {f['success_probability']:.6g}", pad=18)
    ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv):
    if len(argv) != 2:
        print(f"usage: {argv[0]} OUT.png", file=sys.stderr)
        return 2
    problem = sbcorla.load_problem(EXAMPLE / "team.yaml", EXAMPLE / "task.yaml")
    result = sbcorla.solve(problem, algo="hybrid", time_limit=3, seed=1)
    report = sbcorla.check(problem, result.solution)
    print(f"{result.algorithm}: {result.status}, {len(result.assigned)} of {problem.robot_count} robots assigned, "
          f"cost {result.cost:.10g}, success probability {result.success_probability:.6g}")
    print(result.summary)
    print("check:", "valid" if report.valid else "invalid: " + "; ".join(report.messages))
    draw(problem, result.solution, argv[1])
    print("wrote", argv[1])
    return 0 if report.valid else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
