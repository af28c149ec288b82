"""examples/python/dissertation.py runs and draws a PNG."""

import subprocess
import sys

import pytest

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
