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
) -> dict[str, Any]: ...
def planner_parameters() -> list[tuple[str, str, str]]: ...
def default_parameters() -> dict[str, float | int | str]: ...
def check_parameters(planner: str, params: dict[str, Any] | None = None) -> None: ...
def convex_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def simple_polygon(vertices: list[list[float]], field: str) -> list[list[float]]: ...
def _debug_panic(message: str) -> None: ...
