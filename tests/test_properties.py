"""Property tests (hypothesis): the standing reliability suite.

Random grids, scenes, robots (disk, rectangle, polygon) and parameters:
- every solved path passes the independent checker (tests/checker.py), every tree the tree check;
- the same seed gives the same bytes;
- the native pose check is never optimistic against the checker's pixel squares;
- Python and Rust accept the same polygons (one check, in Rust);
- every loader, fed random or mutated bytes, raises only the library's ValueErrors.

About 10^4 cases in all, bounded to well under 3 minutes (small maps, low iteration
budgets). In CI (`CI` set) the cases are derandomized, so a run is repeatable; locally each
run draws new ones. `HYPOTHESIS_SCALE=10` multiplies every budget (a longer soak by hand).
"""

from __future__ import annotations

import math
import os
import random
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import mtrrt
from mtrrt import _core
from mtrrt.bench.suite import SuiteError, load_suite
from mtrrt.maps import MapData, MapError, load_map, load_scen
from mtrrt.planning import native_robot, native_world
from mtrrt.problem import Footprint, Goal, Problem, ProblemError, Robot, load_problem

from checker import check_path, check_tree, collision_mask
from conftest import MAPS

SCALE = int(os.environ.get("HYPOTHESIS_SCALE", "1"))
CI = bool(os.environ.get("CI"))
LIBRARY_ERRORS = (MapError, ProblemError, SuiteError)


def budget(n: int) -> settings:
    return settings(
        max_examples=n * SCALE,
        deadline=None,
        derandomize=CI,
        database=None if CI else settings.default.database,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large],
    )


# -- generators ----------------------------------------------------------------------


@st.composite
def convex_polygons(draw: st.DrawFn, scale: float = 1.0, offset: float = 0.0) -> list[list[float]]:
    """A convex polygon: points on an ellipse at well-separated angles."""
    k = draw(st.integers(3, 7))
    gaps = [draw(st.floats(0.3, 1.0)) for _ in range(k)]
    total = sum(gaps)
    a, b = draw(st.floats(0.3, 1.0)) * scale, draw(st.floats(0.3, 1.0)) * scale
    cx = offset + draw(st.floats(-0.3, 0.3)) * scale
    cy = draw(st.floats(-0.3, 0.3)) * scale
    angles = np.cumsum([g / total * 2 * math.pi for g in gaps])
    pts = [[cx + a * math.cos(t), cy + b * math.sin(t)] for t in angles]
    return pts if draw(st.booleans()) else pts[::-1]


@st.composite
def star_polygons(draw: st.DrawFn) -> list[list[float]]:
    """A simple, usually non-convex polygon: radii varying around the centre (the core keeps its outline)."""
    k = draw(st.integers(4, 9))
    gaps = [draw(st.floats(0.5, 1.0)) for _ in range(k)]
    total = sum(gaps)
    angles = np.cumsum([g / total * 2 * math.pi for g in gaps])
    radii = [draw(st.floats(0.6, 2.0)) for _ in range(k)]
    pts = [[r * math.cos(t), r * math.sin(t)] for r, t in zip(radii, angles, strict=True)]
    # Varying radii can line three vertices up, which the map loader rightly rejects as
    # degenerate (a turn within 2e-4 rad of straight or of folding back).
    assume(min(_turns(pts)) > 1e-3 and max(_turns(pts)) < math.pi - 1e-3)
    return pts


def _turns(pts: list[list[float]]) -> list[float]:
    """The turn at each vertex of a closed polygon, in [0, pi] (0 = straight on)."""
    p = np.asarray(pts)
    e_in, e_out = p - np.roll(p, 1, axis=0), np.roll(p, -1, axis=0) - p
    cross = e_in[:, 0] * e_out[:, 1] - e_in[:, 1] * e_out[:, 0]
    dot = (e_in * e_out).sum(axis=1)
    return [float(t) for t in np.arctan2(np.abs(cross), dot)]


@st.composite
def robots(draw: st.DrawFn) -> Robot:
    kind = draw(st.sampled_from(["disk", "rectangle", "polygon"]))
    if kind == "disk":
        fp = Footprint.disk(draw(st.floats(0.3, 1.5)))
    elif kind == "rectangle":
        fp = Footprint.rectangle(draw(st.floats(0.5, 2.5)), draw(st.floats(0.3, 1.2)))
    else:
        # Sometimes ahead of the reference point (the footprint need not contain it).
        fp = Footprint.polygon(draw(convex_polygons(scale=1.2, offset=draw(st.sampled_from([0.0, 0.0, 1.5])))))
    v_min = draw(st.sampled_from([0.0, 0.0, -1.0]))
    return Robot(
        fp,
        v_min=v_min,
        v_max=draw(st.floats(1.0, 4.0)),
        omega_max=draw(st.floats(0.5, 2.0)),
        a_v=draw(st.floats(1.0, 8.0)),
        a_omega=draw(st.floats(0.5, 4.0)),
        dt=draw(st.floats(0.25, 1.0)),
    )


