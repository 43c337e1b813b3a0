"""The hard suite (benches/hard.yaml) and the dynamics suite's scenes (benches/dynamics.yaml).

Every problem loads, its start and goal are free for its robot (the independent checker),
the suites validate, and the generated files match their generators. The dynamics problems
use the full-state problem fields (5-number start, goal_speed_tolerance,
goal_turn_rate_tolerance).
"""

from __future__ import annotations

import importlib.util
import math
import re
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
import yaml

import mtrrt
from mtrrt.bench.suite import load_suite
from mtrrt.maps import load_map
from mtrrt.problem import Footprint, Goal, Problem, Robot, load_problem

from checker import collision_mask
from conftest import ROOT

HARD = ROOT / "maps" / "hard"
DYNAMICS = ROOT / "maps" / "dynamics"
HARD_NAMES = (
    "maze-short",
    "maze-long",
    "maze-open-20",
    "maze-open-25",
    "maze-open-30",
    "depot",
    "warehouse",
    "tb3_sandbox",
    "8room",
    "berlin",
)
SCENES = ("bugtrap", "kinked", "parking", "door")
FULL_STATE_FIELDS = ("goal_speed_tolerance", "goal_turn_rate_tolerance")


def _script(name: str) -> ModuleType:
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, ROOT / "maps" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def _free(problem: Problem, heading: float = 0.0) -> None:
    assert problem.start is not None and problem.goal is not None
    poses = np.array([problem.start[:3], (*problem.goal.centre, heading)])
    hit, out = collision_mask(problem.map, problem.robot, poses)
    assert not hit.any() and not out.any(), f"{problem.source}: start or goal in collision ({hit}, {out})"


# ----------------------------------------------------------------------------- hard suite


def test_hard_suite_validates_and_lists_every_problem() -> None:
    suite = load_suite(ROOT / "benches" / "hard.yaml")
    assert suite.name == "hard" and suite.runs == 20
    assert [m.name for m in suite.maps] == list(HARD_NAMES)
    assert {p.label for p in suite.ours} == set(mtrrt.PLANNERS)
    for p in suite.ours:
        assert p.params["time_limit"] == 2.0 and p.params["max_iterations"] >= 10**7
    assert all(m.path.is_file() for m in suite.maps)
    assert {p.label for p in suite.peers} == {"control_RRT", "control_KPIECE1"}


@pytest.mark.parametrize("name", HARD_NAMES)
def test_hard_problem_loads_with_free_start_and_goal(name: str) -> None:
    path = HARD / f"{name}.problem.yaml"
    problem = load_problem(path)
    assert problem.start is not None and problem.goal is not None
    _free(problem)
    robot = problem.robot
    assert robot.footprint.kind == "disk" and robot.v_min == 0.0
    # The geodesic the generator proved, in a comment; start and goal are far apart along it.
    text = path.read_text(encoding="utf-8")
    match = re.search(r"^# Geodesic start -> goal: ([0-9.]+) map units", text, re.M)
    assert match, f"{path} has no geodesic comment"
    geodesic = float(match.group(1))
    assert geodesic >= math.dist(problem.start[:2], problem.goal.centre) - 1e-6
    assert geodesic >= 35 * robot.v_max * robot.dt, "at least 35 full-speed steps"
    # Planner lengths default to the robot's step, so no problem file restates them.
    assert "connect_radius" not in problem.params


def test_hard_mazes_match_the_generator() -> None:
    gen = _script("make_hard_maps")
    for spec in gen.PROBLEMS:
        if spec.query != "maze":
            continue
        occ = load_map(HARD / spec.map).occupancy
        assert occ is not None and occ.shape == (spec.shape.size, spec.shape.size)
        assert np.array_equal(occ, gen.maze(spec.shape, spec.seed))
    assert gen.NARROW.size == 322


def test_open_mazes_have_loops_and_short_wide_corridors() -> None:
    gen = _script("make_hard_maps")
    opened = [s for s in gen.PROBLEMS if s.name.startswith("maze-open-")]
    assert [s.shape.corridor for s in opened] == [20, 25, 30]
    for spec in opened:
        text = (HARD / f"{spec.name}.problem.yaml").read_text(encoding="utf-8")
        match = re.search(r"^# Geodesic start -> goal: ([0-9.]+) map units", text, re.M)
        assert match and 300 <= float(match.group(1)) <= 700
        # Knocking walls down leaves more free pixels than the perfect maze of the same seed.
        perfect = gen.maze(gen.MazeShape(spec.shape.cells, spec.shape.corridor, spec.shape.wall), spec.seed)
        assert (~gen.maze(spec.shape, spec.seed)).sum() > (~perfect).sum()


