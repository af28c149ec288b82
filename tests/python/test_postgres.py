"""The module with a PostgreSQL repository (issue 34): learn into it, solve from it with ECA
(the uses counted in it), also through a location with a password. The server is the tests'
(tests/support/pg_server.sh, the ctest fixture pg_server): SBCORLA_TEST_PG_STATE names its
state directory, or SBCORLA_TEST_POSTGRES a location; skipped without one."""

import glob
import os
import pathlib
import subprocess
import uuid

import pytest

import sbcorla

EL = {"population": 40, "generations": 4, "seed": 1, "threads": 1, "stop_when_complete": False}


def server():
    location = os.environ.get("SBCORLA_TEST_POSTGRES")
    if location:
        return location
    state = os.environ.get("SBCORLA_TEST_PG_STATE")
    if not state:
        pytest.skip("no PostgreSQL server for the tests (run through ctest: the fixture pg_server starts one)")
    state = pathlib.Path(state)
    if (state / "skip").exists():
        pytest.skip("no PostgreSQL server for the tests: " + (state / "skip").read_text().strip())
    return (state / "location").read_text().strip()


def psql():
    found = sorted(glob.glob("/usr/lib/postgresql/*/bin/psql")) + ["/usr/bin/psql"]
    return next((p for p in found if os.path.exists(p)), None)


def fresh(base):
    return f"{base}?schema=py_{uuid.uuid4().hex[:12]}"


def test_learn_into_a_postgresql_repository_and_solve_from_it():
    location = fresh(server())
    repo = sbcorla.Repository(location)
    out = sbcorla.learn(sbcorla.generate("A", 8, 3), repo, params=EL)
    assert out["chunks_harvested"] > 0
    assert len(repo) == out["chunks"]["added"] > 0
    problem = sbcorla.generate("A", 10, 4)
    result = sbcorla.solve(problem, algo="eca", repo=repo, trials=30, time_limit=30)
    assert sbcorla.check(problem, result.solution).valid
    assert sum(c["usage"]["used"] for c in sbcorla.Repository(location, writable=False).chunks()) > 0
    assert sbcorla.Repository(location, writable=False).location == location


def test_a_location_with_a_password_is_opened_again_with_it_and_never_shown():
    base = server()
    client = psql()
    if client is None:
        pytest.skip("no psql to create a role with a password")
    subprocess.run([client, base, "-q", "-c",
                    "DO $$BEGIN CREATE ROLE sbcorla_pw LOGIN PASSWORD 'Right-pw-42'; EXCEPTION WHEN "
                    "duplicate_object OR unique_violation THEN NULL; END$$",
                    "-c", "GRANT CREATE ON DATABASE postgres TO sbcorla_pw"], check=True, capture_output=True)
    location = fresh(base.replace("sbcorla@", "sbcorla_pw:Right-pw-42@"))
    repo = sbcorla.Repository(location)
    assert "Right-pw-42" not in repo.location and "***" in repo.location
    out = sbcorla.learn(sbcorla.generate("A", 8, 3), repo, params=EL)  # opens it again to write
    assert out["chunks"]["added"] > 0
    with pytest.raises(Exception) as wrong:
        sbcorla.Repository(location.replace("Right-pw-42", "Wrong-pw-77"))
    assert "Wrong-pw-77" not in str(wrong.value) and "password authentication failed" in str(wrong.value)