@st.composite
def grids(draw: st.DrawFn) -> MapData:
    rows, cols = draw(st.integers(10, 28)), draw(st.integers(10, 28))
    density = draw(st.floats(0.0, 0.25))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    occ = rng.random((rows, cols)) < density
    res = draw(st.sampled_from([1.0, 0.5, 2.0]))
    origin = (draw(st.floats(-20, 20)), draw(st.floats(-20, 20)))
    return MapData.from_occupancy(occ, res, origin)


@st.composite
def scenes(draw: st.DrawFn) -> MapData:
    w, h = draw(st.floats(10, 30)), draw(st.floats(10, 30))
    rects, circles, polys = [], [], []
    for _ in range(draw(st.integers(0, 4))):
        x, y = draw(st.floats(0, w - 1)), draw(st.floats(0, h - 1))
        rects.append([x, y, x + draw(st.floats(0.2, 4)), y + draw(st.floats(0.2, 4))])
    for _ in range(draw(st.integers(0, 3))):
        circles.append([draw(st.floats(0, w)), draw(st.floats(0, h)), draw(st.floats(0.2, 2.5))])
    for _ in range(draw(st.integers(0, 3))):
        p = np.array(draw(st.one_of(convex_polygons(scale=2.0), star_polygons())))
        p += [draw(st.floats(2, w - 2)), draw(st.floats(2, h - 2))]
        polys.append(p.tolist())
    return MapData.from_shapes((0.0, 0.0, w, h), rects, circles, tuple(polys))


def params(draw: st.DrawFn, planner: str) -> dict[str, float | int | str]:
    p: dict[str, float | int | str] = {
        "max_iterations": draw(st.integers(30, 300)),
        "n_v": draw(st.integers(1, 6)),
        "n_omega": draw(st.integers(1, 6)),
        "goal_bias": draw(st.sampled_from([0.0, 0.05, 0.3])),
        "w2": draw(st.floats(0.0, 1.0)),
        "sight_filter": draw(st.sampled_from(["on", "off"])),
        "sample_gap": draw(st.sampled_from([0.0, 0.25, 1.0])),
    }
    if planner != "rrt":
        p["connect_radius"] = draw(st.floats(1.0, 15.0))
        p["gmm_sigma_x"] = draw(st.floats(0.5, 5.0))
        p["gmm_sigma_y"] = draw(st.floats(0.5, 5.0))
    if planner == "mt-rrt":
        p["initial_trees"] = draw(st.integers(0, 6))
        p["guided_extensions"] = draw(st.integers(1, 40))
        p["gmm_nodes"] = draw(st.integers(0, 8))
        p["contact"] = draw(st.sampled_from(["sight", "distance"]))
        p["guidance"] = draw(st.sampled_from(["follow", "gmm"]))
        p["goal_tree"] = draw(st.sampled_from(["on", "off"]))
        p["stall_after"] = draw(st.integers(1, 40))
    if planner == "b2u-rrt":
        p["heuristic_probability"] = draw(st.floats(0.0, 1.0))
    return p


@st.composite
def problems(draw: st.DrawFn) -> tuple[Problem, str, int, dict[str, float | int | str]]:
    m = draw(st.one_of(grids(), scenes()))
    robot = draw(robots())
    world, nr = native_world(m), native_robot(robot)
    xmin, ymin, xmax, ymax = m.bounds
    rng = random.Random(draw(st.integers(0, 2**32 - 1)))

    def free_point() -> tuple[float, float, float] | None:
        for _ in range(60):
            x, y, th = rng.uniform(xmin, xmax), rng.uniform(ymin, ymax), rng.uniform(-math.pi, math.pi)
            if world.state_valid(nr, x, y, th):
                return (x, y, th)
        return None

    start, goal = free_point(), free_point()
    assume(start is not None and goal is not None)
    assert start is not None and goal is not None
    # The goal must fit at some heading of the core's 16; a free pose found above does not promise it.
    assume(any(world.state_valid(nr, goal[0], goal[1], k * math.tau / 16) for k in range(16)))
    planner = draw(st.sampled_from(["rrt", "b2u-rrt", "mt-rrt"]))
    radius = draw(st.floats(0.5, 5.0))
    return (
        Problem(m, start, Goal(goal[0], goal[1], radius), robot=robot),
        planner,
        draw(st.integers(0, 2**32)),
        params(draw, planner),
    )


