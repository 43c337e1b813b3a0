"""The typed face of the native planner: Problem in, Result out."""

from __future__ import annotations

import math
import weakref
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
    """One search tree: `nodes` (M, 5) as [x, y, theta, v, omega], `parents` (M,) with -1 for a root."""

    kind: str  # "rooted" | "heuristic" | "goal"
    nodes: np.ndarray
    parents: np.ndarray


@dataclass(frozen=True)
class Result:
    """What one planning run returns. `path` (N, 5); `controls` (N-1, 3) as [v, omega, duration]."""

    solved: bool
    status: str
    planner: str
    seed: int
    path: np.ndarray
    controls: np.ndarray
    trees: tuple[Tree, ...]
    stats: dict[str, float]
    params: dict[str, Any] = field(default_factory=dict)

    @property
    def time_s(self) -> float:
        return float(self.stats["time_s"])

    @property
    def trajectory_length(self) -> float:
        return float(self.stats["trajectory_length"])

    @property
    def invalid_connections(self) -> int:
        return int(self.stats["invalid_connections"])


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


def default_parameters() -> dict[str, float | int | str]:
    """Every planner parameter with its default."""
    return dict(_core.default_parameters())


def plan(problem: Problem, planner: str = "mt-rrt", seed: int = 0, **params: float | int | str) -> Result:
    """Plans on `problem`. Keyword parameters override the problem file's `planner:` section.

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
    merged = {**problem.params, **params}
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
    )
    trees = tuple(Tree(t["kind"], t["nodes"], t["parents"]) for t in raw["trees"])
    return Result(
        solved=bool(raw["solved"]),
        status=str(raw["status"]),
        planner=planner,
        seed=seed,
        path=raw["path"],
        controls=raw["controls"],
        trees=trees,
        stats={k: float(v) for k, v in raw["stats"].items()},
        params=merged,
    )


def result_to_json(problem: Problem, result: Result) -> dict[str, Any]:
    """Everything needed to re-check a result without the library."""

    def clean(x: float) -> float | None:
        return float(x) if math.isfinite(x) else None

    stats: dict[str, Any] = dict(result.stats)
    for key in ("invalid_connections", "iterations", "nodes", "collision_checks"):
        stats[key] = int(stats[key])
    if not result.solved:
        # No solution: no time to it and no length (the run's own time is elapsed_s).
        stats["elapsed_s"] = stats.get("time_s")
        stats["time_s"] = None
        stats["trajectory_length"] = None
    return {
        "solved": result.solved,
        "status": result.status,
        "planner": result.planner,
        "seed": result.seed,
        "map": problem.map.to_json_dict(),
        "robot": problem.robot.to_dict(),
        "start": list(problem.start) if problem.start else None,
        "goal": list(problem.goal) if problem.goal else None,
        "goal_radius": problem.goal_radius,
        "goal_heading": problem.goal_heading,
        "goal_heading_tolerance": problem.goal_heading_tolerance,
        "params": result.params,
        "path": [[clean(v) for v in row] for row in result.path.tolist()],
        "controls": [[clean(v) for v in row] for row in result.controls.tolist()],
        "stats": stats,
    }
