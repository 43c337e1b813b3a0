"""What real robots need: full-state start and goal, reversing, approximate solutions,
a smoothed path, trajectory export and the growth animation. Every path is re-checked
by tests/checker.py."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mtrrt
from mtrrt.maps import MapData

from checker import check_path
from conftest import MAPS

CLI = [sys.executable, "-m", "mtrrt"]


def _check(problem: mtrrt.Problem, r: mtrrt.Result) -> list[str]:
    return check_path(
        problem.map,
        problem.robot,
        r.path,
        r.controls,
        problem.start,
        problem.goal,
    )


def _robot(base: mtrrt.Robot, **changes: object) -> mtrrt.Robot:
    fields = ("footprint", "v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")
    return mtrrt.Robot(**{**{f: getattr(base, f) for f in fields}, **changes})  # type: ignore[arg-type]


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_a_robot_that_cannot_stop_is_planned(bundled: dict, planner: str) -> None:
    # v_min > 0: a start given without a speed creeps at v_min.
    problem = bundled["clutter"]
    problem = problem.replace(robot=_robot(problem.robot, v_min=1.0))
    r = mtrrt.plan(problem, planner, seed=1)
    assert r.solved, r.status
    assert r.path[0, 3] == 1.0 and (r.path[:, 3] >= 1.0).all()
    assert not _check(problem, r)


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_full_state_start_and_a_goal_at_rest(bundled: dict, planner: str) -> None:
    problem = bundled["clutter"]
    x, y, th = problem.start
    problem = problem.replace(
        start=(x, y, th, 8.0, 0.5), goal=problem.goal.replace(speed_tolerance=2.0, turn_rate_tolerance=0.5)
    )
    r = mtrrt.plan(problem, planner, seed=2, time_limit=20.0)
    assert r.solved, r.status
    assert np.array_equal(r.path[0], [x, y, th, 8.0, 0.5])
    assert abs(r.path[-1, 3]) <= 2.0 and abs(r.path[-1, 4]) <= 0.5
    assert not _check(problem, r)


def test_impossible_goal_speed_is_rejected(bundled: dict) -> None:
    problem = bundled["clutter"]
    problem = problem.replace(robot=_robot(problem.robot, v_min=1.0), goal=problem.goal.replace(speed_tolerance=0.5))
    with pytest.raises(ValueError, match=r"goal_speed_tolerance.*0\.5"):
        mtrrt.plan(problem, "rrt")
    with pytest.raises(ValueError, match=r"goal_speed_tolerance must be a finite number >= 0"):
        bundled["clutter"].goal.replace(speed_tolerance=-1.0)
    with pytest.raises(ValueError, match=r"start must be \[x, y, theta\]"):
        bundled["clutter"].replace(start=(1.0, 2.0, 0.0, 1.0))


def _dead_end() -> mtrrt.Problem:
    """A corridor 7 wide, open to the west and closed at its east end, too narrow for the
    10 x 4 box to turn round (its diagonal is 10.8): facing the dead end, the robot can
    only leave backwards."""
    walls = np.array([[40.0, 0.0, 160.0, 40.0], [40.0, 47.0, 160.0, 90.0], [150.0, 40.0, 160.0, 47.0]])
    m = MapData.from_shapes((0.0, 0.0, 160.0, 90.0), rectangles=walls)
    robot = mtrrt.Robot(mtrrt.Footprint.rectangle(10.0, 4.0), -5.0, 5.0, 0.6, 5.0, 1.2, 0.5)
    return mtrrt.Problem(map=m, start=(120.0, 43.5, 0.0), goal=mtrrt.Goal(15.0, 43.5, 6.0), robot=robot)


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_the_only_way_out_is_reversing(planner: str) -> None:
    problem = _dead_end()
    r = mtrrt.plan(problem, planner, seed=3, time_limit=20.0)
    assert r.solved, r.status
    assert (r.controls[:, 0] < 0).any()
    assert not _check(problem, r)
    # Without reverse gear there is no way out: an approximate answer, honestly marked.
    forward_only = problem.replace(robot=_robot(problem.robot, v_min=0.0))
    r = mtrrt.plan(forward_only, planner, seed=3, max_iterations=3000)
    assert not r.solved and r.approximate and r.goal_distance > 0
    assert r.stats.trajectory_length is None and r.stats.approximate_length is not None


def test_unsolved_cli_says_approximate_and_exits_1(tmp_path: Path) -> None:
    out = subprocess.run(
        [*CLI, "plan", str(MAPS / "maze.png"), "--max-iterations", "30", "--json"], capture_output=True, text=True
    )
    assert out.returncode == 1
    doc = json.loads(out.stdout)
    assert doc["approximate"] is True and doc["solved"] is False
    assert doc["stats"]["trajectory_length"] is None and doc["stats"]["solution_time_s"] is None
    assert doc["stats"]["goal_distance"] > 0
    text = subprocess.run(
        [*CLI, "plan", str(MAPS / "maze.png"), "--max-iterations", "30"], capture_output=True, text=True
    )
    assert text.returncode == 1 and "approximate path" in text.stdout and "time to first solution" not in text.stdout


@pytest.mark.parametrize("planner", ["rrt", "mt-rrt"])
def test_smoothing_shortens_and_keeps_every_limit(bundled: dict, planner: str) -> None:
    problem = bundled["room"]
    shorter = 0
    for seed in range(5):
        r = mtrrt.plan(problem, planner, seed=seed)
        s = mtrrt.smooth(problem, r, seed=seed)
        assert not _check(problem, s), seed
        assert s.trajectory_length is not None and r.trajectory_length is not None
        assert s.trajectory_length <= r.trajectory_length + 1e-9
        assert s.stats.extras["raw_length"] == r.trajectory_length
        shorter += s.trajectory_length < 0.95 * r.trajectory_length
    assert shorter >= 3


def test_trajectory_export(tmp_path: Path, bundled: dict) -> None:
    problem = bundled["clutter"]
    r = mtrrt.plan(problem, "rrt", seed=4)
    traj = r.trajectory()
    assert traj.shape == (len(r.path), 6)
    assert np.allclose(np.diff(traj[:, 0]), problem.robot.dt) and traj[0, 0] == 0.0
    assert np.array_equal(traj[:, 1:], r.path)
    out = subprocess.run(
        [
            *CLI,
            "plan",
            str(MAPS / "clutter.png"),
            "--planner",
            "rrt",
            "--seed",
            "4",
            "--trajectory",
            str(tmp_path / "t.csv"),
        ],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    with (tmp_path / "t.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["t", "x", "y", "theta", "v", "omega"]
    assert np.allclose(np.array(rows[1:], dtype=float), traj)
    subprocess.run(
        [
            *CLI,
            "plan",
            str(MAPS / "clutter.png"),
            "--planner",
            "rrt",
            "--seed",
            "4",
            "--trajectory",
            str(tmp_path / "t.json"),
        ],
        check=True,
        capture_output=True,
    )
    doc = json.loads((tmp_path / "t.json").read_text())
    assert doc["columns"][0] == "t" and np.allclose(doc["rows"], traj) and doc["approximate"] is False
    bad = subprocess.run(
        [*CLI, "plan", str(MAPS / "clutter.png"), "--trajectory", str(tmp_path / "t.txt")],
        capture_output=True,
        text=True,
    )
    assert bad.returncode == 2 and "--trajectory must end in .csv or .json" in bad.stderr


def test_animation_is_small_and_bounded(tmp_path: Path, bundled: dict) -> None:
    from PIL import Image

    from mtrrt.animation import animate

    problem = bundled["maze"]
    r = mtrrt.plan(problem, "mt-rrt", seed=1, record_invalid=True)
    assert len(r.invalid_log) == r.stats.invalid_connections
    gif = animate(problem, r, tmp_path / "maze.gif", frames=12, dpi=50)
    with Image.open(gif) as im:
        assert 2 <= im.n_frames <= 12
    assert gif.stat().st_size < 5_000_000
    with pytest.raises(ValueError, match=r"\.gif or \.mp4"):
        animate(problem, r, tmp_path / "maze.avi")
    with pytest.raises(ValueError, match=r"frames must be"):
        animate(problem, r, tmp_path / "maze.gif", frames=1)


# ----------------------------------------------------------------------------- tight accelerations

DYNAMICS = Path(__file__).resolve().parents[1] / "maps" / "dynamics"


@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_tight_accelerations_solved_arriving_at_rest(planner: str) -> None:
    # The dynamics suite's kinked corridor: a box, a·dt = 0.025 against a speed range of 1,
    # the goal at rest (|v| <= 0.05) facing east. Before braking-aware trees and multi-step
    # Extends, RRT and MT-RRT did not leave the first room here.
    problem = mtrrt.load_problem(DYNAMICS / "kinked.problem.yaml")
    # An anytime planner (SST) improves until its budget ends: a smaller one keeps this quick.
    iterations = 100_000 if planner == "sst" else 3_000_000
    r = mtrrt.plan(problem, planner, seed=1, max_iterations=iterations, time_limit=120.0, keep_trees=False)
    assert r.solved, (r.status, r.stats.goal_distance)
    assert abs(r.path[-1, 3]) <= 0.05
    assert not _check(problem, r)


def _brakes_to_rest(problem: mtrrt.Problem, nodes: np.ndarray) -> np.ndarray:
    """Which states (N, 5) can brake to rest with every pose free, under one of three
    manoeuvres (turn rate toward 0, or as hard as allowed either way), re-simulated here
    from the robot's limits alone."""
    from checker import arc_end, collision_mask

    rob = problem.robot
    dv, dw = rob.a_v * rob.dt, rob.a_omega * rob.dt
    ok = np.zeros(len(nodes), dtype=bool)
    for target in (0.0, np.inf, -np.inf):
        s = nodes.copy()
        free = np.ones(len(nodes), dtype=bool)
        while True:
            moving = (s[:, 3] != 0) | (s[:, 4] != 0)
            if not moving.any():
                break
            v = np.where(np.abs(s[:, 3]) <= dv, 0.0, s[:, 3] - np.sign(s[:, 3]) * dv)
            goal_w = np.where(v == 0, 0.0, target)
            w = np.clip(goal_w, np.maximum(s[:, 4] - dw, -rob.omega_max), np.minimum(s[:, 4] + dw, rob.omega_max))
            end = arc_end(s[:, :3], v, w, rob.dt)
            hit, out = collision_mask(problem.map, rob, end[moving])
            free[np.nonzero(moving)[0][hit | out]] = False
            s = np.column_stack([end, v, w])
        ok |= free
    return ok


