"""examples/python/dissertation.py runs and draws a PNG."""

import subprocess
import sys

import pytest

import sbcorla

from conftest import REPO


def test_the_dissertation_example_draws_a_png(tmp_path):
    pytest.importorskip("matplotlib")
    pytest.importorskip("networkx")
    out = tmp_path / "dissertation.png"
    run = subprocess.run([sys.executable, str(REPO / "examples" / "python" / "dissertation.py"), str(out)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "check: valid" in run.stdout
    assert "5 of 5 robots assigned, cost 17" in run.stdout  # the portfolio finds the optimum
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_learn_and_reuse_loop_serves_unseen_teams_from_its_chunks(tmp_path):
    repo = tmp_path / "scs.db"
    run = subprocess.run([sys.executable, "-W", "ignore", str(REPO / "examples" / "python" / "learn_and_reuse.py"), "A",
                          str(repo), "0.3"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert sum(line.startswith("learn A-8") for line in lines) == 3
    assert [line.split()[1] for line in lines if line.startswith("A-")] == ["eca", "eca2", "eca3", "ca"] * 2
    assert "A-25 eca    25 of 25 served" in run.stdout  # the chunks of 8-robot teams serve an unseen 25
    assert len(sbcorla.Repository(repo, writable=False)) > 0  # the repository was kept