# -- planning --------------------------------------------------------------------------


@budget(600)
@given(problems())
def test_solved_paths_and_trees_pass_the_independent_checker(case: tuple) -> None:
    problem, planner, seed, p = case
    r = mtrrt.plan(problem, planner, seed=seed, **p)
    if r.solved:
        assert problem.start is not None and problem.goal is not None
        bad = check_path(problem.map, problem.robot, r.path, r.controls, problem.start, problem.goal)
        assert bad == [], bad[:5]
    for t in r.trees:
        bad = check_tree(problem.map, problem.robot, t.nodes, t.parents, t.kind)
        assert bad == [], (t.kind, bad[:5])


@budget(150)
@given(problems(), st.sampled_from(["duration", "length"]), st.sampled_from([0.0, 0.0, 1.0]))
def test_the_smoother_never_worsens_its_objective(case: tuple, objective: str, effort_weight: float) -> None:
    problem, planner, seed, p = case
    r = mtrrt.plan(problem, planner, seed=seed, **p)
    if not r.solved:
        return
    s = mtrrt.smooth(problem, r, seed=seed, time_limit=0.05, objective=objective, effort_weight=effort_weight)
    assert problem.start is not None and problem.goal is not None
    assert check_path(problem.map, problem.robot, s.path, s.controls, problem.start, problem.goal) == []

    def cost(stats: mtrrt.Stats) -> float:
        base = stats.duration_s if objective == "duration" else stats.trajectory_length
        assert base is not None and stats.control_effort is not None
        return base + effort_weight * stats.control_effort

    assert cost(s.stats) <= cost(r.stats) * (1 + 1e-12) + 1e-12


@budget(200)
@given(problems())
def test_the_same_seed_gives_the_same_bytes(case: tuple) -> None:
    problem, planner, seed, p = case
    a = mtrrt.plan(problem, planner, seed=seed, **p)
    b = mtrrt.plan(problem, planner, seed=seed, **p)
    assert a.path.tobytes() == b.path.tobytes() and a.controls.tobytes() == b.controls.tobytes()
    assert [(t.kind, t.nodes.tobytes(), t.parents.tobytes()) for t in a.trees] == [
        (t.kind, t.nodes.tobytes(), t.parents.tobytes()) for t in b.trees
    ]
    clock = {"time_s", "elapsed_s", "solution_time_s"}
    counts = [{k: v for k, v in r.stats.as_dict().items() if k not in clock} for r in (a, b)]
    assert counts[0] == counts[1]


@budget(1700)
@given(st.one_of(grids(), scenes()), robots(), st.integers(0, 2**32 - 1))
def test_the_pose_check_is_never_optimistic(m: MapData, robot: Robot, seed: int) -> None:
    world, nr = native_world(m), native_robot(robot)
    xmin, ymin, xmax, ymax = m.bounds
    rng = np.random.default_rng(seed)
    at = np.c_[rng.uniform(xmin, xmax, 40), rng.uniform(ymin, ymax, 40), rng.uniform(-4, 4, 40)]
    hit, out = collision_mask(m, robot, at)
    for (x, y, th), h, o in zip(at, hit, out, strict=True):
        if world.state_valid(nr, x, y, th):
            assert not h and not o, (x, y, th)


# -- one polygon check -----------------------------------------------------------------

coordinates = st.one_of(
    st.floats(-3, 3), st.sampled_from([0.0, 1e-9, 5.96e-8, 1e-5, 1e12, 2e12, 1e308]), st.floats(-1e13, 1e13)
)


@budget(3000)
@given(st.lists(st.tuples(coordinates, coordinates), min_size=3, max_size=6))
def test_python_and_rust_accept_the_same_polygons(vertices: list[tuple[float, float]]) -> None:
    try:
        fp = Footprint.polygon([list(v) for v in vertices])
        python_ok = True
    except ProblemError:
        python_ok = False
    try:
        _core.Robot({"type": "polygon", "vertices": [list(v) for v in vertices]}, 0.0, 1.0, 1.0, 1.0, 1.0, 0.5)
        rust_ok = True
    except ValueError:
        rust_ok = False
    assert python_ok == rust_ok
    if python_ok:
        native_robot(Robot(fp, 0.0, 1.0, 1.0, 1.0, 1.0, 0.5))  # the stored (ccw) form is accepted too
    # Obstacles: simple polygons (convex or not); the loaders and the native world agree.
    try:
        MapData.from_shapes((-1e12, -1e12, 1e12, 1e12), polygons=(vertices,))
        map_ok = True
    except MapError:
        map_ok = False
    try:
        _core.World((-1e12, -1e12, 1e12, 1e12), polygons=[np.array(vertices, dtype=np.float64)])
        world_ok = True
    except ValueError:
        world_ok = False
    assert map_ok == world_ok
    assert map_ok or not python_ok  # every convex footprint polygon is a valid obstacle


