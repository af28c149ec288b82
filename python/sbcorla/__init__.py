"""SB-CoRLA from Python: multi-robot coalition planning with schema-based information sharing.

The same library as the ``sbcorla`` command, in-process::

    import sbcorla
    problem = sbcorla.load_problem("examples/dissertation/team.yaml", "examples/dissertation/task.yaml")
    result = sbcorla.solve(problem, algo="ra", seed=5, time_limit=2)
    print(result.status, result.assigned, result.cost)
    report = sbcorla.check(problem, result.solution)
    assert report.valid
    result.solution.save("solution.json")      # the file `sbcorla solve --out` writes

Problems come from files (:func:`load_problem`), texts (:func:`problem_from_yaml`,
:func:`problem_from_json`), Python data (:func:`problem_from_dict`) or the generators of the
four applications (:func:`generate`). :func:`solve` runs any registered algorithm
(:func:`algorithms`) as ``sbcorla solve`` does; :func:`check` judges a solution as
``sbcorla check`` does. Bad input raises :class:`InputError` (a :class:`ValueError`) naming the
file or text, the line and the value; a bad algorithm or parameter raises :class:`ValueError`
with the registry's message; arguments of the wrong type raise :class:`TypeError`.

See docs/python.md for threading, Ctrl-C and cancellation.
"""

from __future__ import annotations

import json as _json
import numbers as _numbers
import os as _os
import warnings as _warnings
from collections.abc import Callable as _Callable, Mapping as _Mapping
from typing import Any, Optional, Union

from . import _sbcorla
from ._sbcorla import CheckReport, InputError, Problem, Result, Solution, __version__

Cancel = _sbcorla.Cancel
OnlineSession = _sbcorla.OnlineSession

__all__ = [
    "Problem", "Solution", "Result", "CheckReport", "Cancel", "InputError", "SolveInterrupted",
    "load_problem", "problem_from_yaml", "problem_from_json", "problem_from_dict", "generate", "applications",
    "algorithms", "solve", "check", "figures", "graph_data", "to_networkx", "__version__",
    "Repository", "learn", "OnlineSession", "online_session", "simulate",
]

PathLike = Union[str, "_os.PathLike[str]"]
ProgressCallback = _Callable[[float, str, int, Optional[float]], Any]

# Names the texts of problem_from_yaml/json/dict in error messages.
_TEAM_TEXT, _TASK_TEXT = "<team>", "<task>"
_TEAM_DICT, _TASK_DICT = "<team dict>", "<task dict>"


class SolveInterrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) during :func:`solve`: the search stopped, and :attr:`result` holds the
    best solution it had found (validated; status ``feasible``, or ``timeout`` when it had
    none; ``stopped_by`` is ``cancelled``). A :class:`KeyboardInterrupt`, so that an
    interrupted script still stops unless it catches this."""

    def __init__(self, result: Result) -> None:
        super().__init__(
            f"solve interrupted after {result.elapsed:.2f} s; the best solution so far is in .result "
            f"({len(result.assigned)} robots assigned, cost {result.cost:.10g})")
        self.result = result


def _path(value: Any, what: str) -> str:
    if isinstance(value, (str, _os.PathLike)):
        return _os.fspath(value)
    raise TypeError(f"{what} must be a path (str or os.PathLike), got {type(value).__name__}")


def _text(value: Any, what: str) -> str:
    if isinstance(value, str):
        return value
    raise TypeError(f"{what} must be a str, got {type(value).__name__}")


def _problem(value: Any) -> Problem:
    if isinstance(value, Problem):
        return value
    raise TypeError(f"problem must be a sbcorla.Problem (from load_problem, generate, ...), got {type(value).__name__}")


def _count(value: Any, what: str) -> Optional[int]:
    """None, or an int >= 0 (bool refused)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Integral):
        raise TypeError(f"{what} must be an int, got {type(value).__name__}")
    if value < 0:
        raise ValueError(f"{what} must be >= 0, got {value}")
    return int(value)


def _seconds(value: Any, what: str) -> Optional[float]:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, _numbers.Real):
        raise TypeError(f"{what} must be a number, got {type(value).__name__}")
    return float(value)


