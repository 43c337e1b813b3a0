"""Car-like robots: the bicycle model through the Python API, problem files, the CLI and
the car suite (benches/car.yaml), every path re-checked by the independent checker."""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import mtrrt
from mtrrt.bench.suite import load_suite
from mtrrt.maps import MapData
from mtrrt.problem import Footprint, Goal, Problem, ProblemError, Robot, load_problem

from checker import check_path, check_tree, collision_mask
from conftest import ROOT

DRAWN = ("parallel", "bay", "dead-end", "bugtrap")  # scenes the generator draws
CAR_SCENES = (*DRAWN, "depot", "warehouse")  # and a forklift on two Nav2 maps
TOWING = ("bugtrap-trailer", "bay-trailer")  # the trailer suite's scenes
CAR = ROOT / "maps" / "car"


def car(**changes: object) -> Robot:
    given = {"wheelbase": 2.6, "steer_max": 0.6, "v_min": -1.5, "v_max": 3.0, "dt": 0.5, "a_v": 1.0, "steer_rate": 0.8}
    return Robot.bicycle(Footprint.rectangle(4.0, 1.8, rear=0.9), **{**given, **changes})  # type: ignore[arg-type]


def _generator() -> object:
    spec = importlib.util.spec_from_file_location("make_car_scenes", ROOT / "maps" / "make_car_scenes.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules["make_car_scenes"] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_a_bicycle_derives_its_turn_limits_and_round_trips() -> None:
    r = car()
    assert r.model == "bicycle" and r.a_omega == 0.0
    assert r.omega_max == pytest.approx(3.0 * math.tan(0.6) / 2.6)
    assert Robot.from_dict(r.to_dict()) == r
    first = car(a_v=None, steer_rate=None)  # type: ignore[arg-type]
    assert first.a_v == pytest.approx(4.5 / 0.5) and first.steer_rate == pytest.approx(2 * 0.6 / 0.5)
    body = Footprint.rectangle(4.0, 1.8, rear=0.9)
    assert body.kind == "polygon" and min(x for x, _ in body.vertices or ()) == pytest.approx(-0.9)


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"wheelbase": 0.0}, "robot.wheelbase"),
        ({"steer_max": 1.6}, "robot.steer_max"),
        ({"steer_rate": -1.0}, "robot.steer_rate"),
    ],
)
def test_bad_steering_names_the_field_and_value(changes: dict[str, float], field: str) -> None:
    with pytest.raises(ProblemError, match=field) as err:
        car(**changes)
    assert str(next(iter(changes.values()))) in str(err.value)


def test_bad_robot_mappings_are_named() -> None:
    with pytest.raises(ProblemError, match="unknown bicycle robot key 'omega_max'"):
        Robot.from_dict({**car().to_dict(), "omega_max": 1.0})
    with pytest.raises(ProblemError, match="robot wheelbase is missing"):
        Robot.from_dict({"model": "bicycle", "v_min": 0, "v_max": 1, "dt": 0.5, "steer_max": 0.5})
    with pytest.raises(ProblemError, match="robot model must be one of"):
        Robot.from_dict({"model": "tank"})
    with pytest.raises(ProblemError, match="bicycle's; the unicycle has none"):
        Robot(Footprint.disk(1.0), 0.0, 1.0, 1.0, 1.0, 1.0, 0.5, wheelbase=2.0)


def test_a_start_holds_the_steering_angle_and_must_be_within_the_lock() -> None:
    m = MapData.from_shapes((0.0, 0.0, 40.0, 20.0))
    p = Problem(m, (5.0, 10.0, 0.0, 1.0, 0.3), Goal(30.0, 10.0, 2.0), robot=car())
    r = mtrrt.plan(p, "rrt", seed=0, max_iterations=20000)
    assert r.solved and r.path.shape[1] == 6
    assert r.path[0, 5] == pytest.approx(0.3) and r.path[0, 4] == pytest.approx(1.0 * math.tan(0.3) / 2.6)
    assert check_path(m, p.robot, r.path, r.controls, p.start, p.goal) == []
    with pytest.raises(ValueError, match=r"\(v, steering angle\) outside"):
        mtrrt.plan(Problem(m, (5.0, 10.0, 0.0, 1.0, 0.9), Goal(30.0, 10.0, 2.0), robot=car()), "rrt", seed=0)


