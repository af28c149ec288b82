"""`mpirun ... sbcorla experiment`: a study's runs over MPI ranks, against the same study in one process.

Run by ctest with SBCORLA_CLI (the command) and SBCORLA_WITH_MPI (1 when it was built with MPI);
skipped, with the reason, where mpirun is missing.
"""

import csv
import os
import pathlib
import shutil
import signal
import subprocess
import time

import pytest

CLI = os.environ.get("SBCORLA_CLI", "build/bin/sbcorla")
WITH_MPI = os.environ.get("SBCORLA_WITH_MPI", "1") == "1"
DATA = pathlib.Path(__file__).resolve().parents[1] / "data" / "experiments"
MPIRUN = shutil.which("mpirun")
# We may be root (containers, CI): OpenMPI refuses it unless told; --oversubscribe: more ranks than cores.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")

pytestmark = pytest.mark.skipif(MPIRUN is None, reason="mpirun not found (Debian: openmpi-bin)")

# An EL study whose runs each last their time limit: long enough to be interrupted.
SLOW_STUDY = """study: slow
quick:
  - kind: solve
    apps: [A]
    robots: [10]
    seeds: [1, 2, 3, 4, 5, 6, 7, 8]
    algorithms: [el]
    params: {stop_when_complete: false, generations: 1000000, no_improvement: 1000000, population: 40}
    time_limit: 1.5
"""


def mpirun(n, *args, **kw):
    return subprocess.run([MPIRUN, "--oversubscribe", "-np", str(n), CLI, *args], env=ENV, capture_output=True,
                          text=True, timeout=300, **kw)


def single(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)


def read(path):
    """The header, and the rows by their identity (the first nine cells), with every time cell blanked."""
    rows = list(csv.reader(open(path, newline="")))
    header, body = rows[0], rows[1:]
    times = {i for i, c in enumerate(header) if c.endswith("_s")}
    by_key = {}
    for row in body:
        assert len(row) == len(header), row
        key = tuple(row[:9])
        assert key not in by_key, f"run written twice: {key}"
        by_key[key] = [("" if i in times else v) for i, v in enumerate(row)]
    return header, by_key, len(body)


@pytest.mark.skipif(not WITH_MPI, reason="this sbcorla was built without MPI")
def test_the_rows_over_three_ranks_are_those_of_one_process(tmp_path):
    study = DATA / "mpi_study.yaml"
    one = single("experiment", "--study", str(study), "--out", str(tmp_path / "one.csv"), "--jobs", "1")
    assert one.returncode == 0, one.stderr
    ranks = mpirun(3, "experiment", "--study", str(study), "--out", str(tmp_path / "mpi.csv"))
    assert ranks.returncode == 0, ranks.stdout + ranks.stderr
    assert "on 2 MPI ranks" in ranks.stdout
    h1, rows1, n1 = read(tmp_path / "one.csv")
    h2, rows2, n2 = read(tmp_path / "mpi.csv")
    assert h1 == h2
    assert n1 == n2 == 33
    assert rows1.keys() == rows2.keys()
    for key in rows1:
        assert rows1[key] == rows2[key], key
    assert all(r[h1.index("valid")] == "true" for r in rows2.values())


@pytest.mark.skipif(not WITH_MPI, reason="this sbcorla was built without MPI")
def test_an_interrupted_study_resumes_over_ranks_or_in_one_process(tmp_path):
    study = tmp_path / "slow.yaml"
    study.write_text(SLOW_STUDY)
    out = tmp_path / "slow.csv"
    proc = subprocess.Popen([MPIRUN, "--oversubscribe", "-np", "3", CLI, "experiment", "--study", str(study), "--out",
                             str(out)], env=ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Two rounds of runs on two ranks take 3 s: interrupt in the second.
    time.sleep(2.5)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode != 0
    _, rows, n = read(out)
    assert 0 < n < 8, stdout + stderr  # what finished is there, whole; what was in flight is not
    # Half the rest over ranks, the rest in one process: every run once.
    resumed = mpirun(3, "experiment", "--study", str(study), "--out", str(out))
    assert resumed.returncode == 0, resumed.stderr
    _, rows, n = read(out)
    assert n == 8 and len(rows) == 8
    again = single("experiment", "--study", str(study), "--out", str(out))
    assert again.returncode == 0 and "0 to run" in again.stdout


@pytest.mark.skipif(not WITH_MPI, reason="this sbcorla was built without MPI")
def test_a_tune_over_ranks_chooses_and_reports_as_in_one_process(tmp_path):
    tune = DATA / "mpi_tune.yaml"
    one = single("tune", "--study", str(tune), "--out", str(tmp_path / "one" / "t.csv"), "--jobs", "1")
    assert one.returncode == 0, one.stderr
    ranks = mpirun(3, "tune", "--study", str(tune), "--out", str(tmp_path / "mpi" / "t.csv"))
    assert ranks.returncode == 0, ranks.stdout + ranks.stderr
    _, rows1, n1 = read(tmp_path / "one" / "t.csv")
    _, rows2, n2 = read(tmp_path / "mpi" / "t.csv")
    assert n1 == n2 > 0 and rows1 == rows2
    for name in ("t-best.yaml", "t-summary.txt", "t-study.yaml"):
        assert (tmp_path / "one" / name).read_text() == (tmp_path / "mpi" / name).read_text(), name


@pytest.mark.skipif(not WITH_MPI, reason="this sbcorla was built without MPI")
def test_a_bad_study_ends_every_rank(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("study: bad\nquick:\n  - kind: solve\n    apps: [Z]\n")
    res = mpirun(3, "experiment", "--study", str(bad), "--out", str(tmp_path / "bad.csv"))
    assert res.returncode == 2, res.stdout + res.stderr
    assert "bad.yaml:4" in res.stderr
    assert not (tmp_path / "bad.csv").exists()


def test_a_command_that_does_not_use_ranks_refuses_to_run_under_mpirun(tmp_path):
    res = mpirun(2, "generate", "--app", "A", "--robots", "5", "--seed", "1", "--out", str(tmp_path / "t.yaml"))
    assert res.returncode == 2
    assert "does not share its work among MPI ranks" in res.stderr
    assert not (tmp_path / "t.yaml").exists()


@pytest.mark.skipif(WITH_MPI, reason="this sbcorla was built with MPI")
def test_built_without_mpi_a_study_refuses_to_run_as_one_of_several_ranks(tmp_path):
    res = mpirun(2, "experiment", "--study", str(DATA / "mpi_study.yaml"), "--out", str(tmp_path / "x.csv"))
    assert res.returncode != 0
    assert "built without MPI" in res.stderr
    assert not (tmp_path / "x.csv").exists()
