"""`mtrrt.Planner`: one world for many queries. `plan_many` gives, on any number of
threads, exactly what one query at a time gives, in order; every path checks out."""

from __future__ import annotations

import dataclasses
import signal
import subprocess
import sys

import numpy as np
import pytest

import mtrrt
from mtrrt import Goal, Planner, ProblemError

from checker import check_path
from conftest import MAPS

BUDGET = {"max_iterations": 20000, "time_limit": 60.0}


def _queries(n: int, seed: int = 0) -> tuple[list[tuple[float, float, float]], list[tuple[float, float]]]:
    """n start-goal pairs of the maze at least 100 px apart, each accepted by the core's
    checks of a start and a goal (a one-iteration plan raises otherwise)."""
    maze = mtrrt.load_problem(MAPS / "maze.png")
    x0, y0, x1, y1 = maze.map.bounds
    rng = np.random.default_rng(seed)
    starts: list[tuple[float, float, float]] = []
    goals: list[tuple[float, float]] = []
    while len(starts) < n:
        sx, gx = rng.uniform(x0, x1, 2)
        sy, gy = rng.uniform(y0, y1, 2)
        if np.hypot(sx - gx, sy - gy) < 100:
            continue
        start, goal = (float(sx), float(sy), float(rng.uniform(-np.pi, np.pi))), (float(gx), float(gy))
        query = dataclasses.replace(maze, start=start, goal=Goal(*goal))
        try:
            mtrrt.plan(query, "rrt", max_iterations=1, keep_trees=False)
        except ValueError:
            continue
        starts.append(start)
        goals.append(goal)
    return starts, goals


@pytest.mark.parametrize("planner", ["mt-rrt", "rrt"])
def test_plan_many_is_the_same_on_one_and_two_threads(planner: str) -> None:
    starts, goals = _queries(12)
    p = Planner(MAPS / "maze.png", planner=planner, **BUDGET)
    one = p.plan_many(starts, goals, seeds=range(12), workers=1)
    two = p.plan_many(starts, goals, seeds=range(12), workers=2)
    assert sum(r.solved for r in one) >= 10
    for k, (a, b) in enumerate(zip(one, two, strict=True)):
        assert a.seed == b.seed == k
        assert a.solved == b.solved and a.stats.iterations == b.stats.iterations
        np.testing.assert_array_equal(a.path, b.path)
        if a.solved:
            start = starts[k]
            assert check_path(p.problem.map, p.robot, a.path, a.controls, start, p.goal(goals[k])) == []


def test_plan_many_agrees_with_plan_and_with_mtrrt_plan() -> None:
    starts, goals = _queries(3, seed=1)
    p = Planner(MAPS / "maze.png", **BUDGET)
    many = p.plan_many(starts, goals, seeds=[5, 6, 7], workers=2)
    for start, goal, seed, r in zip(starts, goals, [5, 6, 7], many, strict=True):
        single = p.plan(start, goal, seed=seed, keep_trees=False)
        problem = dataclasses.replace(p.problem, start=start, goal=Goal(*goal, radius=p.goal_radius))
        direct = mtrrt.plan(problem, "mt-rrt", seed=seed, keep_trees=False, **BUDGET)
        np.testing.assert_array_equal(r.path, single.path)
        np.testing.assert_array_equal(r.path, direct.path)


def test_a_planner_from_a_map_or_a_problem_plans_alike() -> None:
    starts, goals = _queries(1, seed=2)
    problem = mtrrt.load_problem(MAPS / "maze.png")
    by_map = Planner(problem.map, robot=problem.robot, **BUDGET).plan(starts[0], goals[0], seed=3)
    by_problem = Planner(problem, **BUDGET).plan(starts[0], goals[0], seed=3)
    np.testing.assert_array_equal(by_map.path, by_problem.path)
    assert by_map.solved


def test_bad_queries_name_the_query() -> None:
    p = Planner(MAPS / "maze.png", **BUDGET)
    starts, goals = _queries(3)
    with pytest.raises(ValueError, match="one entry per query, got 3, 2 and 3"):
        p.plan_many(starts, goals[:2], seeds=[0, 1, 2])
    with pytest.raises(ValueError, match="workers must be a whole number >= 1, got 0"):
        p.plan_many(starts, goals, workers=0)
    with pytest.raises(ValueError, match=r"seeds\[1\] must be a whole number"):
        p.plan_many(starts, goals, seeds=[0, -1, 2])
    inside_wall = (0.0, 0.0)  # the maze's border is a wall
    with pytest.raises(ValueError, match="query 2: "):
        p.plan_many(starts, [goals[0], goals[1], inside_wall])
    with pytest.raises(ProblemError, match="goal must be a Goal or"):
        p.plan(starts[0], (1.0, 2.0, 3.0))


def test_bad_parameters_are_refused_when_the_planner_is_made() -> None:
    with pytest.raises(mtrrt.ParameterError, match="no_such_parameter"):
        Planner(MAPS / "maze.png", planner="rrt", no_such_parameter=1)
    with pytest.raises(ValueError, match="planner must be one of"):
        Planner(MAPS / "maze.png", planner="nope")


MANY_FOREVER = """
import sys
import mtrrt
p = mtrrt.Planner(sys.argv[1], planner="rrt", max_iterations=10**12, time_limit=1e6, goal_bias=0.0)
print("planning", flush=True)
try:
    # The goal lies in a closed pocket (free, but out of reach): each query runs until stopped.
    p.plan_many([(20, 20, 0)] * 4, [p.goal((float(sys.argv[2]), float(sys.argv[3])))] * 4, workers=2)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


def test_plan_many_stops_on_ctrl_c(tmp_path: object) -> None:
    pocket = _pocket_map(tmp_path)
    proc = subprocess.Popen(
        [sys.executable, "-c", MANY_FOREVER, str(pocket), "100", "100"], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "planning"
    import time

    time.sleep(1.0)  # inside the queries (which never end), not a timed assertion
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert out.strip() == "interrupted"


def _pocket_map(tmp: object) -> object:
    """A 200 x 200 px map with a walled 50 px pocket around its centre."""
    from pathlib import Path

    from PIL import Image

    img = np.full((200, 200), 255, dtype=np.uint8)
    img[70:131, 70:131] = 0
    img[75:126, 75:126] = 255
    path = Path(str(tmp)) / "pocket.png"
    Image.fromarray(img).save(path)
    return path