def test_maze_short_is_proven_solvable_and_the_proof_can_fail() -> None:
    gen = _script("make_hard_maps")
    problem = load_problem(HARD / "maze-short.problem.yaml")
    assert problem.start is not None
    radius = problem.robot.footprint.radius
    proof = gen.prove(problem.map, radius, problem.start[:2], problem.goal.centre, 2, 20.0)
    assert proof.solvable and proof.geodesic == pytest.approx(499.04, abs=0.01)
    # A disk wider than the corridors (10 px) gets nowhere.
    assert not gen.prove(problem.map, 5.5, problem.start[:2], problem.goal.centre, 2, 20.0).solvable


def test_hard_generator_crops_movingai_maps() -> None:
    gen = _script("make_hard_maps")
    text = b"type octile\nheight 3\nwidth 4\nmap\n@..@\n....\n@@@@\n"
    assert gen.crop_movingai(text, 2, 3) == b"type octile\nheight 2\nwidth 3\nmap\n@..\n...\n"


# ----------------------------------------------------------------------------- dynamics suite


def test_dynamics_suite_validates() -> None:
    suite = load_suite(ROOT / "benches" / "dynamics.yaml")
    assert [m.name for m in suite.maps] == list(SCENES)
    assert all(m.path.is_file() for m in suite.maps)
    for name in SCENES:
        assert (DYNAMICS / f"{name}-disk.problem.yaml").is_file()


@pytest.mark.parametrize("name", SCENES)
def test_dynamics_scene_matches_its_generator(name: str) -> None:
    gen = _script("make_dynamics_scenes")
    scene = next(build() for build in gen.SCENES if build().name == name)
    assert (DYNAMICS / f"{name}.yaml").read_text(encoding="utf-8") == gen.scene_text(scene)
    m = load_map(DYNAMICS / f"{name}.yaml")
    assert m.occupancy is None and len(m.rectangles) == len(scene.rects)


def _stripped(path: Path) -> Problem:
    """A dynamics problem without its full-state fields, built by hand (loads today)."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    return Problem(
        map=load_map(path.parent / data["map"]),
        start=tuple(data["start"][:3]),
        goal=Goal(
            *data["goal"],
            data["goal_radius"],
            heading=data["goal_heading"],
            heading_tolerance=data["goal_heading_tolerance"],
        ),
        robot=Robot.from_dict(data["robot"]),
        params=data.get("planner", {}),
        source=str(path),
    )


@pytest.mark.parametrize("variant", ["", "-disk"])
@pytest.mark.parametrize("name", SCENES)
def test_dynamics_start_and_goal_are_free(name: str, variant: str) -> None:
    path = DYNAMICS / f"{name}{variant}.problem.yaml"
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    assert len(data["start"]) == 5 and data["goal_speed_tolerance"] == 0.05
    assert data["goal_heading_tolerance"] == 0.3 and "goal_turn_rate_tolerance" in data
    problem = _stripped(path)
    _free(problem, heading=float(data["goal_heading"]))
    robot = problem.robot
    expected = Footprint.disk(0.14) if variant else Footprint.rectangle(0.5, 0.25)
    assert robot.footprint == expected
    assert (robot.v_min, robot.v_max, robot.omega_max, robot.a_v, robot.a_omega, robot.dt) == (
        -0.5,
        0.5,
        0.5,
        0.25,
        0.25,
        0.1,
    )


def test_door_is_approached_at_speed() -> None:
    data = yaml.safe_load((DYNAMICS / "door.problem.yaml").read_text(encoding="utf-8"))
    assert data["start"][3] == 0.4


def test_dynamics_problems_load() -> None:
    """Every dynamics problem loads with its full-state start and its goal tolerances."""
    for name in SCENES:
        for variant in ("", "-disk"):
            path = DYNAMICS / f"{name}{variant}.problem.yaml"
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
            problem = load_problem(path)
            assert problem.start is not None and problem.goal is not None
            start = tuple(problem.start)
            assert start[:3] == tuple(data["start"][:3]) and (len(start) == 3 or start == tuple(data["start"]))
            for field in FULL_STATE_FIELDS:
                assert getattr(problem.goal, field.removeprefix("goal_")) == data[field], f"{path.name}: {field}"
            _free(problem, heading=float(data["goal_heading"]))
