"""A stand-in for ``mtrrt.problem.load_problem``, ``mtrrt.plan`` and the native World,
used by the bench tests until the Rust core exists (``Backend.from_module("bench_fake")``).

It follows docs/INTERFACES.md: problems come from a map PNG and ``STEM.problem.yaml``;
``plan`` returns a Result-like object whose outcome depends only on (problem, planner,
seed, params), like the real planner's.
"""

from __future__ import annotations

import math
import time
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mtrrt.planning import Stats


@dataclass(frozen=True)
class FakeTree:
    kind: str
    nodes: np.ndarray
    parents: np.ndarray


@dataclass(frozen=True)
class FakeResult:
    solved: bool
    status: str
    planner: str
    seed: int
    path: np.ndarray
    controls: np.ndarray
    trees: list[FakeTree]
    stats: Stats
    problem: Any = None


def load_problem(path: str | Path) -> Any:
    """The real loader (pure Python): the fake only stands in for the planner."""
    from mtrrt.problem import load_problem as real

    return real(path)


FAKE_PARAMS = {"time_limit", "max_iterations", "fake_sleep", "fake_fail", "fake_die"}


def check_parameters(planner: str, params: dict[str, Any] | None = None, preset: str = "default") -> None:
    """What ``mtrrt._core.check_parameters`` checks, for the fake's own parameters."""
    if preset not in ("default", "paper"):
        raise ValueError(f"preset must be default or paper, got {preset!r}")
    if planner not in ("rrt", "b2u-rrt", "mt-rrt"):
        raise ValueError(f"planner: unknown planner {planner!r}")
    unknown = set(params or {}) - FAKE_PARAMS
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)}")
    for key in ("time_limit", "max_iterations"):
        value = (params or {}).get(key)
        if value is not None and (isinstance(value, (str, bool)) or not value > 0):
            raise ValueError(f"{key} must be a number > 0, got {value!r}")


def plan(problem: Any, planner: str = "mt-rrt", seed: int = 0, preset: str = "default", **params: Any) -> FakeResult:
    check_parameters(planner, params, preset)
    if params.get("fake_fail") and seed % 7 == 0:
        raise RuntimeError("fake planner failure")
    if params.get("fake_die") and seed % 7 == 0:
        import os

        os._exit(13)  # the worker process dies, as on a crash in native code
    time.sleep(float(params.get("fake_sleep", 0.0)))
    # the map's file name, not its full path, so that outcomes do not hang on the temp dir
    map_key = zlib.crc32(Path(problem.source).name.encode()) % 1000
    rng = np.random.default_rng([seed, zlib.crc32(planner.encode()), map_key])
    scale = {"rrt": 1.0, "b2u-rrt": 0.7, "mt-rrt": 0.4}[planner]
    iterations = int(rng.integers(50, 2000) * scale) + 1
    budget = int(params.get("max_iterations", 10**9))
    solved = iterations <= budget and rng.random() < 0.9
    iterations = min(iterations, budget)
    sx, sy, _ = problem.start
    gx, gy = problem.goal.centre
    n = 6
    xs = np.linspace(sx, gx, n)
    ys = np.linspace(sy, gy, n)
    heading = math.atan2(gy - sy, gx - sx)
    seg = math.hypot(gx - sx, gy - sy) / (n - 1)
    path = np.c_[xs, ys, np.full(n, heading), np.full(n, seg / problem.robot.dt), np.zeros(n)]
    controls = np.c_[np.full(n - 1, seg / problem.robot.dt), np.zeros(n - 1), np.full(n - 1, problem.robot.dt)]
    trees = []
    for kind in ("rooted", "heuristic", "goal") if planner == "mt-rrt" else ("rooted", "goal"):
        m = 30
        nodes = np.c_[rng.uniform(0, problem.map.width, m), rng.uniform(0, problem.map.height, m), np.zeros((m, 3))]
        parents = np.r_[-1, [int(rng.integers(0, i)) for i in range(1, m)]].astype(np.int64)
        trees.append(FakeTree(kind, nodes, parents))
    length = float(seg * (n - 1) * (1.0 + rng.random() * scale))
    stats = Stats(
        elapsed_s=iterations * 2e-5,
        solution_time_s=iterations * 2e-5 if solved else None,
        trajectory_length=length if solved else None,
        approximate_length=None if solved else length,
        duration_s=(n - 1) * problem.robot.dt if solved else None,
        control_effort=0.0 if solved else None,
        goal_distance=0.0 if solved else 1.0,
        invalid_connections=int(rng.integers(0, 100) * scale),
        rooted_invalid=0,
        extend_calls=iterations,
        iterations=iterations,
        nodes=int(iterations * 0.6) + 1,
        collision_checks=iterations * 25,
        extras={"heuristic_trees_created": int(rng.integers(1, 10))} if planner == "mt-rrt" else {},
    )
    return FakeResult(
        bool(solved),
        "solved" if solved else "iteration limit",
        planner,
        seed,
        path if solved else np.zeros((0, 5)),
        controls if solved else np.zeros((0, 3)),
        trees,
        stats,
        problem,
    )


