"""Generate the car suite's scenes and problem files (maps/car/), and prove each solvable.

Deterministic: `python maps/make_car_scenes.py` writes the same bytes every time.
`python maps/make_car_scenes.py --prove` also finds a witness path for each (see below).

A car (a kinematic bicycle about its rear axle): a 4.0 x 1.8 m body whose back is 0.9 m
behind the rear axle, wheelbase 2.6 m, steering lock 0.6 rad (turning radius 3.82 m),
v in [-1.5, 3] m/s, a_v = 1 m/s^2, steering rate 0.8 rad/s, dt = 0.5 s. Every goal asks it
to arrive nearly at rest (|v| <= 0.1 m/s).

* parallel: parallel parking into a slot 6.6 m (1.65 car lengths) long, from the lane beside it;
* bay: a bay 3.2 m wide that must be entered in reverse (the goal faces out of it);
* dead-end: a U-turn in a dead-end street 6.5 m wide, less than the 11.3 m its body sweeps
  turning at full lock, so it takes a three-point turn;
* bugtrap: start inside a cup whose 5 m mouth faces away from the goal.

Two more put a forklift-sized car (2.0 x 1.0 m, back 0.4 m behind the rear axle, wheelbase
1.2 m, lock 0.7 rad: turning radius 1.42 m; v in [-0.5, 1] m/s, a_v = 0.5 m/s^2, steering
rate 0.8 rad/s, dt = 0.5 s) on maps nobody here drew, the hard suite's Navigation2 depot and
warehouse (maps/hard/), from near the hard problems' start to near their goal:

* depot, warehouse: the free pose nearest the hard problem's start and goal for the forklift
  (found by the generator on a 0.1 m x pi/8 grid with the independent checker's footprint
  test), goal radius 0.5 m, at rest.

Two scenes put a trailer behind the car (the trailer suite, benches/trailer.yaml): hitched
at the car's rear axle, its axle 2.5 m behind, its 2.3 x 1.6 m body 0.8 m behind and 1.5 m
ahead of its axle, jack-knifing beyond a hitch angle of 1 rad:

* bugtrap-trailer: the bug trap, towing;
* bay-trailer: the trailer backed into the bay, car and trailer facing out of it (within 0.3
  rad), the car's rear axle at the bay's mouth.

Parallel parking and the dead-end U-turn have no trailer version: no slot between two
parked cars takes a car and trailer reversing in, and a street narrower than the car's own
turning circle leaves a trailer no room to turn.

Proof. A scene is solvable when a path exists; `--prove` exhibits one. It plans with
mtrrt's RRT (seeds 0, 1, ... until one solves, each within 60 s) and re-checks the path
with the independent checker (tests/checker.py: the bicycle integrated on its own, its
limits, the footprint swept against every obstacle, the goal). The seed and the path's
size go into the problem file's header, so the claim can be re-run. The bay's goal faces
west at the back of a bay 3.2 m wide: the car cannot turn round inside it (its turning
circle is 7.6 m across), so it arrives reversing; the dead end is too narrow for a U-turn
in one sweep (the body's outer corner sweeps a circle of radius 5.65 m).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

OUT = Path(__file__).resolve().parent / "car"
PROOF = "# Proven solvable: "
ROOT = Path(__file__).resolve().parent.parent

LENGTH, WIDTH, REAR = 4.0, 1.8, 0.9
WHEELBASE, STEER_MAX = 2.6, 0.6
LIMITS = {
    "v_min": -1.5,
    "v_max": 3.0,
    "a_v": 1.0,
    "dt": 0.5,
    "wheelbase": WHEELBASE,
    "steer_max": STEER_MAX,
    "steer_rate": 0.8,
}
SPEED_TOLERANCE = 0.1
FORKLIFT = {"length": 2.0, "width": 1.0, "rear": 0.4}
FORKLIFT_LIMITS = {
    "v_min": -0.5,
    "v_max": 1.0,
    "a_v": 0.5,
    "dt": 0.5,
    "wheelbase": 1.2,
    "steer_max": 0.7,
    "steer_rate": 0.8,
}


@dataclass(frozen=True)
class RealScene:
    """A forklift on a map of the hard suite: start and goal poses the forklift fits at."""

    name: str
    summary: str
    start: tuple[float, float, float]
    goal: tuple[float, float]


REAL_SCENES = (
    RealScene(
        "depot", "a forklift across Navigation2's depot (30 x 15 m at 0.05 m)", (29.562, 14.512, -1.571), (0.863, 0.838)
    ),
    RealScene(
        "warehouse",
        "a forklift down Navigation2's warehouse (30 x 50 m at 0.03 m)",
        (-14.215, 7.805, 0.0),
        (-14.095, -24.055),
    ),
)


@dataclass(frozen=True)
class Scene:
    name: str
    summary: str
    bounds: tuple[float, float, float, float]
    rectangles: tuple[tuple[float, float, float, float], ...]
    start: tuple[float, float, float]
    goal: tuple[float, float]
    goal_radius: float
    goal_heading: float | None
    heading_tolerance: float | None


SCENES = (
    Scene(
        "parallel",
        "parallel parking between two parked cars, a slot 6.6 m (1.65 car lengths) long beside a 6.1 m lane; "
        "the start has passed the slot",
        (0.0, 0.0, 26.0, 8.0),
        ((2.0, 0.0, 6.2, 1.9), (12.8, 0.0, 17.0, 1.9)),
        (15.0, 4.0, 0.0),
        (8.0, 0.95),
        0.4,
        0.0,
        0.25,
    ),
    Scene(
        "bay",
        "a bay 3.2 m wide and 7 m deep, open to the west; the goal faces out of it, so the car backs in",
        (0.0, 0.0, 24.0, 14.0),
        ((17.0, 0.0, 24.0, 5.4), (17.0, 8.6, 24.0, 14.0)),
        (3.0, 7.0, 0.0),
        (22.5, 7.0),
        0.4,
        math.pi,
        0.25,
    ),
    Scene(
        "dead-end",
        "a dead-end street 6.5 m wide; the car faces its end and must leave it the other way (a three-point turn)",
        (0.0, 0.0, 30.0, 6.5),
        (),
        (24.0, 3.25, 0.0),
        (6.0, 3.25),
        1.0,
        math.pi,
        0.3,
    ),
    Scene(
        "bugtrap",
        "start inside a 12 x 12 m cup whose 5 m mouth faces away from the goal",
        (0.0, 0.0, 34.0, 24.0),
        (
            (10.0, 5.0, 24.0, 6.0),
            (10.0, 18.0, 24.0, 19.0),
            (23.0, 6.0, 24.0, 18.0),
            (10.0, 6.0, 11.0, 9.5),
            (10.0, 14.5, 11.0, 18.0),
        ),
        (18.0, 12.0, 0.0),
        (30.0, 12.0),
        1.0,
        None,
        None,
    ),
)


TRAILER = {"hitch": 2.5, "length": 2.3, "width": 1.6, "rear": 0.8, "jackknife": 1.0}


@dataclass(frozen=True)
class TrailerScene:
    """A drawn scene's map with the car towing the trailer, from its own start to its own goal."""

    name: str
    map: str
    summary: str
    start: tuple[float, float, float]
    goal: tuple[float, float]
    goal_radius: float
    goal_heading: float | None  # the car's and the trailer's, each within the tolerance
    heading_tolerance: float | None


