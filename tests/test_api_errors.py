"""Bad input reaches the user as a ValueError naming the field and the value."""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from typing import Any

import numpy as np
import pytest

import mtrrt
from mtrrt import _core
from mtrrt.problem import ProblemError


def _robot(**changes: float) -> mtrrt.Robot:
    base = dict(v_min=0.0, v_max=20.0, omega_max=1.5, a_v=20.0, a_omega=3.0, dt=0.5)
    base.update(changes)
    return mtrrt.Robot(mtrrt.Footprint.disk(4.0), **base)


@pytest.mark.parametrize(
    ("changes", "needle"),
    [
        ({"v_max": -1.0}, "robot.v_max"),
        ({"a_v": 0.0}, "robot.a_v"),
        ({"dt": -0.5}, "robot.dt"),
        ({"omega_max": -2.0}, "robot.omega_max"),
    ],
)
def test_robot_limits(changes: dict, needle: str) -> None:
    # Checked when the robot is made, not when a plan first needs it.
    with pytest.raises(ProblemError, match=needle) as e:
        _robot(**changes)
    value = next(iter(changes.values()))
    assert f"{value:g}" in str(e.value) or str(value) in str(e.value)


def test_start_and_goal(bundled: dict) -> None:
    room = bundled["room"]
    occ = room.map.occupancy
    rows, cols = occ.shape
    r, c = np.argwhere(occ)[len(np.argwhere(occ)) // 2]
    wall = (c + 0.5, rows - 1 - r + 0.5)
    with pytest.raises(ValueError, match=r"start.*collision"):
        mtrrt.plan(room.replace(start=(*wall, 0.0)), "rrt")
    with pytest.raises(ValueError, match=r"goal.*collision"):
        mtrrt.plan(room.replace(goal=room.goal.replace(x=wall[0], y=wall[1], radius=0.5)), "rrt")
    with pytest.raises(ValueError, match=r"start .*outside"):
        room.replace(start=(-5.0, 10.0, 0.0))
    with pytest.raises(ValueError, match="goal_radius"):
        room.replace(goal=room.goal.replace(radius=-1.0))
    with pytest.raises(ValueError, match="start"):
        room.replace(start=(math.nan, 10.0, 0.0))


@pytest.mark.parametrize(
    ("params", "needle"),
    [
        ({"time_limit": -1.0}, "time_limit"),
        ({"max_iterations": 2.5}, "max_iterations"),
        ({"connect_radius": math.inf}, "connect_radius"),
        ({"goal_bias": 2.0}, "goal_bias"),
        ({"guidance": "best"}, "guidance"),
        ({"n_v": 0}, "n_v"),
        ({"lambda": 3.0}, "lambda"),
        ({"w2": True}, "w2"),
        ({"sample_gap": -1.0}, r"sample_gap.*-1"),
        ({"sample_gap": 101.0}, r"sample_gap.*101"),
    ],
)
def test_planner_parameters(bundled: dict, params: dict, needle: str) -> None:
    with pytest.raises(ValueError, match=needle):
        mtrrt.plan(bundled["room"], "mt-rrt", **params)


def test_planner_and_seed(bundled: dict) -> None:
    with pytest.raises(ValueError, match="prm"):
        mtrrt.plan(bundled["room"], "prm")
    with pytest.raises(ValueError, match="seed"):
        mtrrt.plan(bundled["room"], "rrt", seed=-1)


@pytest.mark.parametrize(
    ("call", "error", "needle"),
    [
        (lambda room: mtrrt.plan(None), mtrrt.ProblemError, "problem must be a mtrrt.Problem (from"),
        (lambda room: mtrrt.plan("maze"), mtrrt.ProblemError, "mtrrt.load_problem('maze')), got 'maze'"),
        (lambda room: mtrrt.load_problem(None), mtrrt.ProblemError, "path must be a file name"),
        (lambda room: mtrrt.load_problem(5), mtrrt.ProblemError, "(a str or os.PathLike), got 5"),
        (lambda room: mtrrt.load_problem(b"maze"), mtrrt.ProblemError, "got b'maze'"),
        (lambda room: mtrrt.load_map(None), mtrrt.MapError, "path must be a file name"),
        (lambda room: mtrrt.plan(room, keep_trees="no"), ValueError, "keep_trees must be True or False, got 'no'"),
        (lambda room: mtrrt.plan(room, record_invalid=1), ValueError, "record_invalid must be True or False, got 1"),
        (lambda room: mtrrt.plan(room, preset=5), ValueError, "preset must be one of"),
        (lambda room: mtrrt.Planner(None), mtrrt.ProblemError, "source must be a Problem"),
        (lambda room: mtrrt.Planner(room).plan_many(None, None), mtrrt.ProblemError, "starts must be a sequence"),
        (
            lambda room: mtrrt.Planner(room).plan((20, 20, 0), (280, 280), keep_trees="x"),
            ValueError,
            "keep_trees must be True or False, got 'x'",
        ),
    ],
)
def test_arguments_of_the_wrong_type_are_value_errors_naming_them(
    bundled: dict, call: Any, error: type[ValueError], needle: str
) -> None:
    with pytest.raises(error) as info:
        call(bundled["room"])
    assert needle in str(info.value)


def test_world_shapes() -> None:
    with pytest.raises(ValueError, match=r"rectangles\[0\]"):
        _core.World((0, 0, 10, 10), rectangles=np.array([[5.0, 5.0, 1.0, 1.0]]))
    with pytest.raises(ValueError, match="bounds"):
        _core.World((0, 0, -10, 10))
    with pytest.raises(ValueError, match="resolution"):
        _core.World((0, 0, 10, 10), occupancy=np.zeros((10, 10), bool), resolution=0.0)
    with pytest.raises(ValueError, match=r"polygons\[0\]"):
        _core.World((0, 0, 10, 10), polygons=[np.array([[0.0, 0.0], [1.0, 1.0]])])
    with pytest.raises(ValueError, match="footprint.type"):
        _core.Robot({"type": "blob"}, 0, 1, 1, 1, 1, 1)
    with pytest.raises(ValueError, match="footprint.vertices"):
        _core.Robot({"type": "polygon", "vertices": [[0, 0], [1, 1], [2, 2]]}, 0, 1, 1, 1, 1, 1)


def test_gil_is_released_while_planning(bundled: dict) -> None:
    ticks = 0
    done = threading.Event()

    def count() -> None:
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    before = ticks
    unreachable = bundled["maze"].replace(goal=bundled["maze"].goal.replace(radius=1e-6))
    r = mtrrt.plan(unreachable, "rrt", seed=0, max_iterations=10**9, time_limit=0.5)
    done.set()
    t.join()
    assert r.status == "time limit"
    # With the GIL held for 0.5 s the counter could not have moved.
    assert ticks - before > 50


def test_a_planner_parameter_error_names_field_value_and_planner(bundled: dict) -> None:
    with pytest.raises(mtrrt.ParameterError) as e:
        mtrrt.plan(bundled["room"], "rrt", gmm_nodes=3)
    assert (e.value.field, e.value.value, e.value.planner) == ("gmm_nodes", "3", "rrt")
    assert isinstance(e.value, ValueError) and "gmm_nodes" in str(e.value)
    with pytest.raises(mtrrt.ParameterError) as e:
        mtrrt.plan(bundled["room"], "mt-rrt", n_v=0)
    assert (e.value.field, e.value.planner) == ("n_v", "mt-rrt") and "[1, 100]" in str(e.value)
    with pytest.raises(mtrrt.ParameterError) as e:
        mtrrt.plan(bundled["room"], "sst", preset="fast")
    assert (e.value.field, e.value.value) == ("preset", '"fast"')


def test_python_and_rust_agree_on_every_goal() -> None:
    """A goal is checked once, in the core: the Python Goal and the native one accept and
    reject the same fields with the same messages."""
    cases = [
        dict(x=1.0, y=2.0, radius=3.0),
        dict(x=1.0, y=2.0, radius=0.0),
        dict(x=1.0, y=2.0, radius=3.0, heading=0.5),
        dict(x=1.0, y=2.0, radius=3.0, heading_tolerance=0.5),
        dict(x=1.0, y=2.0, radius=3.0, heading=0.5, heading_tolerance=0.0),
        dict(x=1.0, y=2.0, radius=3.0, heading=0.5, heading_tolerance=4.0),
        dict(x=1.0, y=2.0, radius=3.0, speed_tolerance=-0.1),
        dict(x=1.0, y=2.0, radius=3.0, turn_rate_tolerance=0.2),
        dict(x=math.inf, y=2.0, radius=3.0),
    ]
    for case in cases:
        try:
            _core.Goal(**case)
            native = None
        except ValueError as exc:
            native = str(exc)
        try:
            mtrrt.Goal(**case)
            python = None
        except ValueError as exc:
            python = str(exc)
        assert python == native, case


def test_stats_fields_are_the_cores() -> None:
    names = [f.name for f in dataclasses.fields(mtrrt.Stats) if f.name != "extras"]
    assert names == list(_core.STATS_FIELDS)


def test_default_parameters_name_a_bad_planner_or_preset() -> None:
    with pytest.raises(ValueError, match="planner must be one of .*, got 5"):
        mtrrt.default_parameters(5)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="preset must be one of .*, got 'fast'"):
        mtrrt.default_parameters("rrt", "fast")
