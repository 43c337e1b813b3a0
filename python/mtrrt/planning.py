"""The typed face of the native planner: Problem in, Result out."""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mtrrt import _core
from mtrrt.maps import MapData, MapError
from mtrrt.problem import Problem, ProblemError, Robot

PLANNERS: tuple[str, ...] = tuple(_core.PLANNERS)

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
class Result:
    """What one planning run returns.

    `path` (N, 5) and `controls` (N-1, 3) as [v, omega, duration]. When unsolved,
    `approximate` is True and the path leads to the state closest to the goal
    (`goal_distance` away). `stats` holds every counter (ints), times and lengths
    (floats, None when absent) and the planner's extra counts.
    """

    solved: bool
    status: str
    planner: str
    seed: int
    path: np.ndarray
    controls: np.ndarray
    trees: tuple[Tree, ...]
    stats: dict[str, Any]
    params: dict[str, Any] = field(default_factory=dict)
    approximate: bool = False
    invalid_log: np.ndarray = field(default_factory=lambda: np.zeros((0, 5)))
    cost_history: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))

    @property
    def time_s(self) -> float:
        """Time to the first solution; the whole run's time when unsolved."""
        t = self.stats["solution_time_s"]
        return float(self.stats["elapsed_s"] if t is None else t)  # type: ignore[arg-type]

    @property
    def trajectory_length(self) -> float | None:
        t = self.stats["trajectory_length"]
        return None if t is None else float(t)

    @property
    def goal_distance(self) -> float:
        return float(self.stats["goal_distance"])  # type: ignore[arg-type]

    @property
    def invalid_connections(self) -> int:
        return int(self.stats["invalid_connections"])  # type: ignore[arg-type]

    def trajectory(self) -> np.ndarray:
        """Time-stamped states at the control rate: (N, 6) as [t, x, y, theta, v, omega].

        Row i is the state at t_i; the robot holds row i+1's (v, omega) from t_i to
        t_{i+1}. This is what a trajectory-tracking controller consumes."""
        t = np.concatenate([[0.0], np.cumsum(self.controls[:, 2])]) if len(self.controls) else np.zeros(1)
        return np.column_stack([t[: len(self.path)], self.path]) if len(self.path) else np.zeros((0, 6))


_COUNTERS = (
    "invalid_connections",
    "rooted_invalid",
    "extend_calls",
    "iterations",
    "nodes",
    "collision_checks",
)
_MEASURES = ("elapsed_s", "solution_time_s", "trajectory_length", "approximate_length", "goal_distance")


def _stats(raw: _core.RunStats) -> dict[str, float | int | None]:
    stats: dict[str, float | int | None] = {k: getattr(raw, k) for k in _MEASURES}
    stats.update({k: int(getattr(raw, k)) for k in _COUNTERS})
    # time_s: the bench's "time" — to the first solution, or the whole run when unsolved.
    stats["time_s"] = raw.elapsed_s if raw.solution_time_s is None else raw.solution_time_s
    for k, v in raw.extras:
        stats[k] = int(v) if float(v).is_integer() and abs(v) < 2**53 else float(v)
    return stats


def native_world(map_data: MapData) -> _core.World:
    """The native world of a map, built once per MapData object."""
    key = id(map_data)
    world = _worlds.get(key)
    if world is None:
        try:
            world = _build_world(map_data)
        except ValueError as exc:  # the core's checks (bounds, magnitudes, shapes)
            raise MapError(f"{exc}{f' in {map_data.source}' if map_data.source else ''}") from None
        _worlds[key] = world
        weakref.finalize(map_data, _worlds.pop, key, None)
    return world


def _build_world(map_data: MapData) -> _core.World:
    """The native world (without the GIL; Ctrl-C interrupts it with KeyboardInterrupt)."""
    return _core.World(
        map_data.bounds,
        occupancy=None if map_data.occupancy is None else np.ascontiguousarray(map_data.occupancy, dtype=bool),
        resolution=map_data.resolution,
        origin=map_data.origin,
        rectangles=np.ascontiguousarray(map_data.rectangles, dtype=np.float64).reshape(-1, 4),
        circles=np.ascontiguousarray(map_data.circles, dtype=np.float64).reshape(-1, 3),
        polygons=[np.ascontiguousarray(p, dtype=np.float64) for p in map_data.polygons],
    )