TRAILER_SCENES = (
    TrailerScene(
        "bugtrap-trailer", "bugtrap", "the bug trap, towing a trailer", (18.0, 12.0, 0.0), (30.0, 12.0), 1.0, None, None
    ),
    TrailerScene(
        "bay-trailer",
        "bay",
        "a trailer backed into the 3.2 m bay, car and trailer facing out of it",
        (8.0, 7.0, 0.0),
        (19.5, 7.0),
        0.5,
        math.pi,
        0.3,
    ),
)


def _num(v: float) -> str:
    return repr(round(v, 6))


def scene_yaml(s: Scene) -> str:
    lines = [
        "# Generated by maps/make_car_scenes.py (car suite); a vector scene, metres, y up.",
        f"# {s.name}: {s.summary}.",
        f"bounds: [{', '.join(_num(b) for b in s.bounds)}]   # xmin, ymin, xmax, ymax; outside is obstacle",
    ]
    if s.rectangles:
        lines.append("shapes:")
        for x0, y0, x1, y1 in s.rectangles:
            lines.append(f"  - {{type: rectangle, min: [{_num(x0)}, {_num(y0)}], max: [{_num(x1)}, {_num(y1)}]}}")
    else:
        lines.append("shapes: []")
    return "\n".join(lines) + "\n"


def _query_lines(
    start: tuple[float, ...], goal: tuple[float, float], radius: float, heading: float | None, tolerance: float | None
) -> list[str]:
    """A problem file's start and goal: a car at rest, arriving at rest."""
    h = "null" if heading is None else _num(heading)
    tol = "null" if tolerance is None else _num(tolerance)
    return [
        f"start: [{', '.join(_num(c) for c in start)}, 0.0, 0.0]   # x, y, theta, v, steering angle",
        f"goal: [{_num(goal[0])}, {_num(goal[1])}]",
        f"goal_radius: {_num(radius)}",
        f"goal_heading: {h}",
        f"goal_heading_tolerance: {tol}",
        f"goal_speed_tolerance: {_num(SPEED_TOLERANCE)}   # arrive with |v| <= this",
        "goal_turn_rate_tolerance: null",
    ]


def _robot_lines(footprint: str, limits: dict[str, float]) -> list[str]:
    own = [f"  {k}: {_num(v)}" for k, v in limits.items()]
    return ["robot:", "  model: bicycle", f"  footprint: {footprint}", *own]


