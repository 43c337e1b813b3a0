"""Lower bounds on what any solution of a problem costs, to measure planners against.

- Length: the reference point keeps at least `r` from every obstacle, `r` the radius of
  the largest disk about it inside the footprint. The shortest route through that free
  space, found on a grid, bounds every path's length from below: each cell that may hold
  a point of clearance `r` is open, and the octile length of a route through open cells
  over-estimates the Euclidean length of the curve it follows by at most 8.24 % and a few
  cells (`ROUTE_SLACK_CELLS`).
- Duration: that length driven at full speed, accelerating from the start's speed and
  braking to the goal's speed tolerance at `a_v`, less one step (a step holds its new
  speed for the whole step, which gains up to half a step on each ramp).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from mtrrt.planning import native_world, start_state
from mtrrt.problem import Footprint, Problem, ProblemError

# The octile metric over-estimates the Euclidean one by at most this factor.
OCTILE_EXCESS = math.sqrt(4 - 2 * math.sqrt(2))
# What the route's ends and its cells' corners may add, in cells (two diagonals each end).
ROUTE_SLACK_CELLS = 4 * math.sqrt(2)
# Cells along the longer side of the grid, at most (a raster's own cells when fewer).
MAX_SIDE_CELLS = 1024


@dataclass(frozen=True)
class Bounds:
    """Lower bounds of a problem's path length (map units) and duration (seconds)."""

    length: float
    duration: float


def reference_radius(footprint: Footprint) -> float:
    """The radius of the largest disk about the reference point inside the footprint."""
    if footprint.kind == "disk":
        return float(footprint.radius or 0.0)
    if footprint.kind == "rectangle":
        return 0.5 * min(float(footprint.length or 0.0), float(footprint.width or 0.0))
    pts = np.asarray(footprint.vertices, dtype=np.float64)
    edges = np.roll(pts, -1, axis=0) - pts
    # Signed distance of the origin to each edge's line, inside positive (counter-clockwise).
    cross = edges[:, 0] * (-pts[:, 1]) - edges[:, 1] * (-pts[:, 0])
    return max(0.0, float(np.min(cross / np.hypot(edges[:, 0], edges[:, 1]))))


def _grid(problem: Problem) -> tuple[np.ndarray, np.ndarray, float]:
    """Cell centres (rows, cols, 2) over the map and the cell size."""
    m = problem.map
    x0, y0, x1, y1 = m.bounds
    # Any spacing gives a bound (open cells are tested at their centres, with half a
    # diagonal's slack); the cap keeps the graph near 10^6 cells whatever the raster.
    h = max(x1 - x0, y1 - y0) / MAX_SIDE_CELLS
    if m.occupancy is not None:
        h = max(h, float(m.resolution))
    xs = x0 + h * (np.arange(max(1, round((x1 - x0) / h))) + 0.5)
    ys = y0 + h * (np.arange(max(1, round((y1 - y0) / h))) + 0.5)
    gx, gy = np.meshgrid(xs, ys)
    return gx, gy, h


def _route_length(open_cells: np.ndarray, start: int, targets: np.ndarray, h: float) -> float:
    """The octile length of the shortest 8-connected route through open cells from the cell
    `start` to any of `targets` (flat indices); inf when none."""
    rows, cols = open_cells.shape
    ids = np.arange(rows * cols).reshape(rows, cols)
    src, dst, weight = [], [], []
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        lo, hi = max(0, -dc), cols - max(0, dc)  # columns c with c + dc in range
        a, b = open_cells[: rows - dr, lo:hi], open_cells[dr:, lo + dc : hi + dc]
        both = a & b
        src.append(ids[: rows - dr, lo:hi][both])
        dst.append(ids[dr:, lo + dc : hi + dc][both])
        weight.append(np.full(int(both.sum()), h * math.hypot(dr, dc)))
    n = rows * cols
    graph = coo_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))), shape=(n, n))
    dist = dijkstra(graph.tocsr(), directed=False, indices=start)
    return float(np.min(dist[targets])) if len(targets) else math.inf


def length_bound(problem: Problem) -> float:
    """A lower bound of the length of any path from the start into the goal disk."""
    if problem.start is None or problem.goal is None:
        raise ProblemError("bounds need a start and a goal")
    gx, gy, h = _grid(problem)
    r = reference_radius(problem.robot.footprint)
    world = native_world(problem.map)
    d = world.distances(np.column_stack([gx.ravel(), gy.ravel()])).reshape(gx.shape)
    # Some point of the cell may keep clearance r (distances are 1-Lipschitz).
    open_cells = d + h * math.sqrt(0.5) >= r
    (sx, sy, *_), goal = problem.start, problem.goal
    straight = max(0.0, math.hypot(sx - goal.x, sy - goal.y) - goal.radius)
    start = int(np.argmin((gx - sx) ** 2 + (gy - sy) ** 2))
    near_goal = np.hypot(gx - goal.x, gy - goal.y) <= goal.radius + h * math.sqrt(0.5)
    targets = np.flatnonzero(near_goal.ravel() & open_cells.ravel())
    open_cells.ravel()[start] = True
    route = _route_length(open_cells, start, targets, h)
    if not math.isfinite(route):
        return straight
    return max(straight, (route - ROUTE_SLACK_CELLS * h) / OCTILE_EXCESS)


def drive_time(length: float, v0: float, top: float, accel: float, end: float | None) -> float:
    """The least time to cover `length` from speed `v0` at speeds up to `top`, changing
    speed by at most `accel` a second, arriving at `end` or slower (any speed when None)."""
    if length <= 0:
        return 0.0
    v0 = min(abs(v0), top)
    if end is not None:
        end = min(end, math.sqrt(v0 * v0 + 2 * accel * length))  # no braking when it cannot go faster
    if end is None or end >= top:
        # Accelerate to top (or as far as the length allows), then cruise.
        ramp = (top * top - v0 * v0) / (2 * accel)
        if ramp >= length:
            return (math.sqrt(v0 * v0 + 2 * accel * length) - v0) / accel
        return (top - v0) / accel + (length - ramp) / top
    end = max(0.0, end)
    # The peak speed of an accelerate-then-brake profile over the length.
    peak = math.sqrt(max(0.0, (2 * accel * length + v0 * v0 + end * end) / 2))
    if peak <= top:
        return (max(0.0, peak - v0) + (peak - end)) / accel
    up, down = (top * top - v0 * v0) / (2 * accel), (top * top - end * end) / (2 * accel)
    return (top - v0) / accel + (top - end) / accel + (length - up - down) / top


def bounds(problem: Problem) -> Bounds:
    """The length and duration bounds of `problem`."""
    length = length_bound(problem)
    robot = problem.robot
    assert problem.start is not None and problem.goal is not None
    v0 = start_state(problem)[3]
    top = max(robot.v_max, -robot.v_min)
    # A step holds its new speed for all of dt, so a step-wise ramp gains up to dt/2 on the
    # continuous one, accelerating and braking.
    drive = drive_time(length, v0, top, robot.a_v, problem.goal.speed_tolerance) - robot.dt
    return Bounds(length, max(0.0, drive))