def load_problem(team: PathLike, task: Optional[PathLike] = None) -> Problem:
    """Reads a problem from a team file and a task file, or from one file holding both
    (``team:`` and ``task:``) when ``task`` is None, as ``sbcorla solve --team --task`` does."""
    return _sbcorla.load_problem(_path(team, "team"), None if task is None else _path(task, "task"))


def problem_from_yaml(team_text: str, task_text: Optional[str] = None) -> Problem:
    """Parses a problem from the texts of a team file and a task file (or one combined text).
    Errors name ``<team>`` or ``<task>`` with the line."""
    task = None if task_text is None else _text(task_text, "task_text")
    return _sbcorla.problem_from_text(_text(team_text, "team_text"), _TEAM_TEXT, task, _TASK_TEXT)


def problem_from_json(team_text: str, task_text: Optional[str] = None) -> Problem:
    """Parses a problem from JSON texts of the files' structure. JSON is YAML: the same
    reader reads it, with the same rules and messages."""
    return problem_from_yaml(team_text, task_text)


def problem_from_dict(team: _Mapping[str, Any], task: Optional[_Mapping[str, Any]] = None) -> Problem:
    """A problem from Python data shaped as the files (``{"sensors": [...], "robots": [...]}``).
    The dicts are written as JSON text (one value a line) and read by the files' reader, so
    the same rules apply; errors name ``<team dict>`` or ``<task dict>``, the line of that
    text and the value."""
    for value, what in ((team, "team"), (task, "task")):
        if value is not None and not isinstance(value, _Mapping):
            raise TypeError(f"{what} must be a dict, got {type(value).__name__}")
    team_text = _json.dumps(team, indent=1)
    task_text = None if task is None else _json.dumps(task, indent=1)
    return _sbcorla.problem_from_text(team_text, _TEAM_DICT, task_text, _TASK_DICT)


def generate(app: str, robots: int, seed: int = 1) -> Problem:
    """A team of application ``app`` (``"A"`` transportation, ``"B"`` box pushing, ``"C"``
    formation, ``"D"`` limited resource) with ``robots`` robots and its task: the problem
    ``sbcorla generate --app APP --robots N --seed S`` writes."""
    app = _text(app, "app")
    robots_ = _count(robots, "robots")
    if robots_ is None:
        raise TypeError("robots must be an int, got None")
    seed_ = _count(seed, "seed")
    if seed_ is None:
        raise TypeError("seed must be an int, got None")
    return _sbcorla.generate(app, robots_, seed_)


def applications() -> list[dict[str, str]]:
    """The four applications: ``letter``, ``name``, ``summary``."""
    return _sbcorla.applications()


def algorithms() -> list[dict[str, Any]]:
    """Every registered algorithm, as ``sbcorla params`` lists them: ``name``, ``summary``,
    ``parameters`` (``key``, ``type``, ``range``, ``default``, ``help``), the parameters a
    portfolio sets when it runs it (``member_parameters``), ``needs_repository``."""
    return _sbcorla.algorithms()