def test_the_checker_catches_what_a_car_cannot_do() -> None:
    m = MapData.from_shapes((0.0, 0.0, 40.0, 20.0))
    p = Problem(m, (5.0, 10.0, 0.0), Goal(30.0, 10.0, 2.0), robot=car())
    r = mtrrt.plan(p, "rrt", seed=1, max_iterations=20000)
    assert r.solved and check_path(m, p.robot, r.path, r.controls, p.start, p.goal) == []
    k = len(r.controls) // 2
    snapped = r.path.copy()
    snapped[k + 1, 5] = snapped[k, 5] + 0.5  # steering faster than 0.8 rad/s x 0.5 s
    msgs = check_path(m, p.robot, snapped, r.controls, p.start, p.goal)
    assert any("d phi" in s for s in msgs) and any("omega" in s for s in msgs), msgs
    locked = r.path.copy()
    locked[k + 1, 5] = 0.7  # past the 0.6 rad lock, its turn rate and control to match
    locked[k + 1, 4] = locked[k + 1, 3] * math.tan(0.7) / 2.6
    controls = r.controls.copy()
    controls[k, 1] = 0.7
    msgs = check_path(m, p.robot, locked, controls, p.start, p.goal)
    assert any("exceeds steer_max" in s for s in msgs), msgs


def test_car_suite_validates_and_matches_its_generator(tmp_path: Path) -> None:
    suite = load_suite(ROOT / "benches" / "car.yaml")
    assert [m.path.name for m in suite.maps] == [f"{n}.problem.yaml" for n in CAR_SCENES]
    gen = _generator()
    gen.OUT = tmp_path  # type: ignore[attr-defined]
    for name in (*CAR_SCENES, *TOWING):
        (tmp_path / f"{name}.problem.yaml").write_text((CAR / f"{name}.problem.yaml").read_text())
    gen.main([])  # type: ignore[attr-defined]
    for name in (*CAR_SCENES, *TOWING):
        for suffix in (".yaml", ".problem.yaml") if name in DRAWN else (".problem.yaml",):
            assert (tmp_path / f"{name}{suffix}").read_bytes() == (CAR / f"{name}{suffix}").read_bytes(), name
        assert "# Proven solvable: rrt seed" in (CAR / f"{name}.problem.yaml").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in CAR.iterdir())


@pytest.mark.parametrize("name", CAR_SCENES)
def test_car_start_and_goal_are_free(name: str) -> None:
    p = load_problem(CAR / f"{name}.problem.yaml")
    assert p.robot.model == "bicycle" and p.goal is not None and p.goal.speed_tolerance == 0.1
    goal_pose = (p.goal.x, p.goal.y, p.goal.heading or 0.0)
    hit, out = collision_mask(p.map, p.robot, np.array([p.start[:3], goal_pose]))
    assert not hit.any() and not out.any()


@pytest.mark.parametrize("name", CAR_SCENES)
@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_every_planner_drives_every_car_scene(name: str, planner: str) -> None:
    p = load_problem(CAR / f"{name}.problem.yaml")
    # SST is anytime: it spends its whole budget, so it gets one of samples it solves in.
    budget = (150_000 if name in DRAWN else 20_000) if planner == "sst" else 2_000_000
    trees = planner == "mt-rrt" and name in DRAWN  # the big maps' trees take long to re-check
    r = mtrrt.plan(p, planner, seed=0, time_limit=60.0, max_iterations=budget, keep_trees=trees)
    assert r.solved, f"{planner} on {name}: {r.status}"
    assert check_path(p.map, p.robot, r.path, r.controls, p.start, p.goal) == []
    for tree in r.trees:
        assert check_tree(p.map, p.robot, tree.nodes, tree.parents, tree.kind) == [], tree.kind


def test_the_bay_is_entered_in_reverse() -> None:
    p = load_problem(CAR / "bay.problem.yaml")
    r = mtrrt.plan(p, "mt-rrt", seed=3, time_limit=60.0, max_iterations=2_000_000)
    assert r.solved and r.path[-1, 0] > 17.0 and abs(r.path[-1, 2]) > 2.8
    # Inside the bay (rear axle past its mouth) the car only ever moves backwards, east.
    inside = r.path[1:, 0] > 19.0
    assert (r.path[1:, 3][inside] <= 0.0).all()


