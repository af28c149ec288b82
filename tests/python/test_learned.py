"""What the module learns and keeps: repositories opened by location, learning into them,
the chunk searches reading them (the same plans as the command's), the exchange format, the
online session (every plan valid) and the simulator (the command's rows)."""

import csv
import json
import subprocess

import pytest

import sbcorla
from conftest import EXAMPLE

# EL small enough for a test, deterministic by its seed and generation budget.
EL = {"population": 60, "generations": 8, "seed": 1, "threads": 1, "stop_when_complete": False}


@pytest.fixture()
def learned(tmp_path):
    """A repository learned from A-8 (seed 3), and its path."""
    path = tmp_path / "scs.db"
    repo = sbcorla.Repository(path)
    out = sbcorla.learn(sbcorla.generate("A", 8, 3), repo, params=EL)
    assert out["chunks_harvested"] > 0
    assert out["chunks"]["added"] == out["chunks_harvested"]
    assert len(repo) == out["chunks_harvested"]
    return repo, path


def test_learning_stores_the_chunks_of_a_valid_plan_and_again_adds_nothing(learned):
    repo, _ = learned
    problem = sbcorla.generate("A", 8, 3)
    again = sbcorla.learn(problem, repo, params=EL)
    assert again["chunks"]["added"] == 0
    assert again["chunks"]["present"] == again["chunks_harvested"]
    solution = sbcorla.Solution.from_dict(problem, again["solution"])
    assert sbcorla.check(problem, solution).valid
    chunks = repo.chunks()
    assert len(chunks) == len(repo)
    assert all(c["usage"]["harvested"] >= 2 for c in chunks)
    by_output = repo.chunks(output=chunks[0]["output"])
    assert by_output and all(c["output"] == chunks[0]["output"] for c in by_output)


def test_eca_reads_the_repository_and_gives_the_commands_plan(learned, tmp_path, cli):
    repo, path = learned
    problem = sbcorla.generate("A", 10, 4)
    result = sbcorla.solve(problem, algo="eca", repo=repo, trials=50, time_limit=30)
    assert sbcorla.check(problem, result.solution).valid
    assert result.stats["chunk_use"]["recorded"] >= 0
    problem.write(tmp_path / "team", "")
    out = tmp_path / "eca.json"
    subprocess.run([cli, "solve", "--team", str(tmp_path / "team" / "team.yaml"), "--task",
                    str(tmp_path / "team" / "task.yaml"), "--algo", "eca", "--repo", str(path), "--trials", "50",
                    "--out", str(out)], check=True, capture_output=True)
    command = json.loads(out.read_text())
    assert command["nodes"] == result.solution.to_dict()["nodes"]
    assert command["edges"] == result.solution.to_dict()["edges"]
    # By location, as --repo; the uses are counted in the store.
    used_before = sum(c["usage"]["used"] for c in repo.chunks())
    by_location = sbcorla.solve(problem, algo="eca", repo=str(path), trials=50, time_limit=30)
    assert by_location.solution.to_dict()["nodes"] == result.solution.to_dict()["nodes"]
    assert sum(c["usage"]["used"] for c in repo.chunks()) > used_before


def test_a_missing_or_foreign_repository_is_refused(tmp_path):
    problem = sbcorla.generate("A", 5, 1)
    with pytest.raises(ValueError, match=r"no such repository"):
        sbcorla.solve(problem, algo="eca", repo=tmp_path / "none.db")
    assert not (tmp_path / "none.db").exists()
    with pytest.raises(ValueError, match=r"needs a chunk repository"):
        sbcorla.solve(problem, algo="eca")
    with pytest.raises(ValueError, match=r"reads no repository"):
        sbcorla.solve(problem, algo="ca", repo=tmp_path / "none.db")
    (tmp_path / "text.db").write_text("not a repository\n" * 100)
    with pytest.raises(RuntimeError):
        sbcorla.Repository(tmp_path / "text.db", writable=False)
    with pytest.raises(ValueError, match=r"nosuch"):
        sbcorla.Repository("nosuch://host/db")
    with pytest.raises(TypeError):
        sbcorla.learn(problem, str(tmp_path / "x.db"))