def solve(problem: Problem, algo: str = "hybrid", params: Optional[_Mapping[str, Any]] = None,
          time_limit: Optional[float] = 10.0, seed: Optional[int] = None, trials: Optional[int] = None,
          memory_limit_mb: Optional[float] = None, start: Union[Solution, PathLike, None] = None,
          progress: Optional[ProgressCallback] = None, cancel: Optional[Cancel] = None,
          repo: Union["Repository", PathLike, None] = None) -> Result:
    """Runs one search as ``sbcorla solve`` does and returns the best solution found.

    ``algo`` is a registered name (:func:`algorithms`); ``params`` its parameters by their
    registry keys (the keys of ``--set KEY=VALUE``), e.g. ``{"max_placed": 2000000}``;
    ``seed``, ``trials`` and ``start`` are ``--seed``, ``--trials`` and ``--start`` (a
    :class:`Solution` of this problem or a solution file; it must be valid). ``time_limit``
    (seconds, default 10; None: no limit) counts from the call; ``memory_limit_mb`` defaults to
    half the machine's memory. The same seed gives the same solution as the command.

    The GIL is released while the search runs: other Python threads go on, and two solves in
    two threads run in parallel. ``progress(elapsed, source, assigned, cost)`` is called in
    the calling thread, with the GIL held, on each improvement and periodically (``source``:
    the portfolio member, else ``""``; ``cost`` None before any solution); an exception it
    raises stops the search and propagates. ``cancel`` (a :class:`Cancel`) ends the search
    from another thread: the best solution so far is returned, with ``stopped_by``
    ``cancelled``. Ctrl-C ends it too and raises :class:`SolveInterrupted` (a
    KeyboardInterrupt) carrying that result. Every returned solution has passed the validator.

    ``repo`` is the learned store the chunk searches read (``eca``, ``era``, ``eca3`` need one;
    ``eca2`` and ``hybrid`` use one when given): a :class:`Repository`, or its location (a
    path or ``sqlite:PATH``), as ``--repo``. A missing one is a ValueError for the first and
    a warning for the others; it is never created. The uses of the chunks a chunk search's
    plan is made of are counted in it, as the command counts them.
    """
    problem = _problem(problem)
    algo = _text(algo, "algo")
    if params is not None and not isinstance(params, _Mapping):
        raise TypeError(f"params must be a dict, got {type(params).__name__}")
    start_solution, start_file = None, None
    if isinstance(start, Solution):
        start_solution = start
    elif start is not None:
        start_file = _path(start, "start (a Solution or a solution file)")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be callable, got {type(progress).__name__}")
    if cancel is not None and not isinstance(cancel, Cancel):
        raise TypeError(f"cancel must be a sbcorla.Cancel, got {type(cancel).__name__}")
    store = repo._store if isinstance(repo, Repository) else (None if repo is None else _path(repo, "repo"))
    result, error = _sbcorla.solve(
        problem, algo, None if params is None else dict(params), _seconds(time_limit, "time_limit"),
        _count(seed, "seed"), _count(trials, "trials"), _seconds(memory_limit_mb, "memory_limit_mb"),
        start_solution, start_file, progress, cancel, store)
    if result is not None:
        for message in result.warnings:
            _warnings.warn(f"{algo}: {message}", RuntimeWarning, stacklevel=2)
        if result.out_of_memory:
            _warnings.warn(
                f"out of memory during algo {algo} after {result.elapsed:.2f} s; the result is the best solution "
                "found before it (set a lower memory_limit_mb to stop in time)", RuntimeWarning, stacklevel=2)
    if error is not None:
        if isinstance(error, KeyboardInterrupt) and result is not None:
            raise SolveInterrupted(result) from error
        raise error
    return result


def _solution_or_document(problem: Problem, solution: Any, call: str):
    if isinstance(solution, Solution):
        return _sbcorla.check_solution(problem, solution)
    if isinstance(solution, _Mapping):
        return _sbcorla.check_document_text(problem, _json.dumps(solution, indent=1), "<dict>")
    if isinstance(solution, (str, _os.PathLike)):
        return _sbcorla.check_file(problem, _os.fspath(solution))
    raise TypeError(f"{call}: solution must be a sbcorla.Solution, a dict of the solution file or its path, "
                    f"got {type(solution).__name__}")


def check(problem: Problem, solution: Union[Solution, _Mapping[str, Any], PathLike]) -> CheckReport:
    """Judges a solution as ``sbcorla check`` does: every broken rule (``messages``, as the
    command prints them, and ``violations`` as (rule, message) pairs), ``valid`` and the
    figures. ``solution`` is a :class:`Solution`, a dict of the solution file, or its path; a
    dict or a file is judged with its reported figures and recorded estimates, and names that
    do not resolve are ``reference`` violations."""
    return _solution_or_document(_problem(problem), solution, "check")


def figures(problem: Problem, solution: Solution) -> dict[str, Any]:
    """The figures of a solution for ``problem``: ``assigned`` (robot ids), ``complete``,
    ``cost``, ``success_probability`` (computed on the graph as it is, valid or not)."""
    if not isinstance(solution, Solution):
        raise TypeError(f"figures: solution must be a sbcorla.Solution, got {type(solution).__name__}")
    return _sbcorla.figures(_problem(problem), solution)


