"""The typed face of the native planner: Problem in, Result out."""

from __future__ import annotations

import dataclasses
import math
import os
import time
import weakref
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any, TypeVar

import numpy as np

from mtrrt import _core, provenance
from mtrrt.errors import shown
from mtrrt.maps import MapData, MapError
from mtrrt.problem import Problem, ProblemError, Robot

PLANNERS: tuple[str, ...] = tuple(_core.PLANNERS)
_Frozen = TypeVar("_Frozen", "Stats", "Result")

# One native world per MapData object: building the BVH and clearance field is the
# costly part of set-up, and a bench plans many times on one map.
_worlds: dict[int, _core.World] = {}


@dataclass(frozen=True)
class Tree:
    """One search tree: `nodes` (M, 5) as [x, y, theta, v, omega], `parents` (M,) with -1
    for a root, `born` (M,) the iteration at which each node was added."""

    kind: str  # "rooted" | "heuristic" | "goal"
    nodes: np.ndarray
    parents: np.ndarray
    born: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.uint64))


@dataclass(frozen=True)
class Stats:
    """The statistics of one run: the paper's metrics and the counts behind them. The
    fields are the core's (`mtrrt._core.STATS_FIELDS`, checked by the tests); `extras`
    holds the planner's own counts by name."""

    elapsed_s: float  # wall time of the whole run, set-up included
    solution_time_s: float | None  # wall time to the first solution; None when unsolved
    trajectory_length: float | None  # arc length of the returned path; None when unsolved
    approximate_length: float | None  # length of the approximate path of an unsolved run
    duration_s: float | None  # seconds to drive the returned path; None when unsolved
    control_effort: float | None  # integral of a^2 + alpha^2 over the returned path; None when unsolved
    goal_distance: float  # how far the returned path ends from the goal disk
    invalid_connections: int  # connections whose collision check failed (every tree)
    rooted_invalid: int  # those of the rooted tree alone (the paper's measure)
    extend_calls: int  # Extends of the rooted tree (Monte-Carlo motions for SST, KPIECE1)
    iterations: int  # samples drawn
    nodes: int  # nodes over all trees
    collision_checks: int  # pose and motion checks
    extras: dict[str, float | int] = field(default_factory=dict)

    @property
    def time_s(self) -> float:
        """Time to the first solution; the whole run's time when unsolved (the bench's "time")."""
        return self.elapsed_s if self.solution_time_s is None else self.solution_time_s

    def as_dict(self) -> dict[str, Any]:
        """Every statistic by name, the extras and `time_s` included."""
        out: dict[str, Any] = {f.name: getattr(self, f.name) for f in fields(self) if f.name != "extras"}
        out["time_s"] = self.time_s
        out.update(self.extras)
        return out


@dataclass(frozen=True)
class Result:
    """What one planning run returns.

    `path` (N, 5) and `controls` (N-1, 3) as [v, omega, duration]. When unsolved,
    `approximate` is True and the path leads to the state closest to the goal
    (`stats.goal_distance` away).
    """

    solved: bool
    status: str
    planner: str
    seed: int
    path: np.ndarray
    controls: np.ndarray
    trees: tuple[Tree, ...]
    stats: Stats
    params: dict[str, Any] = field(default_factory=dict)
    preset: str = "default"
    approximate: bool = False
    invalid_log: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    cost_history: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    @property
    def time_s(self) -> float:
        """Time to the first solution; the whole run's time when unsolved."""
        return self.stats.time_s

    @property
    def trajectory_length(self) -> float | None:
        return self.stats.trajectory_length

    @property
    def goal_distance(self) -> float:
        return self.stats.goal_distance

    @property
    def invalid_connections(self) -> int:
        return self.stats.invalid_connections

    def trajectory(self) -> np.ndarray:
        """Time-stamped states at the control rate: (N, 6) as [t, x, y, theta, v, omega],
        a car's (N, 7) with its steering angle phi last.

        Row i is the state at t_i; the robot holds row i+1's (v, omega) from t_i to
        t_{i+1}. This is what a trajectory-tracking controller consumes."""
        t = np.concatenate([[0.0], np.cumsum(self.controls[:, 2])]) if len(self.controls) else np.zeros(1)
        return np.column_stack([t[: len(self.path)], self.path]) if len(self.path) else np.zeros((0, 6))


def native_world(map_data: MapData, time_limit: float | None = None) -> _core.World:
    """The native world of a map, built once per MapData object; TimeoutError when
    building it takes more than `time_limit` seconds."""
    key = id(map_data)
    world = _worlds.get(key)
    if world is None:
        try:
            world = _build_world(map_data, time_limit)
        except ValueError as exc:  # the core's checks (bounds, magnitudes, shapes)
            where = f" in {map_data.source}" if map_data.source else ""
            raise MapError(f"{map_data.as_written(str(exc))}{where}") from None
        _worlds[key] = world
        weakref.finalize(map_data, _worlds.pop, key, None)
    return world