def test_smoothing_a_car_path_keeps_it_a_car_path() -> None:
    p = load_problem(CAR / "dead-end.problem.yaml")
    r = mtrrt.plan(p, "rrt", seed=0, time_limit=60.0, max_iterations=2_000_000, keep_trees=False)
    smoothed = mtrrt.smooth(p, r, attempts=20, time_limit=5.0)
    assert smoothed.path.shape[1] == 6
    assert check_path(p.map, p.robot, smoothed.path, smoothed.controls, p.start, p.goal) == []
    assert smoothed.stats.duration_s <= r.stats.duration_s + 1e-9


def test_the_animation_drives_the_car_along_its_path(tmp_path: Path) -> None:
    from PIL import Image

    from mtrrt.animation import animate

    p = load_problem(CAR / "dead-end.problem.yaml")
    r = mtrrt.plan(p, "rrt", seed=0, time_limit=60.0, max_iterations=2_000_000)
    gif = animate(p, r, tmp_path / "car.gif", frames=12, dpi=40)
    with Image.open(gif) as im:
        frames = []
        for k in range(im.n_frames):
            im.seek(k)
            frames.append(np.asarray(im.convert("RGB"), dtype=np.int16))
    # The last frames hold the final picture; only the car, at the start and then at the
    # goal, tells them apart.
    assert len(frames) == 12 and np.abs(frames[-1] - frames[-2]).sum() > 0