def test_stoppable_trees_hold_only_states_that_can_brake() -> None:
    problem = mtrrt.load_problem(DYNAMICS / "kinked.problem.yaml")
    stoppable = mtrrt.plan(problem, "rrt", seed=2, max_iterations=1500)
    nodes = stoppable.trees[0].nodes
    assert len(nodes) > 1000
    assert _brakes_to_rest(problem, nodes).all()
    # Without the test some nodes are inevitable collisions (the check above can fail).
    unchecked = mtrrt.plan(problem, "rrt", seed=2, max_iterations=1500, stoppable="off")
    assert not _brakes_to_rest(problem, unchecked.trees[0].nodes).all()


def test_paper_extend_takes_one_step_per_sample() -> None:
    problem = mtrrt.load_problem(DYNAMICS / "kinked.problem.yaml")
    paper = {"extend_steps": 1, "stoppable": "off", "brake_to_goal": "off", "approach_bias": 0.0}
    one = mtrrt.plan(problem, "rrt", seed=0, max_iterations=400, **paper)
    many = mtrrt.plan(problem, "rrt", seed=0, max_iterations=400)
    # One node per successful Extend with the paper's Extend; several with extend_steps.
    assert one.stats.nodes - 1 == one.stats.extend_calls - one.stats.rooted_invalid
    assert many.stats.nodes - 1 > many.stats.extend_calls - many.stats.rooted_invalid
    with pytest.raises(ValueError, match=r"extend_steps.*0"):
        mtrrt.plan(problem, "rrt", extend_steps=0)
    with pytest.raises(ValueError, match=r"stoppable.*maybe"):
        mtrrt.plan(problem, "sst", stoppable="maybe")
    with pytest.raises(ValueError, match=r"approach_bias.*1\.5"):
        mtrrt.plan(problem, "mt-rrt", approach_bias=1.5)


def test_parallel_parking_needs_the_goal_approach() -> None:
    # Only reversing reaches the slot, and it must end at rest facing east: position samples
    # alone rarely pull the tree to that heading (RRT solved 4 of 10 seeds in 5 s without it).
    problem = mtrrt.load_problem(DYNAMICS / "parking.problem.yaml")
    r = mtrrt.plan(problem, "rrt", seed=0, max_iterations=2_000_000, time_limit=120.0, keep_trees=False)
    assert r.solved, r.status
    assert (r.controls[:, 0] < 0).any(), "parking backwards"
    assert abs(r.path[-1, 3]) <= 0.05
    assert not _check(problem, r)
