"""The lower bounds of `mtrrt.bounds` hold: no solved path of any planner, smoothed for
length or not, is shorter or quicker than its problem's bounds, and the bounds are more
than the straight line where walls are in the way."""

from __future__ import annotations

import math

import numpy as np
import pytest

import mtrrt
from mtrrt.bounds import bounds, drive_time, reference_radius
from mtrrt.maps import MapData
from mtrrt.planning import native_world
from mtrrt.problem import Footprint

from conftest import MAPS

PROBLEMS = sorted(
    [*MAPS.glob("*.problem.yaml"), *(MAPS / "dynamics").glob("*.problem.yaml"), *(MAPS / "hard").glob("*.problem.yaml")]
    + sorted((MAPS / "car").glob("*.problem.yaml"))
)


@pytest.mark.parametrize("path", PROBLEMS, ids=lambda p: p.stem.removesuffix(".problem"))
def test_no_solution_beats_the_bounds(path) -> None:
    problem = mtrrt.load_problem(path)
    b = bounds(problem)
    assert problem.start is not None and problem.goal is not None
    straight = max(
        0.0, math.hypot(problem.start[0] - problem.goal.x, problem.start[1] - problem.goal.y) - problem.goal.radius
    )
    assert straight <= b.length and 0 < b.duration
    solved = 0
    for planner in ("rrt", "mt-rrt"):
        for seed in range(2):
            r = mtrrt.plan(problem, planner, seed=seed, time_limit=2.0, keep_trees=False)
            if not r.solved:
                continue
            solved += 1
            for s in (r, mtrrt.smooth(problem, r, seed=seed, objective="length", time_limit=0.2)):
                assert s.stats.trajectory_length is not None and s.stats.duration_s is not None
                assert b.length <= s.stats.trajectory_length + 1e-9, (planner, seed)
                assert b.duration <= s.stats.duration_s + 1e-9, (planner, seed)
    assert solved >= 1


def test_walls_raise_the_length_bound_above_the_straight_line() -> None:
    maze = mtrrt.load_problem("maze")
    assert maze.start is not None and maze.goal is not None
    straight = math.hypot(maze.start[0] - maze.goal.x, maze.start[1] - maze.goal.y) - maze.goal.radius
    assert bounds(maze).length > 1.5 * straight


def test_drive_time_is_the_trapezoid() -> None:
    # 10 m from rest, top 2 m/s, 1 m/s^2: 2 s up (2 m), 3 s cruise (6 m), 2 s down (2 m).
    assert drive_time(10.0, 0.0, 2.0, 1.0, 0.0) == pytest.approx(7.0)
    assert drive_time(10.0, 0.0, 2.0, 1.0, None) == pytest.approx(6.0)  # no braking
    # Too short to reach the top: up and down meet at sqrt(a L) = 1 m/s.
    assert drive_time(1.0, 0.0, 2.0, 1.0, 0.0) == pytest.approx(2.0)
    assert drive_time(0.0, 0.0, 2.0, 1.0, 0.0) == 0.0
    # A goal speed it cannot reach anyway asks for no braking: sqrt(2 a L) = 1.41 m/s.
    assert drive_time(1.0, 0.0, 2.0, 1.0, 1.9) == pytest.approx(math.sqrt(2.0))


def test_the_reference_radius_is_the_disk_about_the_reference_point() -> None:
    assert reference_radius(Footprint.disk(3.0)) == 3.0
    assert reference_radius(Footprint.rectangle(0.5, 0.25)) == 0.125
    square = Footprint.polygon([[-1, -1], [3, -1], [3, 3], [-1, 3]])
    assert reference_radius(square) == pytest.approx(1.0)
    ahead = Footprint.polygon([[1, -1], [3, -1], [3, 1], [1, 1]])  # the reference point outside
    assert reference_radius(ahead) == 0.0


def test_world_distances_are_exact() -> None:
    # A 100 x 100 scene with a square and a disk: distances in closed form.
    m = MapData.from_shapes((0, 0, 100, 100), rectangles=([40, 40, 60, 60],), circles=([20, 80, 5],))
    pts = np.random.default_rng(0).uniform(-5, 105, size=(500, 2))
    x, y = pts[:, 0], pts[:, 1]
    outside = np.clip(np.minimum.reduce([x, 100 - x, y, 100 - y]), 0, None)
    square = np.hypot(np.clip(np.abs(x - 50) - 10, 0, None), np.clip(np.abs(y - 50) - 10, 0, None))
    disk = np.clip(np.hypot(x - 20, y - 80) - 5, 0, None)
    want = np.minimum.reduce([outside, square, disk])
    got = native_world(m).distances(pts)
    assert np.allclose(got, want, atol=1e-9) and (want == 0).sum() > 20 and (want > 5).sum() > 100
    assert native_world(m).distances(np.array([[np.nan, 1.0]])).tolist() == [0.0]
    with pytest.raises(ValueError, match="shape"):
        native_world(m).distances(np.zeros((3, 3)))
