"""Type stub of the native module built from crates/mtrrt-py (checked against the binary by
`python -m mypy.stubtest mtrrt._core`, tests/test_lint.py)."""

from collections.abc import Sequence
from typing import Any, Self, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "World",
    "Robot",
    "Goal",
    "TreeData",
    "PlanOutcome",
    "plan",
    "plan_many",
    "propagate",
    "propagate_pose",
    "smooth",
    "path_measures",
    "planners",
    "default_parameters",
    "check_parameters",
    "convex_polygon",
    "simple_polygon",
    "_debug_panic",
    "InternalError",
    "PLANNERS",
    "PRESETS",
    "STATS_FIELDS",
    "BUILD_COMMIT",
    "__version__",
]

__version__: str  # the workspace version in Cargo.toml
BUILD_COMMIT: str  # the commit built from ("-dirty" suffixed), or "unknown"
PLANNERS: list[str]
PRESETS: list[str]
STATS_FIELDS: list[str]

class InternalError(RuntimeError): ...

@final
class World:
    def __new__(
        cls,
        bounds: tuple[float, float, float, float],
        occupancy: npt.NDArray[np.bool_] | None = None,
        resolution: float = 1.0,
        origin: tuple[float, float] = ...,
        rectangles: npt.NDArray[np.float64] | None = None,
        circles: npt.NDArray[np.float64] | None = None,
        polygons: list[npt.NDArray[np.float64]] | None = None,
        time_limit: float | None = None,
    ) -> Self: ...
    @property
    def bounds(self) -> tuple[float, float, float, float]: ...
    @property
    def obstacle_count(self) -> int: ...
    def state_valid(self, robot: Robot, x: float, y: float, theta: float) -> bool: ...
    def motion_valid(
        self, robot: Robot, x: float, y: float, theta: float, v: float, omega: float, duration: float
    ) -> bool: ...
    def clearance(self, robot: Robot, x: float, y: float, theta: float) -> float: ...
    def distances(self, points: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

@final
class Robot:
    def __new__(
        cls,
        footprint: dict[str, Any],
        v_min: float,
        v_max: float,
        omega_max: float,
        a_v: float,
        a_omega: float,
        dt: float,
        model: str = "unicycle",
        steering: tuple[float | None, float | None, float | None] | None = None,
        trailer: tuple[float, float, dict[str, Any]] | None = None,
    ) -> Self: ...
    @property
    def bounding_radius(self) -> float: ...

@final
class Goal:
    def __new__(
        cls,
        x: float,
        y: float,
        radius: float,
        heading: float | None = None,
        heading_tolerance: float | None = None,
        speed_tolerance: float | None = None,
        turn_rate_tolerance: float | None = None,
        trailer_heading: tuple[float, float | None] | None = None,
    ) -> Self: ...
    def contains(self, x: float, y: float, theta: float, v: float, omega: float, trailer: float = 0.0) -> bool: ...

@final
class TreeData:
    @property
    def kind(self) -> str: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def parents(self) -> npt.NDArray[np.int64]: ...
    @property
    def born(self) -> npt.NDArray[np.uint64]: ...

@final
class PlanOutcome:
    @property
    def status(self) -> str: ...
    @property
    def solved(self) -> bool: ...
    @property
    def approximate(self) -> bool: ...
    @property
    def path(self) -> npt.NDArray[np.float64]: ...
    @property
    def controls(self) -> npt.NDArray[np.float64]: ...
    @property
    def trees(self) -> list[TreeData]: ...
    @property
    def invalid_log(self) -> npt.NDArray[np.float64]: ...
    @property
    def stats(self) -> dict[str, Any]: ...
    @property
    def extras(self) -> dict[str, int | float]: ...
    @property
    def cost_history(self) -> npt.NDArray[np.float64]: ...

def plan(
    world: World,
    robot: Robot,
    start: Sequence[float],
    goal: Goal | Sequence[float],
    planner: str,
    seed: int,
    params: dict[str, float | int | str] | None = None,
    preset: str = "default",
    keep_trees: bool = True,
    record_invalid: bool = False,
    goal_radius: float = 1.0,
    spent: float = 0.0,
) -> PlanOutcome: ...
def plan_many(
    world: World,
    robot: Robot,
    starts: Sequence[Sequence[float]],
    goals: Sequence[Goal | Sequence[float]],
    planner: str,
    seeds: list[int],
    params: dict[str, float | int | str] | None = None,
    preset: str = "default",
    workers: int = 1,
    keep_trees: bool = False,
    goal_radius: float = 1.0,
) -> list[PlanOutcome]: ...
def propagate(states: npt.NDArray[np.float64], controls: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def propagate_pose(
    x: float, y: float, theta: float, v: float, omega: float, t: float
) -> tuple[float, float, float]: ...
def planners() -> list[dict[str, Any]]: ...
def default_parameters(planner: str, preset: str = "default") -> dict[str, float | int | str]: ...
def check_parameters(
    planner: str, params: dict[str, float | int | str] | None = None, preset: str = "default"
) -> None: ...
def smooth(
    world: World,
    robot: Robot,
    start: Sequence[float],
    path: npt.NDArray[np.float64],
    goal: Goal,
    attempts: int = 60,
    time_limit: float = 1.0,
    seed: int = 0,
    objective: str = "duration",
    effort_weight: float = 0.0,
) -> npt.NDArray[np.float64]: ...
def path_measures(path: npt.NDArray[np.float64], dt: float) -> tuple[float, float, float]: ...
def convex_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def simple_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def _debug_panic(message: str) -> None: ...
