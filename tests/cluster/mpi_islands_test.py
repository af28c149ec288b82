#!/usr/bin/env python3
"""EL's islands over MPI ranks: `mpirun -np N sbcorla solve --algo el --islands 4` writes the
solution file that one process writes with 1 and 2 threads (times and thread counts aside),
and `mpirun -np 2 sbcorla learn --islands 4` stores and writes what one process does, rank 0
alone writing. Exits 77 (skipped) without mpirun or in a build without MPI.

Usage: mpi_islands_test.py SBCORLA_CLI WITH_MPI(ON/OFF)
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

SKIP = 77


def stripped(value):
    """The solution file without what may differ between equal runs: times, threads."""
    if isinstance(value, dict):
        return {k: stripped(v) for k, v in value.items()
                if not k.endswith(("_s", "_seconds")) and k != "threads"}
    if isinstance(value, list):
        return [stripped(v) for v in value]
    return value


def trace_rows(path):
    """The trace CSV without its elapsed_s column."""
    with open(path) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    drop = rows[0].index("elapsed_s")
    return [[c for i, c in enumerate(r) if i != drop] for r in rows]


def run(cmd, env):
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        sys.exit(f"failed ({done.returncode}): {' '.join(cmd)}\n{done.stdout}\n{done.stderr}")
    return done.stdout


def main():
    cli, with_mpi = sys.argv[1], sys.argv[2]
    mpirun = shutil.which("mpirun")
    if not mpirun:
        print("skipped: no mpirun (Debian: openmpi-bin)")
        return SKIP
    if with_mpi.upper() not in ("ON", "1", "TRUE", "YES"):
        print("skipped: this build has no MPI (SBCORLA_WITH_MPI=OFF)")
        return SKIP
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    launch = [mpirun, "--oversubscribe", "-np"]
    with tempfile.TemporaryDirectory() as tmp:
        team = os.path.join(tmp, "a10")
        run([cli, "generate", "--app", "A", "--robots", "10", "--seed", "3", "--out", team], env)
        el = ["--team", os.path.join(team, "team.yaml"), "--task", os.path.join(team, "task.yaml"),
              "--islands", "4", "--seed", "7", "-p", "16", "-g", "8", "--migration-interval", "3",
              "--migrants", "2", "--keep-going"]

        def solve(prefix, threads, name):
            out = os.path.join(tmp, name)
            run(prefix + [cli, "solve", "--algo", "el", "--time-limit", "100", "--threads", str(threads),
                          "--out", out] + el, env)
            with open(out) as f:
                return stripped(json.load(f))

        expected = solve([], 1, "one-1.json")
        assert expected["stats"]["islands"] == 4, expected["stats"]
        assert solve([], 2, "one-2.json") == expected, "1 and 2 threads differ"
        for ranks in (2, 3):
            got = solve(launch + [str(ranks)], 1, f"mpi-{ranks}.json")
            assert got == expected, f"{ranks} ranks differ from one process:\n{got}\n{expected}"

        def learn(prefix, name):
            repo = os.path.join(tmp, name + ".db")
            out, trace = os.path.join(tmp, name + ".json"), os.path.join(tmp, name + ".csv")
            printed = run(prefix + [cli, "learn", "--repo", repo, "--out", out, "--trace", trace] + el, env)
            with open(out) as f:
                return stripped(json.load(f)), trace_rows(trace), printed

        one, one_trace, one_printed = learn([], "learn-one")
        two, two_trace, two_printed = learn(launch + ["2"], "learn-two")
        assert two == one, "learn over 2 ranks wrote another solution"
        assert two_trace == one_trace, "learn over 2 ranks wrote another trace"
        harvested = [line for line in one_printed.splitlines() if line.startswith("harvested")]
        assert harvested and [line.replace("learn-one", "learn-two") for line in harvested] == \
            [line for line in two_printed.splitlines() if line.startswith("harvested")], two_printed
        assert two_printed.count("harvested") == one_printed.count("harvested"), "a rank other than 0 printed"
    print("mpirun runs of EL's islands match the runs of one process")
    return 0


if __name__ == "__main__":
    sys.exit(main())