def graph_data(solution: Solution) -> tuple[list[tuple[str, dict[str, Any]]], list[tuple[str, str, dict[str, Any]]]]:
    """The solution graph as Python data: ``(nodes, edges)`` with ``nodes`` as ``(id, attributes)``
    (instances: ``kind="instance"``, ``robot``, ``schema``, ``role``, ``about``; one goal node
    ``goal:ROBOT`` per robot: ``kind="goal"``, ``robot``, ``assigned``) and ``edges`` as
    ``(from, to, {"info": type, "link": True when it crosses robots})``, the ids of the
    solution file."""
    if not isinstance(solution, Solution):
        raise TypeError(f"graph_data: solution must be a sbcorla.Solution, got {type(solution).__name__}")
    d = solution.to_dict()
    assigned = set(d["assigned"])
    robot_of: dict[str, str] = {}
    nodes: list[tuple[str, dict[str, Any]]] = []
    for n in d["nodes"]:
        robot_of[n["id"]] = n["robot"]
        nodes.append((n["id"], {"kind": "instance", "robot": n["robot"], "schema": n["schema"],
                                "role": n.get("role"), "about": n.get("about")}))
    for robot in solution.problem.robot_ids:
        goal = "goal:" + robot
        robot_of[goal] = robot
        nodes.append((goal, {"kind": "goal", "robot": robot, "assigned": robot in assigned}))
    edges = [(e["from"], e["to"], {"info": e["info"], "link": robot_of[e["from"]] != robot_of[e["to"]]})
             for e in d["edges"]]
    return nodes, edges


def to_networkx(solution: Solution):
    """The solution graph as a ``networkx.DiGraph`` (attributes as :func:`graph_data`); needs networkx."""
    import networkx  # an optional dependency: only this function needs it

    nodes, edges = graph_data(solution)
    graph = networkx.DiGraph()
    graph.add_nodes_from(nodes)
    graph.add_edges_from(edges)
    return graph


# Not yet: chunk repositories (sbcorla.Repository) and the online session
# (sbcorla.OnlineSession) come with the service layer.


class Repository:
    """A learned store (the SCS repository: first-level chunks with their usage figures, the
    coalition templates, accommodation's evidence), opened by location: a path, or
    ``sqlite:PATH`` (``sbcorla learn --repo`` takes the same). ``writable=True`` creates a
    missing one and upgrades an older one; ``writable=False`` never writes nor creates.
    Give it to :func:`solve` (``repo=``), :func:`learn` and :func:`online_session`.
    A location that names no store, or a negative ``lock_timeout``, raises
    :class:`ValueError`; a file that is not a repository, or is of a newer schema, or that
    another writer held for longer than ``lock_timeout`` seconds (default 5; a write waits
    that long for another writer, a read never), raises :class:`RuntimeError`."""

    def __init__(self, location: PathLike, writable: bool = True, lock_timeout: float = 5.0) -> None:
        self._store = _sbcorla.Repository(_path(location, "location"), bool(writable), float(lock_timeout))

    @property
    def location(self) -> str:
        """Where it lives (without a password)."""
        return self._store.location

    @property
    def writable(self) -> bool:
        return self._store.writable

    @property
    def schema_version(self) -> int:
        return self._store.schema_version

    def __len__(self) -> int:
        """The number of first-level chunks."""
        return self._store.chunk_count

    @property
    def coalition_count(self) -> int:
        """The number of coalition templates (the third level)."""
        return self._store.coalition_count

    def harvest(self, problem: Problem, solution: Solution) -> dict[str, dict[str, int]]:
        """Stores the chunks and coalition templates of a valid ``solution`` of ``problem`` (as
        ``sbcorla chunks harvest``): ``{"chunks": {"added", "present"}, "coalitions": {...}}``.
        An invalid solution raises :class:`ValueError`."""
        if not isinstance(solution, Solution):
            raise TypeError(f"harvest: solution must be a sbcorla.Solution, got {type(solution).__name__}")
        return self._store.harvest(_problem(problem), solution)

    def chunks(self, output: Optional[str] = None, robot_type: Optional[str] = None) -> list[dict[str, Any]]:
        """The stored chunks (as ``chunks export`` writes each, with its ``usage``), in storage
        order, those giving ``output`` and/or received by ``robot_type`` when given."""
        return self._store.chunks(output or "", robot_type or "")

    def relevant(self, problem: Problem) -> list[dict[str, Any]]:
        """The chunks a chunk search reads for ``problem``: of its task's types, whose roles its
        robots can play (the repository's index)."""
        return self._store.relevant(_problem(problem))

    def prune(self, capacity: Optional[int] = None, dry_run: bool = False) -> dict[str, Any]:
        """Removes dominated chunks, then the least useful beyond ``capacity``, and coalition
        templates a cheaper one of the same shape makes useless (as ``sbcorla chunks prune``);
        ``dry_run`` only says what would go."""
        return self._store.prune(_count(capacity, "capacity"), bool(dry_run))

    def export(self, format: str = "json") -> str:
        """The whole repository in the exchange format: JSON (``sbcorla-chunks/2``: the chunks
        with their usage figures, the coalitions and accommodation's evidence) or ``text`` (the
        dissertation's Figure 4.2), as ``sbcorla chunks export`` writes it."""
        if format not in ("json", "text"):
            raise ValueError(f"format must be json or text, got {format!r}")
        return self._store.export_text(format)

    def import_(self, text: str, source: str = "<string>") -> dict[str, dict[str, int]]:
        """Adds the chunks, their usage figures, the coalitions and the evidence of an exported
        document (either format; as ``sbcorla chunks import``: into an empty repository the
        figures are restored, into one that has a chunk they add, the last use the later); a
        bad document raises :class:`InputError` naming ``source`` and the line."""
        return self._store.import_text(_text(text, "text"), _text(source, "source"))

    def __repr__(self) -> str:
        return f"<sbcorla.Repository {self.location}: {len(self)} chunks, {self.coalition_count} coalitions>"


