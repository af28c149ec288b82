"""Every kind of bad input: the exception type and a message naming the file (or text), the
line and the value, as the command reports them."""

import re

import pytest

import sbcorla
from conftest import CONFORMANCE, EXAMPLE


def _team_with(old, new):
    text = (EXAMPLE / "team.yaml").read_text()
    assert old in text
    return text.replace(old, new, 1)


def _line_of(text, needle):
    return next(i for i, line in enumerate(text.splitlines(), 1) if needle in line)


def test_bad_value_in_a_file_names_file_line_and_value(tmp_path):
    team = _team_with("gps:    {cost: 2.0}", "gps:    {cost: -2.5}")
    path = tmp_path / "team.yaml"
    path.write_text(team)
    with pytest.raises(sbcorla.InputError) as e:
        sbcorla.load_problem(path, EXAMPLE / "task.yaml")
    line = _line_of(team, "cost: -2.5")
    assert str(e.value).startswith(f"{path}:{line}:")
    assert "cost must be >= 0, got -2.5" in str(e.value)
    assert (e.value.file, e.value.line) == (str(path), line)
    assert isinstance(e.value, ValueError)


def test_yaml_syntax_error_in_text_names_the_text_and_line():
    team = _team_with("  - {id: r2, sensors: [comm],", "  - {id: r2, sensors: [comm,")
    with pytest.raises(ValueError, match=r"^<team>:\d+:\d+: ") as e:
        sbcorla.problem_from_yaml(team, (EXAMPLE / "task.yaml").read_text())
    assert e.value.line >= _line_of(team, "id: r2")


def test_task_text_errors_name_the_task():
    team = (EXAMPLE / "team.yaml").read_text()
    with pytest.raises(sbcorla.InputError, match=r"^<task>:\d+:\d+: .*f9") as e:
        sbcorla.problem_from_yaml(team, "name: t\nrequires: [f9]\n")
    assert e.value.line == 2


def test_dict_errors_name_the_dict_line_and_value():
    team = {"sensors": {"gps": {"cost": "cheap"}}, "info_types": {}, "schemas": [], "robots": []}
    with pytest.raises(sbcorla.InputError, match=r"^<team dict>:\d+:\d+: .*cheap") as e:
        sbcorla.problem_from_dict(team, {"requires": ["f1"]})
    assert e.value.line == 4  # {, "sensors": {, "gps": {, "cost": "cheap"