CAR_FOOTPRINT = f"{{type: rectangle, length: {_num(LENGTH)}, width: {_num(WIDTH)}, rear: {_num(REAR)}}}"


def _header(suite: str, summary: str, proof: str | None, *more: str) -> list[str]:
    lines = [f"# Generated by maps/make_car_scenes.py ({suite}).", f"# Scene: {summary}.", *more]
    return lines + ([f"# Proven solvable: {proof}."] if proof else [])


def problem_yaml(s: Scene, proof: str | None) -> str:
    robot = "Robot: a 4.0 x 1.8 m car about its rear axle (wheelbase 2.6 m, lock 0.6 rad)."
    lines = [
        *_header("car suite, benches/car.yaml", f"{s.summary}. {robot[:-1]}", proof),
        f"map: {s.name}.yaml",
        *_query_lines(s.start, s.goal, s.goal_radius, s.goal_heading, s.heading_tolerance),
        *_robot_lines(CAR_FOOTPRINT, LIMITS),
    ]
    return "\n".join(lines) + "\n"


def real_problem_yaml(s: RealScene, proof: str | None) -> str:
    robot = "Robot: a 2.0 x 1.0 m forklift about its rear axle (wheelbase 1.2 m, lock 0.7 rad)"
    source = "# Map: Navigation2 nav2_bringup (Apache-2.0), see maps/hard/ATTRIBUTION.md."
    footprint = f"{{type: rectangle, {', '.join(f'{k}: {_num(v)}' for k, v in FORKLIFT.items())}}}"
    lines = [
        *_header("car suite, benches/car.yaml", f"{s.summary}. {robot}", proof, source),
        f"map: ../hard/{s.name}.yaml",
        *_query_lines(s.start, s.goal, 0.5, None, None),
        *_robot_lines(footprint, FORKLIFT_LIMITS),
    ]
    return "\n".join(lines) + "\n"


def trailer_problem_yaml(s: TrailerScene, proof: str | None) -> str:
    t = TRAILER
    robot = "Robot: the car suite's car towing a trailer (hitch 2.5 m, jack-knife at 1 rad)"
    heading = "null" if s.goal_heading is None else _num(s.goal_heading)
    tolerance = "null" if s.heading_tolerance is None else _num(s.heading_tolerance)
    lines = [
        *_header("trailer suite, benches/trailer.yaml", f"{s.summary}. {robot}", proof),
        f"map: {s.map}.yaml",
        *_query_lines(s.start, s.goal, s.goal_radius, s.goal_heading, s.heading_tolerance),
        f"goal_trailer_heading: {heading}",
        f"goal_trailer_heading_tolerance: {tolerance}",
        *_robot_lines(CAR_FOOTPRINT, LIMITS),
        "  trailer:",
        f"    hitch: {_num(t['hitch'])}",
        f"    footprint: {{type: rectangle, length: {_num(t['length'])}, width: {_num(t['width'])}, "
        f"rear: {_num(t['rear'])}}}",
        f"    jackknife: {_num(t['jackknife'])}",
    ]
    return "\n".join(lines) + "\n"


def _checker() -> ModuleType:
    spec = importlib.util.spec_from_file_location("checker", ROOT / "tests" / "checker.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def prove(path: Path, tries: int = 10) -> str:
    """A witness: the first RRT seed whose path the independent checker accepts."""
    import mtrrt
    from mtrrt.problem import load_problem

    checker = _checker()
    problem = load_problem(path)
    for seed in range(tries):
        r = mtrrt.plan(problem, "rrt", seed=seed, time_limit=60.0, keep_trees=False)
        if r.solved and not checker.check_path(
            problem.map, problem.robot, r.path, r.controls, problem.start, problem.goal
        ):
            return f"rrt seed {seed} drives it in {len(r.controls)} steps, checked by tests/checker.py"
    raise SystemExit(f"{path.name}: no witness path in {tries} seeds")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prove", action="store_true", help="find and check a witness path for each scene")
    args = parser.parse_args(argv)
    OUT.mkdir(exist_ok=True)
    writers: list[tuple[str, Callable[[str | None], str]]] = []
    for s in SCENES:
        (OUT / f"{s.name}.yaml").write_text(scene_yaml(s))
        writers.append((s.name, lambda proof, s=s: problem_yaml(s, proof)))
    writers += [(r.name, lambda proof, r=r: real_problem_yaml(r, proof)) for r in REAL_SCENES]
    writers += [(t.name, lambda proof, t=t: trailer_problem_yaml(t, proof)) for t in TRAILER_SCENES]
    for name, write in writers:
        problem = OUT / f"{name}.problem.yaml"
        old = problem.read_text() if problem.exists() else ""
        proof = next((line[len(PROOF) : -1] for line in old.splitlines() if line.startswith(PROOF)), None)
        problem.write_text(write(proof))
        if args.prove:
            problem.write_text(write(prove(problem)))
        print(f"wrote {problem}", file=sys.stderr)


if __name__ == "__main__":
    main()
