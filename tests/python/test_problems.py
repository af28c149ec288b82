"""Problems: files, texts, dicts, generators; what a Problem exposes; writing it back."""

import json

import pytest

import sbcorla
from conftest import EXAMPLE


def test_load_problem_exposes_the_team_and_task(example):
    assert example.robot_ids == ["r1", "r2", "r3", "r4", "r5"]
    assert example.robot_count == 5 and len(example) == 5
    assert example.robot_types == ["6", "5", "4"]
    assert example.robot_type("r5") == "4"
    assert example.robot_sensors("r5") == ["laser", "camera", "comm"]  # in the order the team declares them
    assert example.task_types == ["f1"]
    assert example.team_name == "dissertation-example"
    assert (example.max_subteam, example.max_help) == (3, 3)
    assert example.min_success is None
    assert "ps1_gps" in example.schemas and "gps" in example.sensors and example.info_types[0] == "f1"
    with pytest.raises(KeyError, match="no robot 'r9'"):
        example.robot_type("r9")


def test_load_problem_takes_pathlike_and_str(example):
    by_str = sbcorla.load_problem(str(EXAMPLE / "team.yaml"), str(EXAMPLE / "task.yaml"))
    assert by_str.team_yaml() == example.team_yaml()


def test_yaml_text_round_trip(example):
    assert example.to_yaml() == (example.team_yaml(), example.task_yaml())
    again = sbcorla.problem_from_yaml(*example.to_yaml())
    assert again.team_yaml() == example.team_yaml()
    assert again.task_yaml() == example.task_yaml()


def test_combined_text_holds_the_task():
    team = (EXAMPLE / "team.yaml").read_text()
    task = (EXAMPLE / "task.yaml").read_text()
    # A combined file: the team's keys under team:, the task's under task:.
    combined = "team:\n" + "".join("  " + line + "\n" for line in team.splitlines()) + \
               "task:\n" + "".join("  " + line + "\n" for line in task.splitlines())
    p = sbcorla.problem_from_yaml(combined)
    assert p.task_types == ["f1"] and p.robot_count == 5


def test_dict_and_json_are_read_by_the_same_reader(example, tmp_path):
    team = {
        "name": "two",
        "sensors": {"gps": {"cost": 2.0}},
        "info_types": {"f1": {"about": "self"}},
        "schemas": [{"name": "ps1", "kind": "perceptual", "sensors": ["gps"], "inputs": [], "output": "f1",
                     "cost": 1.0}],
        "robots": [{"id": "a", "sensors": ["gps"]}, {"id": "b", "sensors": ["gps"]}],
    }
    task = {"name": "t", "requires": ["f1"]}
    p = sbcorla.problem_from_dict(team, task)
    assert p.robot_ids == ["a", "b"] and p.task_types == ["f1"]
    q = sbcorla.problem_from_json(json.dumps(team), json.dumps(task))
    assert q.team_yaml() == p.team_yaml()
    result = sbcorla.solve(p, algo="ca", time_limit=5)
    assert result.complete and result.cost == pytest.approx(6.0)  # 1 + gps 2, twice


def test_generate_gives_the_commands_problem(cli, tmp_path):
    import subprocess
    subprocess.run([cli, "generate", "--app", "B", "--robots", "7", "--seed", "3", "--out", str(tmp_path)],
                   check=True, capture_output=True)
    p = sbcorla.generate("B", 7, 3)
    from_files = sbcorla.load_problem(tmp_path / "team.yaml", tmp_path / "task.yaml")
    assert p.team_yaml() == from_files.team_yaml()
    assert p.task_yaml() == from_files.task_yaml()
    assert p.robot_count == 7


def test_generate_each_application():
    letters = [a["letter"] for a in sbcorla.applications()]
    assert letters == ["A", "B", "C", "D"]
    for app in letters:
        p = sbcorla.generate(app, 5, 1)
        assert p.robot_count == 5 and p.task_types
    assert sbcorla.generate("a", 5, 1).team_yaml() == sbcorla.generate("A", 5, 1).team_yaml()


def test_write_files_reads_back(example, tmp_path):
    example.write(tmp_path / "out", header="written by a test")
    again = sbcorla.load_problem(tmp_path / "out" / "team.yaml", tmp_path / "out" / "task.yaml")
    assert again.team_yaml() == example.team_yaml()
    assert (tmp_path / "out" / "team.yaml").read_text().startswith("# written by a test")


def test_with_limits(example):
    tight = example.with_limits(max_subteam=1)
    assert (tight.max_subteam, tight.max_help) == (1, 3)
    assert example.max_subteam == 3  # problems never change