class FakeWorld:
    """Occupancy checks sampled along the arc (dense samples; good enough for tests)."""

    def __init__(self, map_data: Any) -> None:
        self.occ = map_data.occupancy
        self.h, self.w = self.occ.shape
        self.calls = 0

    def _free(self, x: float, y: float) -> bool:
        if not (0 <= x < self.w and 0 <= y < self.h):
            return False
        return not self.occ[self.h - 1 - int(y), int(x)]

    def state_valid(self, robot: Any, x: float, y: float, theta: float) -> bool:
        self.calls += 1
        return self._free(x, y)

    def motion_valid(
        self, robot: Any, x: float, y: float, theta: float, v: float, omega: float, duration: float
    ) -> bool:
        self.calls += 1
        for t in np.linspace(0.0, duration, 9):
            if abs(omega) < 1e-12:
                px, py = x + v * math.cos(theta) * t, y + v * math.sin(theta) * t
            else:
                px = x + v / omega * (math.sin(theta + omega * t) - math.sin(theta))
                py = y - v / omega * (math.cos(theta + omega * t) - math.cos(theta))
            if not self._free(px, py):
                return False
        return True


def native_world(map_data: Any) -> FakeWorld:
    return FakeWorld(map_data)


def native_robot(robot: Any) -> Any:
    return robot


def make_suite(
    tmp: Path,
    *,
    runs: int = 4,
    maps: tuple[str, ...] = ("open", "wall"),
    planners: tuple[str, ...] = ("rrt", "b2u-rrt", "mt-rrt"),
    params: dict[str, Any] | None = None,
    peers: dict[str, Any] | None = None,
    name: str = "tiny",
) -> Path:
    """Write tiny maps (60 x 40 px), their problem files and a suite; returns the suite file."""
    import matplotlib.image as mpimg

    (tmp / "maps").mkdir(parents=True, exist_ok=True)
    (tmp / "benches").mkdir(parents=True, exist_ok=True)
    for m in maps:
        img = np.ones((40, 60))
        if m == "wall":
            img[0:28, 28:32] = 0.0  # a wall from the top, a gap at the bottom
        mpimg.imsave(tmp / "maps" / f"{m}.png", img, cmap="gray", vmin=0, vmax=1)
        (tmp / "maps" / f"{m}.problem.yaml").write_text(
            yaml.safe_dump(
                {
                    "map": f"{m}.png",
                    "start": [5.0, 5.0, 0.0],
                    "goal": [52.0, 30.0],
                    "goal_radius": 4.0,
                    "robot": {
                        "footprint": {"type": "disk", "radius": 0.5},
                        "v_min": 0.0,
                        "v_max": 8.0,
                        "omega_max": 1.5,
                        "a_v": 8.0,
                        "a_omega": 3.0,
                        "dt": 0.5,
                    },
                }
            )
        )
    doc: dict[str, Any] = {
        "name": name,
        "seed": 3,
        "runs": runs,
        "maps": [f"maps/{m}.png" for m in maps],
        "planners": list(planners),
        "params": params or {"time_limit": 1.0, "max_iterations": 1500},
    }
    if peers is not None:
        doc["peers"] = peers
    path = tmp / "benches" / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path