def test_cli_plans_a_car_from_a_problem_file_and_from_flags(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "mtrrt", "plan", str(CAR / "dead-end.problem.yaml"), "--seed", "0", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert np.asarray(doc["path"]).shape[1] == 6
    flags = [
        "--model",
        "bicycle",
        "--wheelbase",
        "8",
        "--steer-max",
        "0.5",
        "--v-min",
        "-10",
        "--plot",
        str(tmp_path / "c.png"),
    ]
    out = subprocess.run(
        [sys.executable, "-m", "mtrrt", "plan", "room", "--seed", "0", *flags],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "c.png").stat().st_size > 0
    out = subprocess.run(
        [sys.executable, "-m", "mtrrt", "plan", str(CAR / "bay.problem.yaml"), "--omega-max", "1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert out.returncode == 2 and "--omega-max is the unicycle's" in out.stderr


def test_trailer_suite_lists_the_trailer_scenes() -> None:
    suite = load_suite(ROOT / "benches" / "trailer.yaml")
    assert [m.path.name for m in suite.maps] == [f"{n}.problem.yaml" for n in TOWING]
    for name in TOWING:
        robot = load_problem(CAR / f"{name}.problem.yaml").robot
        assert robot.trailer is not None and robot.trailer.hitch == 2.5


@pytest.mark.parametrize("name", TOWING)
@pytest.mark.parametrize("planner", mtrrt.PLANNERS)
def test_every_planner_tows_through_every_trailer_scene(name: str, planner: str) -> None:
    p = load_problem(CAR / f"{name}.problem.yaml")
    budget = 150_000 if planner == "sst" else 2_000_000
    trees = planner in ("mt-rrt", "rrt") and name == "bugtrap-trailer"
    # Backing a trailer into the bay defeats the RRTs on most seeds (the trailer suite
    # measures how often); seed 1 is one each solves within the budget.
    seed = 1 if name == "bay-trailer" else 0
    r = mtrrt.plan(p, planner, seed=seed, time_limit=120.0, max_iterations=budget, keep_trees=trees)
    assert r.solved, f"{planner} on {name}: {r.status}"
    assert r.path.shape[1] == 7  # x, y, theta, v, omega, phi, the trailer's heading
    assert check_path(p.map, p.robot, r.path, r.controls, p.start, p.goal) == []
    for tree in r.trees:
        assert check_tree(p.map, p.robot, tree.nodes, tree.parents, tree.kind) == [], tree.kind


def test_the_checker_catches_what_a_trailer_cannot_do() -> None:
    p = load_problem(CAR / "bugtrap-trailer.problem.yaml")
    r = mtrrt.plan(p, "kpiece", seed=0, time_limit=60.0)
    assert r.solved and check_path(p.map, p.robot, r.path, r.controls, p.start, p.goal) == []
    k = len(r.path) // 2
    swung = r.path.copy()
    swung[k:, 6] += 0.2  # the trailer's heading jumps
    msgs = check_path(p.map, p.robot, swung, r.controls, p.start, p.goal)
    assert any("trailer's heading ends at" in s for s in msgs), msgs
    folded = r.path.copy()
    folded[:, 6] = folded[:, 2] + 1.2  # every state past the 1 rad jack-knife limit
    msgs = check_path(p.map, p.robot, folded, r.controls, p.start, p.goal)
    assert any("jack-knife" in s for s in msgs), msgs
    # A longer hitch puts the trailer through the cup's wall behind the start.
    from mtrrt.problem import Trailer

    assert p.robot.trailer is not None
    long = Trailer(hitch=8.0, footprint=p.robot.trailer.footprint, jackknife=1.0)
    robot = dataclasses.replace(p.robot, trailer=long)
    msgs = check_path(p.map, robot, r.path, r.controls, p.start, p.goal)
    assert any("trailer's footprint collides" in s or "leaves the map" in s for s in msgs), msgs


def test_bad_trailers_and_trailer_goals_are_named() -> None:
    from mtrrt.problem import Trailer

    body = Footprint.rectangle(2.3, 1.6, rear=0.8)
    with pytest.raises(ProblemError, match=r"robot\.trailer\.hitch.*-1"):
        car(trailer=Trailer(hitch=-1.0, footprint=body))  # type: ignore[arg-type]
    with pytest.raises(ProblemError, match=r"robot\.trailer\.jackknife"):
        car(trailer=Trailer(hitch=2.0, footprint=body, jackknife=4.0))  # type: ignore[arg-type]
    with pytest.raises(ProblemError, match="needs a car"):
        Robot(Footprint.disk(1.0), 0.0, 1.0, 1.0, 1.0, 1.0, 0.5, trailer=Trailer(hitch=2.0, footprint=body))
    with pytest.raises(ProblemError, match="unknown robot trailer key 'length'"):
        Trailer.from_dict({"hitch": 2.0, "footprint": {"type": "disk", "radius": 1.0}, "length": 3})
    with pytest.raises(ProblemError, match="goal_trailer_heading_tolerance must be given"):
        Goal(1.0, 1.0, radius=1.0, trailer_heading=0.5)
    with pytest.raises(ProblemError, match="goal_trailer_heading_tolerance"):
        Goal(1.0, 1.0, radius=1.0, trailer_heading=0.5, trailer_heading_tolerance=-1.0)
    # A start that has already jack-knifed: the trailer's heading given as a sixth value.
    p = load_problem(CAR / "bugtrap-trailer.problem.yaml")
    folded = p.replace(start=(18.0, 12.0, 0.0, 0.0, 0.0, 1.4))
    with pytest.raises(ValueError, match="jack-knifed"):
        mtrrt.plan(folded, "rrt", seed=0)
    # The trailer round-trips through its problem file's form.
    assert Robot.from_dict(p.robot.to_dict()) == p.robot


def test_cli_plans_a_trailer_and_plots_it(tmp_path: Path) -> None:
    problem = CAR / "bugtrap-trailer.problem.yaml"
    cmd = [sys.executable, "-m", "mtrrt", "plan", str(problem), "--planner", "kpiece", "--seed", "0", "--json"]
    out = subprocess.run([*cmd, "--plot", str(tmp_path / "t.png")], capture_output=True, text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert np.asarray(json.loads(out.stdout)["path"]).shape[1] == 7
    assert (tmp_path / "t.png").stat().st_size > 0


def test_a_trailer_goal_reads_the_trailers_heading() -> None:
    goal = Goal(0.0, 0.0, radius=1.0, trailer_heading=math.pi, trailer_heading_tolerance=0.3)
    assert goal.contains((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.pi - 0.2))
    assert not goal.contains((0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
    with pytest.raises(ProblemError, match="needs it seventh"):
        goal.contains((0.0, 0.0, 0.0, 0.0, 0.0))