def test_missing_file_is_named(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(sbcorla.InputError, match=re.escape(str(missing))):
        sbcorla.load_problem(missing, missing)


def test_no_task_is_explained():
    with pytest.raises(sbcorla.InputError, match="no task"):
        sbcorla.problem_from_yaml((EXAMPLE / "team.yaml").read_text())


def test_unknown_algorithm_lists_the_names(example):
    with pytest.raises(ValueError, match=r"algo must be one of ca, ra, .*got 'nope'"):
        sbcorla.solve(example, algo="nope")


def test_bad_parameter_value_gets_the_registrys_message(example):
    with pytest.raises(ValueError, match=r"^RA trials must be >= 1, got 0$"):
        sbcorla.solve(example, algo="ra", params={"trials": 0})
    with pytest.raises(ValueError, match=r"^ra: unknown parameter 'no_such_key' \(it has: trials, seed, "):
        sbcorla.solve(example, algo="ra", params={"no_such_key": 1})
    with pytest.raises(ValueError, match=re.escape("mutation rate (-m) must be in [0, 1], got 1.3")):
        sbcorla.solve(example, algo="el", params={"mutation_rate": 1.3})
    with pytest.raises(ValueError, match=r'^ra: trials must be an integer, got "x"$'):
        sbcorla.solve(example, algo="ra", params={"trials": "x"})


def test_option_the_algorithm_does_not_take(example):
    with pytest.raises(ValueError, match=r"seed: algo ca has no parameter 'seed'"):
        sbcorla.solve(example, algo="ca", seed=3)
    with pytest.raises(ValueError, match=r"seed given twice"):
        sbcorla.solve(example, algo="ra", seed=3, params={"seed": 4})


def test_bad_limits(example):
    with pytest.raises(ValueError, match=r"time_limit must be a finite number >= 0.*nan"):
        sbcorla.solve(example, algo="ca", time_limit=float("nan"))
    with pytest.raises(ValueError, match=r"time_limit.*-1"):
        sbcorla.solve(example, algo="ca", time_limit=-1)
    with pytest.raises(ValueError, match=r"memory_limit_mb must be a finite number > 0, got 0"):
        sbcorla.solve(example, algo="ca", memory_limit_mb=0)
    with pytest.raises(ValueError, match=r"seed must be >= 0, got -1"):
        sbcorla.solve(example, algo="ra", seed=-1)


def test_wrong_types_raise_type_error(example):
    with pytest.raises(TypeError, match="problem must be a sbcorla.Problem"):
        sbcorla.solve("team.yaml")
    with pytest.raises(TypeError, match="params must be a dict"):
        sbcorla.solve(example, algo="ra", params=[("trials", 3)])
    with pytest.raises(TypeError, match="seed must be an int, got float"):
        sbcorla.solve(example, algo="ra", seed=1.5)
    with pytest.raises(TypeError, match="seed must be an int, got bool"):
        sbcorla.solve(example, algo="ra", seed=True)
    with pytest.raises(TypeError, match="time_limit must be a number, got str"):
        sbcorla.solve(example, algo="ra", time_limit="10")
    with pytest.raises(TypeError, match="progress must be callable"):
        sbcorla.solve(example, algo="ra", progress=3)
    with pytest.raises(TypeError, match="cancel must be a sbcorla.Cancel"):
        sbcorla.solve(example, algo="ra", cancel=True)
    with pytest.raises(TypeError, match=r"params\['trials'\] must be JSON data .*got set"):
        sbcorla.solve(example, algo="ra", params={"trials": {1}})
    with pytest.raises(TypeError, match="team must be a path"):
        sbcorla.load_problem(5)
    with pytest.raises(TypeError, match="team_text must be a str"):
        sbcorla.problem_from_yaml(b"bytes")
    with pytest.raises(TypeError, match="solution must be a sbcorla.Solution"):
        sbcorla.check(example, 42)
    with pytest.raises(TypeError):
        sbcorla.Solution.from_dict(example, "not a dict")


def test_generate_errors():
    with pytest.raises(ValueError, match="app must be A, B, C or D, got 'E'"):
        sbcorla.generate("E", 5, 1)
    with pytest.raises(ValueError, match="seed must be >= 0, got -3"):
        sbcorla.generate("A", 5, -3)
    with pytest.raises(ValueError):  # B needs two robots
        sbcorla.generate("B", 1, 1)


def test_malformed_solutions(example):
    with pytest.raises(sbcorla.InputError, match=r"^<string>:1:"):
        sbcorla.Solution.from_json(example, "{not json")
    with pytest.raises(sbcorla.InputError, match=r"^<dict>: format must be 'sbcorla-solution/1', got 'other/1'"):
        sbcorla.Solution.from_dict(example, {"format": "other/1", "nodes": [], "edges": []})
    with pytest.raises(sbcorla.InputError, match=r"^<dict>:.*does not fit the problem.*r9"):
        sbcorla.Solution.from_dict(example, {"format": "sbcorla-solution/1",
                                             "nodes": [{"id": "a", "robot": "r9", "schema": "ps1_gps"}],
                                             "edges": []})


def test_invalid_start_is_refused(example):
    invalid = CONFORMANCE / "cases" / "invalid_double_feed.json"
    problem = sbcorla.load_problem(CONFORMANCE / "team.yaml", CONFORMANCE / "task.yaml")
    with pytest.raises(sbcorla.InputError, match=r"start must be a valid solution"):
        sbcorla.solve(problem, algo="exact", start=invalid, time_limit=2)
    with pytest.raises(ValueError, match=r"start: algo ca has no parameter 'start'"):
        sbcorla.solve(problem, algo="ca", start=sbcorla.Solution.empty(problem))
