"""sbcorla.solve: the command's semantics (same seed, same solution), every algorithm's
answer validated, stats, progress, starts."""

import json
import subprocess

import warnings

import pytest

import sbcorla
from conftest import EXAMPLE

STATS_KEYS = {"first_solution_s", "best_solution_s", "elapsed_s", "iterations", "improvements", "stopped_by",
              "status"}


def _without_stats(d):
    return {k: v for k, v in d.items() if k != "stats"}


def _cli_solve(cli, team, task, out, *args):
    subprocess.run([cli, "solve", "--team", str(team), "--task", str(task), "--out", str(out), *args], check=True,
                   capture_output=True)
    return json.loads(out.read_text())


@pytest.mark.parametrize("algo,args", [("ra", {"seed": 5, "trials": 200}), ("ca", {"trials": 30}),
                                       ("sensors", {"seed": 2, "trials": 5})])
def test_same_seed_same_solution_as_the_command(cli, tmp_path, algo, args):
    problems = {"example": (EXAMPLE / "team.yaml", EXAMPLE / "task.yaml")}
    generated = sbcorla.generate("A", 8, 4)
    generated.write(tmp_path / "A8")
    problems["A8"] = (tmp_path / "A8" / "team.yaml", tmp_path / "A8" / "task.yaml")
    for name, (team, task) in problems.items():
        flags = ["--algo", algo, "--time-limit", "60"]
        for k, v in args.items():
            flags += [f"--{k}", str(v)]
        from_cli = _cli_solve(cli, team, task, tmp_path / f"{name}-{algo}.json", *flags)
        problem = sbcorla.load_problem(team, task)
        result = sbcorla.solve(problem, algo=algo, time_limit=60, **args)
        assert result.stopped_by != "time_limit"
        assert _without_stats(result.solution.to_dict()) == _without_stats(from_cli), name
        assert set(result.stats) == set(from_cli["stats"]), name
        assert result.stats["iterations"] == from_cli["stats"]["iterations"]
        assert result.stats["status"] == from_cli["stats"]["status"]


def test_result_figures_and_stats(example):
    r = sbcorla.solve(example, algo="ra", seed=5, trials=200)
    assert r.algorithm == "ra" and r.status in ("feasible", "optimal")
    assert r.complete and r.assigned == example.robot_ids
    assert r.cost == pytest.approx(r.solution.figures["cost"])
    assert r.figures == r.solution.figures
    assert STATS_KEYS <= set(r.stats) and r.stats["status"] == r.status
    assert r.stats == r.solution.stats == r.solution.to_dict()["stats"]
    assert r.stopped_by == "iteration_limit" and r.stats["iterations"] == 200
    assert r.elapsed == r.stats["elapsed_s"]
    assert r.summary.startswith("first solution ") and "200 orderings" in r.summary  # RA's own line
    assert sbcorla.check(example, r.solution).valid
    again = sbcorla.solve(example, algo="ra", seed=5, trials=200)
    assert again.solution.to_dict()["nodes"] == r.solution.to_dict()["nodes"]


def test_the_exact_solver_proves_the_optimum(example):
    r = sbcorla.solve(example, algo="exact", time_limit=20)
    assert r.status == "optimal" and r.cost == pytest.approx(17.0)
    assert r.bound is not None and r.bound["assigned_upper"] == 5
    assert r.bound["cost_lower"] == pytest.approx(17.0)


def test_a_start_solution_or_file(example):
    hand = sbcorla.Solution.load(example, EXAMPLE / "solution.json")
    for start in (hand, EXAMPLE / "solution.json"):
        r = sbcorla.solve(example, algo="sensors", start=start, seed=1, trials=2, time_limit=10)
        assert r.complete and r.cost <= 17.0 + 1e-9
        assert sbcorla.check(example, r.solution).valid