def test_the_exchange_format_moves_a_repository_losslessly(learned, tmp_path):
    repo, _ = learned
    for fmt in ("json", "text"):
        copy = sbcorla.Repository(tmp_path / f"copy-{fmt}.db")
        copy.import_(repo.export(fmt), source=f"export.{fmt}")
        assert len(copy) == len(repo)
        assert copy.coalition_count == repo.coalition_count
        def bodies(r):  # a chunk's edges are a set (its key orders them)
            return [json.dumps({k: (sorted(v, key=json.dumps) if k == "edges" else v)
                                for k, v in c.items() if k != "usage"}, sort_keys=True) for c in r.chunks()]
        assert bodies(copy) == bodies(repo)
        if fmt == "json":  # every usage figure travels with the JSON (sbcorla-chunks/2)
            assert [c["usage"] for c in copy.chunks()] == [c["usage"] for c in repo.chunks()]
            assert copy.export("json") == repo.export("json")
    with pytest.raises(sbcorla.InputError, match=r"bad.json:1"):
        sbcorla.Repository(tmp_path / "bad.db").import_("{not json", source="bad.json")


def test_prune_dry_run_changes_nothing(learned):
    repo, _ = learned
    before = len(repo)
    report = repo.prune(capacity=1, dry_run=True)
    assert report["kept"] <= before
    assert len(repo) == before
    repo.prune(capacity=1)
    assert len(repo) == report["kept"]


def test_the_online_session_sends_valid_plans_and_goes_on_after_a_bad_event(example):
    session = sbcorla.online_session(example, algo="ca", params={"trials": 20})
    first = session.plan
    assert first["type"] == "plan" and first["version"] == 1
    assert [s["cause"] for s in session.pending()] == ["start"]  # what was sent before any event
    sent = session.submit(json.dumps({"event": "leave", "robot": "r3"}))
    assert sent and all(s["type"] == "plan" for s in sent)
    assert sent[0]["cause"] == "leave r3"
    now = session.problem
    assert "r3" not in now.robot_ids
    for plan in sent:
        assert "r3" not in plan["assigned"]
        assert sbcorla.check(now, sbcorla.Solution.from_dict(now, plan["solution"])).valid
    with pytest.raises(ValueError, match=r"<event>:2"):
        session.submit(json.dumps({"event": "leave", "robot": "nobody"}))
    # The session goes on after the refused event.
    again = session.submit(json.dumps({"event": "leave", "robot": "r4"}))
    assert again and again[0]["cause"] == "leave r4"
    session.finish()
    with pytest.raises(ValueError, match=r"forgetting must be in \(0, 1\], got 1.3"):
        sbcorla.online_session(example, algo="ca", forgetting=1.3)


def test_simulate_gives_the_commands_rows(tmp_path, cli):
    scenario = tmp_path / "s.yaml"
    scenario.write_text("generate: {app: A, robots: 6, seed: 1}\nepisodes: 3\nseed: 2\n")
    rows = sbcorla.simulate(scenario, mode="none")
    assert [r["episode"] for r in rows] == [1, 2, 3]
    out = tmp_path / "s.csv"
    subprocess.run([cli, "simulate", "--scenario", str(scenario), "--modes", "none", "--out", str(out)], check=True,
                   capture_output=True)
    command = list(csv.DictReader(out.open()))
    assert [int(r["served"]) for r in command] == [r["served"] for r in rows]
    assert [int(r["missions_succeeded"]) for r in command] == [r["missions_succeeded"] for r in rows]
    with pytest.raises(ValueError, match=r"mode must be"):
        sbcorla.simulate(scenario, mode="psychic")
