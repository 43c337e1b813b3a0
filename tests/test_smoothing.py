"""`mtrrt.smooth` smooths only what it can certify: a path that is not feasible for the
problem it is given is refused with the reason, and bad arguments name themselves."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import mtrrt

from checker import check_path
from conftest import MAPS

BUDGET = {"max_iterations": 20000, "time_limit": 60.0}


@pytest.fixture(scope="module")
def solved(bundled: dict) -> tuple[mtrrt.Problem, mtrrt.Result]:
    room = bundled["room"]
    result = mtrrt.plan(room, "rrt", seed=1, **BUDGET)
    assert result.solved and len(result.path) > 3
    return room, result


def test_a_feasible_path_is_smoothed_and_checks_out(solved: tuple[mtrrt.Problem, mtrrt.Result]) -> None:
    room, result = solved
    raw = result.stats
    assert raw.duration_s == pytest.approx(room.robot.dt * (len(result.path) - 1))
    for objective, measure, extra in (
        ("duration", "duration_s", "raw_duration"),
        ("length", "trajectory_length", "raw_length"),
    ):
        smoothed = mtrrt.smooth(room, result, seed=2, objective=objective, time_limit=60.0)  # 60 attempts end it
        assert getattr(smoothed.stats, measure) < getattr(raw, measure)
        assert smoothed.stats.extras[extra] == getattr(raw, measure)
        assert check_path(room.map, room.robot, smoothed.path, smoothed.controls, room.start, room.goal) == []


def test_smoothing_never_lengthens_the_drive_on_the_kinked_corridor() -> None:
    # The scene where shortening the length once made the drive 2.6x longer.
    p = mtrrt.load_problem(MAPS / "dynamics" / "kinked.problem.yaml")
    assert p.start is not None and p.goal is not None
    solved = 0
    for planner in mtrrt.PLANNERS:
        for seed in range(20):
            r = mtrrt.plan(p, planner, seed=seed, time_limit=60.0, max_iterations=20_000, keep_trees=False)
            if not r.solved:
                continue
            solved += 1
            s = mtrrt.smooth(p, r, seed=seed, time_limit=0.1)
            assert s.stats.duration_s is not None and r.stats.duration_s is not None
            assert s.stats.duration_s <= r.stats.duration_s, (planner, seed)
            assert check_path(p.map, p.robot, s.path, s.controls, p.start, p.goal) == [], (planner, seed)
    assert solved >= 80


def test_a_path_of_another_problem_is_refused(solved: tuple[mtrrt.Problem, mtrrt.Result]) -> None:
    room, result = solved
    assert room.start is not None and room.goal is not None
    moved = room.replace(start=(room.start[0] + 3.0, room.start[1], room.start[2]))
    with pytest.raises(ValueError, match="path cannot be smoothed: it starts at"):
        mtrrt.smooth(moved, result)
    far = room.replace(goal=room.goal.replace(x=room.start[0], y=room.start[1] + 5.0))
    with pytest.raises(ValueError, match="outside the goal region"):
        mtrrt.smooth(far, result)
    slow = room.replace(robot=dataclasses.replace(room.robot, v_max=5.0, a_v=2.0))
    with pytest.raises(ValueError, match="breaks the robot's limits"):
        mtrrt.smooth(slow, result)


def test_a_cut_or_broken_path_is_refused(solved: tuple[mtrrt.Problem, mtrrt.Result]) -> None:
    room, result = solved
    one_state = dataclasses.replace(result, path=result.path[:1], controls=result.controls[:0])
    with pytest.raises(ValueError, match="outside the goal region"):
        mtrrt.smooth(room, one_state)
    gap = np.delete(result.path, len(result.path) // 2, axis=0)
    with pytest.raises(ValueError, match="is not one control step|breaks the robot's limits"):
        mtrrt.smooth(room, dataclasses.replace(result, path=gap))


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"seed": -1}, "seed"),
        ({"seed": 2**70}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"attempts": 2**70}, "attempts"),
        ({"attempts": -1}, "attempts"),
        ({"time_limit": "x"}, "time_limit"),
        ({"time_limit": float("nan")}, "time_limit"),
    ],
)
def test_bad_arguments_name_themselves(solved: tuple[mtrrt.Problem, mtrrt.Result], kwargs: dict, field: str) -> None:
    room, result = solved
    with pytest.raises(ValueError, match=f"^{field} must be"):
        mtrrt.smooth(room, result, **kwargs)


def test_what_is_not_a_result_or_problem_is_named(solved: tuple[mtrrt.Problem, mtrrt.Result]) -> None:
    room, result = solved
    with pytest.raises(ValueError, match="result must be an mtrrt.Result, got NoneType"):
        mtrrt.smooth(room, None)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="problem must be an mtrrt.Problem, got str"):
        mtrrt.smooth("room", result)  # type: ignore[arg-type]
