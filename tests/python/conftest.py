"""Shared fixtures of the Python module's tests (tests/python). ctest runs them with
PYTHONPATH set to the build tree's python/ and SBCORLA_CLI to the command; run by hand:
PYTHONPATH=build/python SBCORLA_CLI=build/bin/sbcorla /usr/bin/python3 -m pytest tests/python"""

import os
import pathlib
import shutil

import pytest

import sbcorla

REPO = pathlib.Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "examples" / "dissertation"
CONFORMANCE = REPO / "tests" / "data" / "conformance"


@pytest.fixture(scope="session")
def example():
    """The dissertation's example (Tables 3.1/3.2)."""
    return sbcorla.load_problem(EXAMPLE / "team.yaml", EXAMPLE / "task.yaml")


@pytest.fixture(scope="session")
def cli():
    """The path of the `sbcorla` command (SBCORLA_CLI, else on PATH); skips without one."""
    path = os.environ.get("SBCORLA_CLI") or shutil.which("sbcorla")
    if not path or not os.path.exists(path):
        pytest.skip("the sbcorla command is not available (set SBCORLA_CLI)")
    return path