def learn(problem: Problem, repo: Repository, algo: str = "el", params: Optional[_Mapping[str, Any]] = None,
          time_limit: Optional[float] = None) -> dict[str, Any]:
    """Offline learning, as ``sbcorla learn``: the teacher ``algo`` (EL by default, which ends
    by its generation budget; ``time_limit`` seconds, None: none) plans for ``problem``, its
    best solution is validated, and its chunks and coalitions are stored in ``repo``. Returns
    the teacher's ``stats``, ``summary``, ``assigned``, ``cost`` and ``solution`` (its file's
    JSON) with what was harvested and stored. The GIL is released meanwhile."""
    if not isinstance(repo, Repository):
        raise TypeError(f"learn: repo must be a sbcorla.Repository, got {type(repo).__name__}")
    if params is not None and not isinstance(params, _Mapping):
        raise TypeError(f"params must be a dict, got {type(params).__name__}")
    return _sbcorla.learn(_problem(problem), repo._store, _text(algo, "algo"),
                          None if params is None else dict(params), _seconds(time_limit, "time_limit"))


def online_session(problem: Problem, algo: str = "hybrid", params: Optional[_Mapping[str, Any]] = None,
                   improve_seconds: float = 0.0, repo: Optional[Repository] = None,
                   **session: Any) -> OnlineSession:
    """An online session (as ``sbcorla online``): the plan for ``problem`` at once, then
    ``session.submit(event)`` for each event (the JSON of ``sbcorla online``'s lines, as a
    ``str``) returns the objects the protocol sends (``{"type": "plan", ...}``, or
    ``{"type": "unchanged"}``); an event that does not fit raises :class:`ValueError` and the
    session goes on. After each change ``algo`` (with ``params``) improves the plan for
    ``improve_seconds`` in a thread; :meth:`OnlineSession.pending` gives what was sent since the
    last call (first: the starting plan), :attr:`OnlineSession.plan` the current plan,
    :meth:`OnlineSession.finish` waits for it. ``session`` takes the online parameters by key
    (``sbcorla params --algo online``: ``repair_seconds``, ``change_weight``, ``forgetting``,
    ...). With ``repo``, accommodation's evidence is loaded from it and saved to it."""
    if repo is not None and not isinstance(repo, Repository):
        raise TypeError(f"repo must be a sbcorla.Repository, got {type(repo).__name__}")
    return _sbcorla.OnlineSession(_problem(problem), _text(algo, "algo"), None if params is None else dict(params),
                                  dict(session), float(improve_seconds), None if repo is None else repo._store)


def simulate(scenario: PathLike, mode: str = "accommodation", episodes: int = 0) -> list[dict[str, Any]]:
    """Runs a simulation scenario (as ``sbcorla simulate``) in ``mode`` (``accommodation``,
    ``none`` or ``oracle``) for ``episodes`` (0: the scenario's), one dict per episode: the
    rows of the command's CSV."""
    return _sbcorla.simulate(_path(scenario, "scenario"), _text(mode, "mode"), int(episodes))
