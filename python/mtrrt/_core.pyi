"""Type stub of the native module built from crates/mtrrt-py."""

from typing import Any

import numpy as np
import numpy.typing as npt

PLANNERS: list[str]

class InternalError(RuntimeError): ...

class World:
    def __init__(
        self,
        bounds: tuple[float, float, float, float],
        occupancy: npt.NDArray[np.bool_] | None = None,
        resolution: float = 1.0,
        origin: tuple[float, float] = (0.0, 0.0),
        rectangles: npt.NDArray[np.float64] | None = None,
        circles: npt.NDArray[np.float64] | None = None,
        polygons: list[npt.NDArray[np.float64]] | None = None,
    ) -> None: ...
    @property
    def bounds(self) -> tuple[float, float, float, float]: ...
    @property
    def obstacle_count(self) -> int: ...
    def state_valid(self, robot: Robot, x: float, y: float, theta: float) -> bool: ...
    def motion_valid(
        self, robot: Robot, x: float, y: float, theta: float, v: float, omega: float, duration: float
    ) -> bool: ...
    def clearance(self, robot: Robot, x: float, y: float, theta: float) -> float: ...

class Robot:
    def __init__(
        self,
        footprint: dict[str, Any],
        v_min: float,
        v_max: float,
        omega_max: float,
        a_v: float,
        a_omega: float,
        dt: float,
    ) -> None: ...
    @property
    def bounding_radius(self) -> float: ...

class TreeData:
    kind: str
    nodes: npt.NDArray[np.float64]
    parents: npt.NDArray[np.int64]
    born: npt.NDArray[np.uint64]

class RunStats:
    elapsed_s: float
    solution_time_s: float | None
    trajectory_length: float | None
    approximate_length: float | None
    goal_distance: float
    invalid_connections: int
    rooted_invalid: int
    extend_calls: int
    iterations: int
    nodes: int
    collision_checks: int
    cost_history: list[tuple[float, float]]
    extras: list[tuple[str, float]]

class PlanOutcome:
    status: str
    solved: bool
    approximate: bool
    path: npt.NDArray[np.float64]
    controls: npt.NDArray[np.float64]
    trees: list[TreeData]
    invalid_log: npt.NDArray[np.float64]
    stats: RunStats

def plan(
    world: World,
    robot: Robot,
    start: list[float],
    goal: tuple[float, float],
    goal_radius: float,
    planner: str,
    seed: int,
    params: dict[str, float | int | str] | None = None,
    goal_heading: float | None = None,
    goal_heading_tolerance: float | None = None,
    goal_speed_tolerance: float | None = None,
    goal_turn_rate_tolerance: float | None = None,
    keep_trees: bool = True,
    record_invalid: bool = False,
) -> PlanOutcome: ...
def propagate(states: npt.NDArray[np.float64], controls: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def propagate_pose(
    x: float, y: float, theta: float, v: float, omega: float, t: float
) -> tuple[float, float, float]: ...
def planners() -> list[dict[str, Any]]: ...
def default_parameters(planner: str) -> dict[str, float | int | str]: ...
def check_parameters(planner: str, params: dict[str, float | int | str] | None = None) -> None: ...
def smooth(
    world: World,
    robot: Robot,
    path: npt.NDArray[np.float64],
    goal: tuple[float, float],
    goal_radius: float,
    goal_heading: float | None = None,
    goal_heading_tolerance: float | None = None,
    goal_speed_tolerance: float | None = None,
    goal_turn_rate_tolerance: float | None = None,
    attempts: int = 60,
    time_limit: float = 1.0,
    seed: int = 0,
) -> npt.NDArray[np.float64]: ...
def convex_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def simple_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def _debug_panic(message: str) -> None: ...
