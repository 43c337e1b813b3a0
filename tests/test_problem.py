"""mtrrt.problem: problem files, the map-stem lookup, defaults and error messages."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from mtrrt.maps import MapError
from mtrrt.problem import (
    DEFAULT_GOAL_RADIUS,
    DEFAULT_ROBOT,
    Footprint,
    Goal,
    Problem,
    ProblemError,
    Robot,
    load_problem,
)

PROBLEM = """\
map: maps/field.png
start: [5.0, 6.0, 0.5]
goal: [40, 30]
goal_radius: 3.0
goal_heading: 1.0
goal_heading_tolerance: 0.2
robot:
  footprint: {type: rectangle, length: 4, width: 2}
  v_min: -1.0
  v_max: 8.0
  omega_max: 1.0
  a_v: 4.0
  a_omega: 2.0
  dt: 0.25
planner:
  time_limit: 3.5
  strategy: anything  # names and values are Rust's business
"""


@pytest.fixture
def field(tmp_path: Path) -> Path:
    """A 50 x 40 free image in tmp_path/maps/."""
    (tmp_path / "maps").mkdir()
    path = tmp_path / "maps" / "field.png"
    Image.fromarray(np.full((40, 50), 255, dtype=np.uint8)).save(path)
    return path


def write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def test_problem_file(tmp_path: Path, field: Path) -> None:
    path = write(tmp_path / "task.problem.yaml", PROBLEM)
    p = load_problem(path)
    assert p.map.source == str(field) and p.map.width == 50.0 and p.map.height == 40.0
    assert p.start == (5.0, 6.0, 0.5) and p.goal.centre == (40.0, 30.0)
    assert (p.goal.radius, p.goal.heading, p.goal.heading_tolerance) == (3.0, 1.0, 0.2)
    assert p.robot == Robot(Footprint.rectangle(4, 2), -1.0, 8.0, 1.0, 4.0, 2.0, 0.25)
    assert p.params == {"time_limit": 3.5, "strategy": "anything"}
    assert p.source == str(path)


def test_yaml_with_map_and_start_is_a_problem(tmp_path: Path, field: Path) -> None:
    p = load_problem(write(tmp_path / "plain.yaml", "map: maps/field.png\nstart: [1, 1, 0]\ngoal: [2, 2]\n"))
    assert p.start == (1.0, 1.0, 0.0) and p.robot == DEFAULT_ROBOT and p.goal.radius == DEFAULT_GOAL_RADIUS
    assert p.params == {} and p.goal.heading is None


def test_json_problem(tmp_path: Path, field: Path) -> None:
    text = '{"map": "maps/field.png", "start": [1, 2, 3], "goal": [4, 5], "robot": {"v_max": 5}}'
    p = load_problem(write(tmp_path / "t.problem.json", text))
    assert p.goal.centre == (4.0, 5.0)
    assert p.robot.v_max == 5.0 and p.robot.dt == DEFAULT_ROBOT.dt  # omitted robot keys default


def test_map_stem_lookup_uses_this_map(tmp_path: Path, field: Path) -> None:
    # The problem beside the map names another map: the map given wins.
    write(field.parent / "field.problem.yaml", PROBLEM.replace("maps/field.png", "elsewhere.png"))
    p = load_problem(field)
    assert p.map.source == str(field)
    assert p.start == (5.0, 6.0, 0.5) and p.robot.footprint.kind == "rectangle"
    assert p.source == str(field.parent / "field.problem.yaml")


def test_map_without_problem_file_gets_defaults(field: Path) -> None:
    p = load_problem(field)
    assert p.start is None and p.goal is None and p.source == ""
    assert p.robot == DEFAULT_ROBOT and p.goal is None and p.params == {}
    assert DEFAULT_ROBOT.to_dict() == {
        "footprint": {"type": "disk", "radius": 4.0},
        "v_min": 0.0,
        "v_max": 20.0,
        "omega_max": 1.5,
        "a_v": 20.0,
        "a_omega": 3.0,
        "dt": 0.5,
    }
    q = p.replace(start=(1, 2, 0), goal=Goal(3, 4))
    assert q.start == (1.0, 2.0, 0.0) and q.goal.centre == (3.0, 4.0) and p.start is None
    with pytest.raises(ProblemError, match=r"goal must be a mtrrt.Goal"):
        p.replace(goal=(3, 4))
    with pytest.raises(ProblemError, match=r"start \(60, 2\) is outside the map bounds \[0, 50\] x \[0, 40\]"):
        p.replace(start=(60, 2, 0))


def test_footprints() -> None:
    assert Footprint.disk(2).to_dict() == {"type": "disk", "radius": 2.0}
    assert Footprint.rectangle(3, 1).to_dict() == {"type": "rectangle", "length": 3.0, "width": 1.0}
    clockwise = Footprint.polygon([[1, 0], [-1, -1], [-1, 1]])
    verts = np.array(clockwise.vertices)
    area2 = np.sum(verts[:, 0] * np.roll(verts[:, 1], -1) - np.roll(verts[:, 0], -1) * verts[:, 1])
    assert area2 > 0, "stored counter-clockwise"
    assert clockwise.to_dict() == {"type": "polygon", "vertices": [list(v) for v in clockwise.vertices]}
    with pytest.raises(ProblemError, match="footprint polygon is not convex"):
        Footprint.polygon([[0, 0], [4, 0], [1, 1], [0, 4]])
    with pytest.raises(ProblemError, match="footprint disk needs exactly"):
        Footprint("disk", radius=1, length=2)


BAD = {
    "start_type": ("start: [1, 'a']\n", "start must be [x, y, theta] of finite numbers, got [1, 'a']"),
    "start_nan": ("start: [1, 2, .nan]\n", "start must be [x, y, theta] of finite numbers"),
    "start_bool": ("start: [1, 2, true]\n", "start must be [x, y, theta]"),
    "goal_len": ("goal: [1, 2, 3]\n", "goal must be [x, y] of finite numbers, got [1, 2, 3]"),
    "goal_outside": ("goal: [40, 41]\n", "goal (40, 41) is outside the map bounds"),
    "goal_radius": ("goal_radius: 0\n", "goal_radius must be a finite number > 0, got 0"),
    "heading_alone": ("goal_heading: 1.0\n", "goal_heading_tolerance must be given with goal_heading (1)"),
    "tolerance_alone": ("goal_heading_tolerance: 0.2\n", "goal_heading must be given with goal_heading_tolerance"),
    "tolerance": (
        "goal_heading: 1.0\ngoal_heading_tolerance: -1\n",
        "goal_heading_tolerance must be a finite number in [0, 3.14",
    ),
    "unknown_key": ("strat: [1, 2, 0]\n", "unknown key 'strat'"),
    "robot_key": ("robot: {vmax: 3}\n", "unknown robot key 'vmax'"),
    "robot_inf": ("robot: {v_max: .inf}\n", "robot v_max must be a finite number, got inf"),
    "robot_str": ("robot: {dt: fast}\n", "robot dt must be a finite number, got 'fast'"),
    "robot_type": ("robot: 3\n", "robot must be a mapping"),
    "footprint_type": ("robot: {footprint: {type: blob}}\n", "footprint type must be disk, rectangle or polygon"),
    "footprint_radius": (
        "robot: {footprint: {type: disk, radius: -1}}\n",
        "footprint radius must be a finite number > 0, got -1",
    ),
    "footprint_key": ("robot: {footprint: {type: disk, radius: 1, size: 2}}\n", "unknown footprint key 'size'"),
    "planner": ("planner: [1, 2]\n", "planner must be a mapping"),
    "map_type": ("map: 3\n", "map must be a map file name, got 3"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_problem_errors_name_field_value_and_file(tmp_path: Path, field: Path, case: str) -> None:
    extra, expected = BAD[case]
    base = {"map": "map: maps/field.png\n", "start": "start: [1, 1, 0]\n", "goal": "goal: [2, 2]\n"}
    key = extra.split(":")[0]
    base.pop(key, None)
    path = write(tmp_path / "bad.problem.yaml", "".join(base.values()) + extra)
    with pytest.raises(ProblemError) as info:
        load_problem(path)
    assert expected in str(info.value)
    assert str(info.value).endswith(f"in {path}")


def test_missing_files(tmp_path: Path, field: Path) -> None:
    with pytest.raises(ProblemError, match="file not found"):
        load_problem(tmp_path / "none.problem.yaml")
    with pytest.raises(MapError, match="not found"):
        load_problem(tmp_path / "none.png")
    with pytest.raises(MapError, match="nothere.png"):
        load_problem(write(tmp_path / "x.problem.yaml", "map: nothere.png\nstart: [1, 1, 0]\n"))


def test_problem_validates_in_memory(field: Path) -> None:
    p = load_problem(field)
    with pytest.raises(ProblemError, match="goal must be"):
        Problem(p.map, (1, 1, 0), ("a", 2))
    with pytest.raises(ProblemError, match="robot must be a Robot"):
        Problem(p.map, None, None, robot={"v_max": 1})  # type: ignore[arg-type]


def _laughs(levels: int) -> str:
    """A billion-laughs `start:` of `levels` nested aliases (10**levels ones once expanded)."""
    items = ["&a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]"]
    for k in range(1, levels):
        items.append(f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]")
    return "start: [" + ", ".join(items) + "]\n"


def test_yaml_aliases_are_refused_naming_the_file(tmp_path: Path, field: Path) -> None:
    path = write(tmp_path / "laughs.problem.yaml", "map: maps/field.png\n" + _laughs(4))
    with pytest.raises(ProblemError) as info:
        load_problem(path)
    message = str(info.value)
    assert "alias *a0" in message and str(path) in message
    assert len(message) < 300


@pytest.mark.parametrize("suffix", [".yaml", ".json"])
def test_deeply_nested_problem_files_are_problem_errors(tmp_path: Path, field: Path, suffix: str) -> None:
    deep = "[" * 50_000 + "]" * 50_000
    text = f'{{"map": "maps/field.png", "start": {deep}}}'
    path = write(tmp_path / f"deep.problem{suffix}", text)
    with pytest.raises(ProblemError, match="nested deeper than 100 levels") as info:
        load_problem(path)
    assert str(path) in str(info.value)


def test_a_huge_value_is_shown_truncated(tmp_path: Path, field: Path) -> None:
    path = write(tmp_path / "big.problem.yaml", "map: maps/field.png\nstart: [" + "1, " * 100_000 + "1]\n")
    with pytest.raises(ProblemError, match="start must be") as info:
        load_problem(path)
    assert len(str(info.value)) < 400 and str(info.value).endswith(f"in {path}")