def _build_world(map_data: MapData, time_limit: float | None = None) -> _core.World:
    """The native world (without the GIL; Ctrl-C interrupts it with KeyboardInterrupt)."""
    return _core.World(
        map_data.bounds,
        occupancy=None if map_data.occupancy is None else np.ascontiguousarray(map_data.occupancy, dtype=bool),
        resolution=map_data.resolution,
        origin=map_data.origin,
        rectangles=np.ascontiguousarray(map_data.rectangles, dtype=np.float64).reshape(-1, 4),
        circles=np.ascontiguousarray(map_data.circles, dtype=np.float64).reshape(-1, 3),
        polygons=[np.ascontiguousarray(p, dtype=np.float64) for p in map_data.polygons],
        time_limit=time_limit,
    )


def native_robot(robot: Robot) -> _core.Robot:
    return robot.native()


PRESETS: tuple[str, ...] = tuple(_core.PRESETS)


def planner_info() -> list[dict[str, Any]]:
    """Every planner the core registers: name, reference, summary, anytime, groups, and
    params as (name, doc, default, paper value, range)."""
    return [dict(p) for p in _core.planners()]


def default_parameters(planner: str = "mt-rrt", preset: str = "default") -> dict[str, float | int | str]:
    """Every parameter `planner` reads, with its value in `preset` ("default" or "paper")."""
    check_planner(planner)
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(PRESETS)}, got {shown(preset)}")
    return dict(_core.default_parameters(planner, preset))


def planner_section(params: Mapping[str, Any], planner: str) -> dict[str, Any]:
    """A problem file's `planner:` parameters for `planner`: the plain entries (for every
    planner) updated by the entry named after the planner, e.g.
    `{time_limit: 5, mt-rrt: {connect_radius: 20}}`."""
    out: dict[str, Any] = {}
    for key, value in params.items():
        if isinstance(value, Mapping):
            if key not in PLANNERS:
                raise ValueError(f"planner.{key} is a section, so it must name a planner ({', '.join(PLANNERS)})")
        else:
            out[key] = value
    section = params.get(planner)
    if isinstance(section, Mapping):
        out.update(section)
    return out


def check_problem(problem: object) -> Problem:
    """`problem` when it is a Problem; a ProblemError naming what it is instead."""
    if isinstance(problem, Problem):
        return problem
    hint = "from mtrrt.load_problem or mtrrt.Problem(...)"
    if isinstance(problem, (str, os.PathLike)):
        hint = f"load it first: mtrrt.load_problem({shown(problem)})"
    raise ProblemError(f"problem must be a mtrrt.Problem ({hint}), got {shown(problem)}")


def check_options(preset: object, **flags: object) -> None:
    """The preset is a name or None and each flag (keep_trees, record_invalid) a bool;
    the preset's value is the core's to check."""
    if preset is not None and not isinstance(preset, str):
        raise ValueError(f"preset must be one of {', '.join(PRESETS)} or None, got {shown(preset)}")
    for name, value in flags.items():
        if not isinstance(value, bool):
            raise ValueError(f"{name} must be True or False, got {shown(value)}")


def check_planner(planner: object) -> str:
    """`planner` when it names one of `PLANNERS`; else a ValueError naming it."""
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {', '.join(PLANNERS)}, got {shown(planner)}")
    return str(planner)


def check_seed(seed: int, field: str = "seed") -> int:
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise ValueError(f"{field} must be a whole number in [0, 2**64), got {shown(seed)}")
    return seed


def result_of(raw: _core.PlanOutcome, planner: str, seed: int, params: dict[str, Any], preset: str) -> Result:
    """The typed Result of one native outcome."""
    stats = _filled(Stats, {**raw.stats, "extras": raw.extras})
    trees = tuple(Tree(t.kind, t.nodes, t.parents, t.born) for t in raw.trees)
    return _filled(
        Result,
        {
            "solved": raw.solved,
            "status": raw.status,
            "planner": planner,
            "seed": seed,
            "path": raw.path,
            "controls": raw.controls,
            "trees": trees,
            "stats": stats,
            "params": params,
            "preset": preset,
            "approximate": raw.approximate,
            "invalid_log": raw.invalid_log,
            "cost_history": raw.cost_history,
        },
    )


def _filled(cls: type[_Frozen], values: dict[str, Any]) -> _Frozen:
    """A frozen dataclass with every field in `values`, built without its `__init__`, which
    sets each field through `object.__setattr__` (~0.16 us a field, the larger part of a
    query's cost beyond its solve in `plan_many`). The core's outcome is already checked."""
    obj = object.__new__(cls)
    obj.__dict__.update(values)
    return obj


