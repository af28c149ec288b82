#!/usr/bin/env python3
"""The learning loop of SB-CoRLA from Python: EL plans offline for a few small teams of an
application and their chunks go into a repository; then teams never seen, larger, are
solved online from those chunks (ECA, ECA v.2, ECA3) and, for comparison, from scratch (CA).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/learn_and_reuse.py [APP] [REPO] [SECONDS]

APP is A-D (default A); REPO the repository to create or add to (default, or "-": a temporary
one); SECONDS each online search's time limit (default 5).
Each line gives the robots served, the cost and the time to the first solution."""

import pathlib
import sys
import tempfile

import sbcorla

# A generation budget and a seed: the same chunks on every run.
EL = {"population": 100, "generations": 30, "seed": 1, "stop_when_complete": False}


def main() -> int:
    app = sys.argv[1] if len(sys.argv) > 1 else "A"
    with tempfile.TemporaryDirectory() as scratch:
        given = sys.argv[2] if len(sys.argv) > 2 else "-"
        location = str(pathlib.Path(scratch) / "scs.db") if given == "-" else given
        seconds = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
        repo = sbcorla.Repository(location)
        for seed in (1, 2, 3):
            out = sbcorla.learn(sbcorla.generate(app, 8, seed), repo, params=EL)
            print(f"learn {app}-8 seed {seed}: {out['assigned']} of 8 served, cost {out['cost']:.6g}; "
                  f"chunks {out['chunks']['added']} new, {out['chunks']['present']} known "
                  f"({len(repo)} in {repo.location}, {repo.coalition_count} coalitions)")
        for robots in (25, 50):
            problem = sbcorla.generate(app, robots, 100 + robots)
            for algo in ("eca", "eca2", "eca3", "ca"):
                uses_store = algo != "ca"
                result = sbcorla.solve(problem, algo=algo, repo=repo if uses_store else None, time_limit=seconds)
                assert sbcorla.check(problem, result.solution).valid
                first = result.stats["first_solution_s"]
                print(f"{app}-{robots} {algo:<5} {len(result.assigned):>3} of {robots} served, cost "
                      f"{result.cost:10.6g}, first solution "
                      f"{'none' if first < 0 else f'{first * 1000:.2f} ms'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
