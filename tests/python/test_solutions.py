"""Solutions to and from the JSON of the solution files; check's verdicts and messages."""

import json
import subprocess

import pytest

import sbcorla
from conftest import CONFORMANCE, EXAMPLE


@pytest.fixture(scope="module")
def spec_problem():
    return sbcorla.load_problem(CONFORMANCE / "team.yaml", CONFORMANCE / "task.yaml")


def test_the_hand_built_solution(example):
    s = sbcorla.Solution.load(example, EXAMPLE / "solution.json")
    assert s.algorithm == "hand"
    f = s.figures
    assert f["cost"] == pytest.approx(17.0)
    assert f["assigned"] == ["r1", "r2", "r3", "r4", "r5"] and f["complete"]
    assert f["success_probability"] == pytest.approx(0.722276, abs=1e-6)
    assert sbcorla.figures(example, s) == f
    report = sbcorla.check(example, s)
    assert report.valid and report.messages == [] and report.figures == f


def test_round_trips_are_exact(example, tmp_path):
    original = (EXAMPLE / "solution.json").read_text()
    s = sbcorla.Solution.load(example, EXAMPLE / "solution.json")
    d = s.to_dict()
    assert sbcorla.Solution.from_dict(example, d).to_dict() == d
    assert sbcorla.Solution.from_json(example, s.to_json()).to_json() == s.to_json()
    s.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_text() == s.to_json()
    assert json.loads(s.to_json()) == d
    # The hand-built file writes its probability with fewer digits; everything else comes back.
    written, hand = json.loads(s.to_json()), json.loads(original)
    assert written.pop("success_probability") == pytest.approx(hand.pop("success_probability"), abs=1e-9)
    assert written == hand


def test_the_commands_own_file_comes_back_byte_identical(cli, example, tmp_path):
    out = tmp_path / "ra.json"
    subprocess.run([cli, "solve", "--team", str(EXAMPLE / "team.yaml"), "--task", str(EXAMPLE / "task.yaml"),
                    "--algo", "ra", "--seed", "5", "--trials", "200", "--out", str(out)], check=True,
                   capture_output=True)
    written = out.read_bytes()
    s = sbcorla.Solution.load(example, out)
    s.save(tmp_path / "saved.json")
    assert (tmp_path / "saved.json").read_bytes() == written
    assert s.to_json().encode() == written
    assert s.stats == json.loads(written)["stats"]
    assert sbcorla.Solution.from_dict(example, json.loads(written)).to_json().encode() == written


def test_every_conformance_case_judged_as_check_judges_it(cli, spec_problem):
    manifest = json.loads((CONFORMANCE / "manifest.json").read_text())
    assert len(manifest) > 10
    for case in manifest:
        problem = sbcorla.load_problem(CONFORMANCE / case["team"], CONFORMANCE / case["task"])
        path = CONFORMANCE / case["case"]
        report = sbcorla.check(problem, path)
        assert report.valid == case["valid"], case["case"]
        if case["valid"]:
            assert report.figures["cost"] == pytest.approx(case["cost"], abs=1e-6)
            assert report.figures["assigned"] == case["assigned"]
        else:
            assert case["rule"] in [rule for rule, _ in report.violations], case["case"]
        # The same verdict from a dict of the file.
        assert sbcorla.check(problem, json.loads(path.read_text())).valid == case["valid"]
        # And the messages `sbcorla check` prints, "  [rule] message".
        run = subprocess.run([cli, "check", "--team", str(CONFORMANCE / case["team"]), "--task",
                              str(CONFORMANCE / case["task"]), "--solution", str(path)], capture_output=True,
                             text=True)
        printed = [line.strip() for line in run.stdout.splitlines() if line.startswith("  [")]
        assert printed == report.messages, case["case"]


def test_check_messages_on_an_invalid_solution(spec_problem):
    report = sbcorla.check(spec_problem, CONFORMANCE / "cases" / "invalid_subject_laundering.json")
    assert not report.valid
    assert report.messages and all(m.startswith("[") for m in report.messages)
    assert any(m.startswith("[subject] ") for m in report.messages)
    d = report.to_dict()
    assert d["valid"] is False and d["complete"] is False
    assert [v["rule"] for v in d["violations"]] == [rule for rule, _ in report.violations]
    # Loaded as a Solution, the graph still breaks the rule; check judges it the same way.
    s = sbcorla.Solution.load(spec_problem, CONFORMANCE / "cases" / "invalid_subject_laundering.json")
    assert sbcorla.check(spec_problem, s).messages == report.messages


def test_reported_figures_are_checked(example):
    d = json.loads((EXAMPLE / "solution.json").read_text())
    d["cost"] = 16.0
    report = sbcorla.check(example, d)
    assert not report.valid and [rule for rule, _ in report.violations] == ["figures"]


def test_unknown_names_are_reference_violations(example):
    d = json.loads((EXAMPLE / "solution.json").read_text())
    d["nodes"][0]["robot"] = "r9"
    report = sbcorla.check(example, d)
    assert "reference" in [rule for rule, _ in report.violations]


def test_a_solution_checked_against_another_problem_object(example):
    s = sbcorla.Solution.load(example, EXAMPLE / "solution.json")
    same = sbcorla.load_problem(EXAMPLE / "team.yaml", EXAMPLE / "task.yaml")
    assert sbcorla.check(same, s).valid
    tight = example.with_limits(max_subteam=2)
    assert "mss" in [rule for rule, _ in sbcorla.check(tight, s).violations]


def test_empty_solution(example):
    s = sbcorla.Solution.empty(example)
    assert s.figures == {"assigned": [], "complete": False, "cost": 0.0, "success_probability": 1.0}
    assert sbcorla.check(example, s).valid


def test_dot_and_graph_data(example):
    s = sbcorla.Solution.load(example, EXAMPLE / "solution.json")
    dot = s.to_dot()
    assert dot.startswith("digraph") and "r5" in dot
    nodes, edges = sbcorla.graph_data(s)
    ids = [n for n, _ in nodes]
    assert len(ids) == s.node_count + 5 and "goal:r1" in ids and "p3" in ids
    assert len(edges) == s.edge_count
    attrs = dict(nodes)
    assert attrs["goal:r1"] == {"kind": "goal", "robot": "r1", "assigned": True}
    assert attrs["p3"]["schema"] == "ps1_gps"
    links = [(a, b) for a, b, e in edges if e["link"]]
    assert ("o3", "i5") in links


def test_to_networkx(example):
    nx = pytest.importorskip("networkx")
    g = sbcorla.to_networkx(sbcorla.Solution.load(example, EXAMPLE / "solution.json"))
    assert isinstance(g, nx.DiGraph)
    assert nx.is_directed_acyclic_graph(g)
    assert g.nodes["goal:r5"]["assigned"]