def native_robot(robot: Robot) -> _core.Robot:
    return _core.Robot(
        robot.footprint.to_dict(), robot.v_min, robot.v_max, robot.omega_max, robot.a_v, robot.a_omega, robot.dt
    )


def planner_info() -> list[dict[str, Any]]:
    """Every planner the core registers: name, reference, summary, anytime, params
    as (name, doc, default, range)."""
    return [dict(p) for p in _core.planners()]


def default_parameters(planner: str = "mt-rrt") -> dict[str, float | int | str]:
    """Every parameter `planner` reads, with its default."""
    return dict(_core.default_parameters(planner))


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


def plan(
    problem: Problem,
    planner: str = "mt-rrt",
    seed: int = 0,
    *,
    keep_trees: bool = True,
    record_invalid: bool = False,
    **params: float | int | str,
) -> Result:
    """Plans on `problem`. Keyword parameters override the problem file's `planner:` section;
    a parameter the planner does not read is an error naming both.

    `keep_trees=False` skips copying the trees out (large runs, benches);
    `record_invalid=True` logs every invalid connection (for animations).
    Raises ValueError (naming the field and the value) for bad input and
    KeyboardInterrupt on Ctrl-C; the GIL is released while planning.
    """
    if planner not in PLANNERS:
        raise ValueError(f"planner must be one of {', '.join(PLANNERS)}, got {planner!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise ValueError(f"seed must be a whole number in [0, 2**64), got {seed!r}")
    if problem.start is None:
        raise ProblemError("start is not set: give it in the problem file or as --start X Y THETA")
    if problem.goal is None:
        raise ProblemError("goal is not set: give it in the problem file or as --goal X Y")
    merged = {**planner_section(problem.params, planner), **params}
    raw = _core.plan(
        native_world(problem.map),
        native_robot(problem.robot),
        list(problem.start),
        (problem.goal[0], problem.goal[1]),
        problem.goal_radius,
        planner,
        seed,
        merged,
        goal_heading=problem.goal_heading,
        goal_heading_tolerance=problem.goal_heading_tolerance,
        goal_speed_tolerance=problem.goal_speed_tolerance,
        goal_turn_rate_tolerance=problem.goal_turn_rate_tolerance,
        keep_trees=keep_trees,
        record_invalid=record_invalid,
    )
    trees = tuple(Tree(t.kind, t.nodes, t.parents, t.born) for t in raw.trees)
    stats = raw.stats
    return Result(
        solved=raw.solved,
        status=raw.status,
        planner=planner,
        seed=seed,
        path=raw.path,
        controls=raw.controls,
        trees=trees,
        stats=_stats(stats),
        params=merged,
        approximate=raw.approximate,
        invalid_log=raw.invalid_log,
        cost_history=np.asarray(stats.cost_history, dtype=np.float64).reshape(-1, 2),
    )


def result_to_json(problem: Problem, result: Result) -> dict[str, Any]:
    """Everything needed to re-check a result without the library."""

    def clean(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    stats = {k: (clean(v) if isinstance(v, float) else v) for k, v in result.stats.items()}
    if not result.solved:
        stats["time_s"] = None  # no solution, no time to one (the run's own is elapsed_s)
    return {
        "solved": result.solved,
        "status": result.status,
        "approximate": result.approximate,
        "planner": result.planner,
        "seed": result.seed,
        "map": problem.map.to_json_dict(),
        "robot": problem.robot.to_dict(),
        "start": list(problem.start) if problem.start else None,
        "goal": list(problem.goal) if problem.goal else None,
        "goal_radius": problem.goal_radius,
        "goal_heading": problem.goal_heading,
        "goal_heading_tolerance": problem.goal_heading_tolerance,
        "goal_speed_tolerance": problem.goal_speed_tolerance,
        "goal_turn_rate_tolerance": problem.goal_turn_rate_tolerance,
        "params": result.params,
        "path": [[clean(v) for v in row] for row in result.path.tolist()],
        "controls": [[clean(v) for v in row] for row in result.controls.tolist()],
        "stats": stats,
        "cost_history": result.cost_history.tolist(),
    }