def plan(
    problem: Problem,
    planner: str = "mt-rrt",
    seed: int = 0,
    *,
    preset: str | None = None,
    keep_trees: bool = True,
    record_invalid: bool = False,
    **params: float | int | str,
) -> Result:
    """Plans on `problem`. The planner starts from `preset` ("default", or "paper" for the
    literal reading of its reference; the problem's own preset when None), then the
    problem file's `planner:` section, then the keyword parameters; a parameter the
    planner does not read is a ParameterError naming both.

    `keep_trees=False` skips copying the trees out (large runs, benches);
    `record_invalid=True` logs every invalid connection (for animations).
    The time limit covers the whole call, building the map's world included: a world
    not built in time gives an unsolved result with status "time limit".
    Raises ValueError (naming the field and the value) for bad input and
    KeyboardInterrupt on Ctrl-C; the GIL is released while planning.
    """
    entered = time.perf_counter()
    problem = check_problem(problem)
    check_planner(planner)
    check_seed(seed)
    check_options(preset, keep_trees=keep_trees, record_invalid=record_invalid)
    if problem.start is None:
        raise ProblemError("start is not set: give it in the problem file or as --start X Y THETA")
    if problem.goal is None:
        raise ProblemError("goal is not set: give it in the problem file or as --goal X Y")
    preset = problem.preset if preset is None else preset
    merged = {**planner_section(problem.params, planner), **params}
    try:
        world = native_world(problem.map, time_limit=_time_limit(problem, planner, preset, merged))
    except TimeoutError:
        return _not_built(problem, planner, seed, merged, preset, time.perf_counter() - entered)
    raw = _core.plan(
        world,
        native_robot(problem.robot),
        list(problem.start),
        problem.goal.native(),
        planner,
        seed,
        merged,
        preset=preset,
        keep_trees=keep_trees,
        record_invalid=record_invalid,
        spent=time.perf_counter() - entered,
    )
    return result_of(raw, planner, seed, merged, preset)


def _time_limit(problem: Problem, planner: str, preset: str, params: dict[str, Any]) -> float | None:
    """The run's time limit when its world is yet to be built (None when it is built),
    the parameters checked first so that a bad one is an error, not a timed-out build."""
    if id(problem.map) in _worlds:
        return None
    _core.check_parameters(planner, params, preset)
    limit = params.get("time_limit", default_parameters(planner, preset)["time_limit"])
    return float(limit)


def start_state(problem: Problem) -> list[float]:
    """The problem's start as a full state, a path row (x, y, theta, v, omega; a car's
    steering angle phi and a trailer's heading after): a pose alone starts at rest, or
    creeping at the slowest speed allowed (as the core's `start_state`); a trailer not
    given starts straight behind the car."""
    assert problem.start is not None
    robot = problem.robot
    s = list(problem.start)
    if len(s) == 3:
        s += [min(max(0.0, robot.v_min), robot.v_max), 0.0]
    if robot.model != "bicycle" or robot.wheelbase is None:
        return s[:5]
    v, phi = s[3], s[4]
    car = [*s[:3], v, v * math.tan(phi) / robot.wheelbase, phi]
    return car if robot.trailer is None else [*car, s[5] if len(s) == 6 else s[2]]


def _not_built(
    problem: Problem, planner: str, seed: int, params: dict[str, Any], preset: str, elapsed: float
) -> Result:
    """The unsolved result of a run whose time ran out while its world was built: like any
    unsolved run's, its approximate path leads to the state closest to the goal, the start."""
    assert problem.start is not None and problem.goal is not None
    start, goal, state = problem.start, problem.goal, start_state(problem)
    gap = max(0.0, math.hypot(start[0] - goal.centre[0], start[1] - goal.centre[1]) - goal.radius)
    stats = Stats(elapsed, None, None, 0.0, None, None, gap, 0, 0, 0, 0, 0, 0)
    path = np.array([state], dtype=np.float64)
    return Result(
        False, "time limit", planner, seed, path, np.zeros((0, 3)), (), stats, params, preset, approximate=True
    )


def result_to_json(problem: Problem, result: Result) -> dict[str, Any]:
    """Everything needed to re-check a result without the library."""

    def clean(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    stats = {k: (clean(v) if isinstance(v, float) else v) for k, v in result.stats.as_dict().items()}
    if not result.solved:
        stats["time_s"] = None  # no solution, no time to one (the run's own is elapsed_s)
    goal = dataclasses.asdict(problem.goal) if problem.goal else None
    return {
        "mtrrt": provenance.describe(),
        "solved": result.solved,
        "status": result.status,
        "approximate": result.approximate,
        "planner": result.planner,
        "seed": result.seed,
        "map": problem.map.to_json_dict(),
        "robot": problem.robot.to_dict(),
        "start": list(problem.start) if problem.start else None,
        "goal": goal,
        "preset": result.preset,
        "params": result.params,
        "path": _rows(result.path),
        "controls": _rows(result.controls),
        "stats": stats,
        "cost_history": result.cost_history.tolist(),
    }


def _rows(a: np.ndarray) -> list[list[float | None]]:
    """An array's rows as JSON lists, a non-finite value as null (JSON has no inf)."""
    if np.isfinite(a).all():
        return a.tolist()  # type: ignore[no-any-return]
    return [[float(v) if math.isfinite(v) else None for v in row] for row in a.tolist()]