def test_time_limit_counts_and_stops(example):
    p = sbcorla.generate("A", 12, 2)
    r = sbcorla.solve(p, algo="ra", trials=10**9, time_limit=0.3)
    assert r.stopped_by == "time_limit"
    assert sbcorla.check(p, r.solution).valid
    zero = sbcorla.solve(p, algo="ra", trials=10**9, time_limit=0)
    assert zero.stopped_by == "time_limit" and sbcorla.check(p, zero.solution).valid


def _needs_no_repository():
    return [a["name"] for a in sbcorla.algorithms() if not a["needs_repository"]]


def test_algorithms_come_from_the_registry():
    algos = sbcorla.algorithms()
    names = [a["name"] for a in algos]
    assert {"ca", "ra", "el", "exact", "hybrid", "sensors"} <= set(names)
    ra = next(a for a in algos if a["name"] == "ra")
    trials = next(p for p in ra["parameters"] if p["key"] == "trials")
    assert trials["type"] == "integer" and trials["default"] == 10000
    assert all(a["summary"] for a in algos)
    needing = [a["name"] for a in algos if a["needs_repository"]]
    for name in needing:
        with pytest.raises(ValueError, match="needs a chunk repository"):
            sbcorla.solve(sbcorla.generate("A", 3, 1), algo=name)


def test_search_warnings_become_python_warnings(tmp_path, monkeypatch):
    with pytest.warns(RuntimeWarning, match=r"^el: generation 0: a pruned individual costs .* more than MAX_COST"):
        sbcorla.solve(sbcorla.generate("B", 5, 1), algo="el", time_limit=0.3)
    # ECA v.2 given a repository that does not exist runs without chunks, as the command warns;
    # nothing is created, and without one (the module has no working-directory default) it
    # runs without chunks and says nothing.
    monkeypatch.chdir(tmp_path)
    with pytest.warns(RuntimeWarning, match=r"^eca2: none.db: --repo: no such repository; eca2 runs without chunks"):
        r = sbcorla.solve(sbcorla.generate("A", 5, 1), algo="eca2", time_limit=2, repo="none.db")
    assert r.complete
    assert not (tmp_path / "none.db").exists()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert sbcorla.solve(sbcorla.generate("A", 5, 1), algo="eca2", time_limit=2).complete


@pytest.mark.parametrize("app", ["A", "B", "C", "D"])
@pytest.mark.filterwarnings("ignore:el. generation:RuntimeWarning")
@pytest.mark.filterwarnings("ignore:eca2. scs.db. no such repository:RuntimeWarning")
def test_every_solver_gives_valid_solutions(app, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # away from any scs.db
    problem = sbcorla.generate(app, 5, 1)
    for algo in _needs_no_repository():
        r = sbcorla.solve(problem, algo=algo, time_limit=0.3)
        report = sbcorla.check(problem, r.solution)
        assert report.valid, (app, algo, report.messages)
        assert r.status in ("optimal", "feasible", "infeasible", "timeout")
        assert r.assigned == report.figures["assigned"]
        # and the file it writes reads back as the same solution
        assert sbcorla.Solution.from_json(problem, r.solution.to_json()).to_json() == r.solution.to_json()


def test_progress_is_called_with_increasing_times():
    p = sbcorla.generate("A", 10, 1)
    calls = []
    r = sbcorla.solve(p, algo="hybrid", time_limit=1.2, seed=1,
                      progress=lambda *args: calls.append(args))
    assert calls, "no progress report"
    times = [c[0] for c in calls]
    assert times == sorted(times)
    for elapsed, source, assigned, cost in calls:
        assert isinstance(elapsed, float) and isinstance(source, str) and isinstance(assigned, int)
        assert cost is None or isinstance(cost, float)
    assert any(c[1] for c in calls), "the portfolio names its members"
    best = max(calls, key=lambda c: (c[2], -(c[3] or 0)))
    assert best[2] <= len(r.assigned)
    assert sbcorla.check(p, r.solution).valid


def test_a_progress_exception_ends_the_solve():
    p = sbcorla.generate("A", 15, 1)

    def stop(*_):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        sbcorla.solve(p, algo="ra", trials=10**9, time_limit=60, progress=stop)