# -- loaders fed random and mutated bytes --------------------------------------------

SEEDS: dict[str, bytes] = {
    ".png": (MAPS / "room.png").read_bytes(),
    ".pgm": b"P5\n4 3\n255\n" + bytes([0, 255, 255, 0, 255, 128, 255, 0, 0, 255, 255, 255]),
    ".yaml": b"bounds: [0, 0, 10, 8]\nshapes:\n  - {type: rectangle, min: [1, 1], max: [2, 3]}\n"
    b"  - {type: circle, center: [5, 5], radius: 1}\n  - {type: polygon, vertices: [[6, 1], [8, 1], [7, 3]]}\n",
    ".json": b'{"bounds": [0, 0, 5, 5], "shapes": [{"type": "circle", "center": [2, 2], "radius": 1e3}]}',
    ".map": b"type octile\nheight 3\nwidth 4\nmap\n..@.\n.T..\n....\n",
    ".scen": b"version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.5\n",
    "ros": b"image: m.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
    b"occupied_thresh: 0.65\nfree_thresh: 0.2\n",
    "problem": b"map: m.pgm\nstart: [0.5, 0.5, 0]\ngoal: [3.5, 2.5]\ngoal_radius: 1\n"
    b"robot: {footprint: {type: disk, radius: 0.2}, v_max: 2}\nplanner: {n_v: 3}\n",
    "suite": b"name: s\nmaps: [m.pgm]\nplanners: [rrt, {planner: mt-rrt, label: m, params: {n_v: 3}}]\n"
    b"params: {max_iterations: 10}\nruns: 1\n",
}


@st.composite
def mutated(draw: st.DrawFn, seed: bytes) -> bytes:
    data = bytearray(seed)
    for _ in range(draw(st.integers(1, 6))):
        op = draw(st.sampled_from(["flip", "zero", "cut", "insert", "dup", "number"]))
        i = draw(st.integers(0, max(0, len(data) - 1)))
        if op == "flip" and data:
            data[i] ^= 1 << draw(st.integers(0, 7))
        elif op == "zero":
            n = draw(st.integers(1, 64))
            data[i : i + n] = bytes(len(data[i : i + n]))
        elif op == "cut":
            del data[i : i + draw(st.integers(1, 32))]
        elif op == "insert":
            data[i:i] = draw(st.binary(min_size=1, max_size=16))
        elif op == "dup":
            data[i:i] = data[i : i + draw(st.integers(1, 16))]
        else:  # a hostile number where text may expect one
            data[i:i] = draw(st.sampled_from([b"1" + b"0" * 400, b"-1e400", b".nan", b"1e155", b"-0", b"0x10"]))
    return bytes(data)


def loader_input(kind: str) -> st.SearchStrategy[bytes]:
    return st.one_of(st.binary(max_size=300), mutated(SEEDS[kind]), mutated(SEEDS[kind]))


def _load(kind: str, data: bytes, tmp: Path) -> None:
    (tmp / "m.pgm").write_bytes(SEEDS[".pgm"])
    (tmp / "m.map").write_bytes(SEEDS[".map"])
    if kind in (".png", ".pgm", ".yaml", ".json", ".map"):
        path = tmp / f"x{kind}"
        path.write_bytes(data)
        load_map(path)
    elif kind == ".scen":
        path = tmp / "x.scen"
        path.write_bytes(data)
        load_scen(path)
    elif kind == "ros":
        path = tmp / "r.yaml"
        path.write_bytes(data)
        load_map(path)
    elif kind == "problem":
        path = tmp / "p.problem.yaml"
        path.write_bytes(data)
        problem = load_problem(path)
        native_world(problem.map)  # the native side of the loaders: world and robot
        native_robot(problem.robot)
    else:
        path = tmp / "s.yaml"
        path.write_bytes(data)
        load_suite(path)


@pytest.mark.parametrize("kind", sorted(SEEDS))
def test_loaders_raise_only_library_errors(kind: str, tmp_path_factory: pytest.TempPathFactory) -> None:
    tmp = tmp_path_factory.mktemp("fuzz")

    @budget(500)
    @given(loader_input(kind))
    def check(data: bytes) -> None:
        try:
            _load(kind, data, tmp)
        except LIBRARY_ERRORS:
            pass

    check()
