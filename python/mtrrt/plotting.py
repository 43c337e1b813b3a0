"""Plots in the style of the paper's Fig. 2: map, trees, path in red, start and goal."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np

from mtrrt import _core
from mtrrt.maps import MapData

# The paper's Fig. 2 colours: MT-RRT's rooted tree orange and its heuristic trees blue;
# RRT's and B2U-RRT's trees blue; the path red, the start red, the goal green.
ORANGE = "#f28e2b"
BLUE = "#1f77b4"
PATH_COLOUR = "#d62728"
START_COLOUR = "#d62728"
GOAL_COLOUR = "#2ca02c"


def _pyplot() -> Any:
    import matplotlib

    if os.environ.get("MPLBACKEND") is None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


# A figure's longest side in inches, and its shortest: however tall or wide the map, a
# figure stays under ~1000 x 1500 pixels at the 150 dpi it is saved at.
LONGEST_INCHES = 9.0
SHORTEST_INCHES = 2.0
# A raster is drawn at most this many cells a side (obstacles kept by max-pooling): more
# than the figure has pixels, and a 16384-cell square would otherwise cost gigabytes.
MAX_DRAWN_CELLS = 2048


def figure_size(bounds: tuple[float, float, float, float] | list[float]) -> tuple[float, float]:
    """(width, height) in inches of a figure of a map with these bounds: 6 wide with the
    map's aspect, clamped to [SHORTEST_INCHES, LONGEST_INCHES] a side, plus a title line."""
    xmin, ymin, xmax, ymax = bounds
    aspect = (ymax - ymin) / (xmax - xmin)
    width, height = 6.0, 6.0 * aspect
    if height > LONGEST_INCHES:
        width, height = max(LONGEST_INCHES / aspect, SHORTEST_INCHES), LONGEST_INCHES
    return width, max(height, SHORTEST_INCHES) + 0.4


def drawn_occupancy(occupancy: np.ndarray, max_cells: int = MAX_DRAWN_CELLS) -> tuple[np.ndarray, int]:
    """The raster as drawn, and the cells a side of one drawn block: blocks max-pooled (a
    block with any obstacle is an obstacle) so that neither side exceeds `max_cells`. The
    last rows and columns are padded with free cells to whole blocks."""
    rows, cols = occupancy.shape
    step = max(1, -(-max(rows, cols) // max_cells))
    if step == 1:
        return occupancy, 1
    grid = np.pad(np.asarray(occupancy, dtype=bool), ((0, -rows % step), (0, -cols % step)))
    blocks = grid.reshape(grid.shape[0] // step, step, grid.shape[1] // step, step)
    return np.asarray(blocks.any(axis=(1, 3))), step


def draw_map(ax: Any, map_data: MapData) -> None:
    """Obstacles black on white, in world coordinates (y up)."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    xmin, ymin, xmax, ymax = map_data.bounds
    if map_data.occupancy is not None:
        rows = map_data.occupancy.shape[0]
        ox, oy = map_data.origin
        res = map_data.resolution
        drawn, step = drawn_occupancy(map_data.occupancy)
        # Row 0 is the top: padded rows and columns extend the image down and right.
        width, height = drawn.shape[1] * step * res, drawn.shape[0] * step * res
        ax.imshow(
            drawn,
            cmap="gray_r",
            vmin=0,
            vmax=1,
            origin="upper",
            extent=(ox, ox + width, oy + rows * res - height, oy + rows * res),
            interpolation="nearest",
        )
    for x0, y0, x1, y1 in map_data.rectangles:
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color="black"))
    for cx, cy, r in map_data.circles:
        ax.add_patch(Circle((cx, cy), r, color="black"))
    for poly in map_data.polygons:
        ax.add_patch(Polygon(poly, closed=True, color="black"))
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


def arc_points(path: np.ndarray, controls: np.ndarray, steps: int = 8) -> np.ndarray:
    """Points along each constant-(v, omega) arc of a path, for drawing. The (v, omega) of
    each arc is its end state's (a car's controls hold its steering angle instead)."""
    if len(path) == 0:
        return np.zeros((0, 2))
    if len(controls) == 0:
        return np.asarray(path[:1, :2], dtype=np.float64)
    controls = np.column_stack([path[1:, 3], path[1:, 4], np.asarray(controls)[:, 2]])
    # The core's exact arc (mtrrt._core.propagate) at `steps` fractions of each segment.
    frac = np.arange(1, steps + 1) / steps
    starts = np.repeat(np.asarray(path[:-1, :3], dtype=np.float64), steps, axis=0)
    c = np.repeat(np.asarray(controls, dtype=np.float64), steps, axis=0)
    c[:, 2] *= np.tile(frac, len(controls))
    ends = _core.propagate(np.ascontiguousarray(starts), np.ascontiguousarray(c))
    return np.vstack([path[:1, :2], ends[:, :2]])


def tree_colour(kind: str, planner: str) -> str:
    return ORANGE if kind == "rooted" and planner == "mt-rrt" else BLUE


def draw_trees(ax: Any, trees: Iterable[Any], planner: str, linewidth: float = 0.4) -> None:
    """Tree edges as straight chords, coloured as in the paper's Fig. 2."""
    from matplotlib.collections import LineCollection

    for tree in trees:
        nodes = np.asarray(tree.nodes)
        parents = np.asarray(tree.parents)
        colour = tree_colour(tree.kind, planner)
        child = np.flatnonzero(parents >= 0)
        if len(child) == 0:
            ax.plot(nodes[:, 0], nodes[:, 1], ".", ms=1.5, color=colour)
            continue
        segments = np.stack([nodes[parents[child], :2], nodes[child, :2]], axis=1)
        lines: Any = segments  # an (n, 2, 2) array is a valid sequence of lines
        ax.add_collection(LineCollection(lines, colors=colour, linewidths=linewidth, alpha=0.85))


def draw_path(ax: Any, path: np.ndarray, controls: np.ndarray) -> None:
    """The path along its exact arcs, in red."""
    if len(path) > 1:
        pts = arc_points(np.asarray(path), np.asarray(controls))
        ax.plot(pts[:, 0], pts[:, 1], color=PATH_COLOUR, linewidth=1.6, zorder=4)


def draw_footprints(ax: Any, robot: Any, path: np.ndarray, count: int = 30) -> None:
    """The robot's outline at about `count` poses along the path (a car's body about its
    rear axle, say, and the trailer it tows), in light red."""
    from matplotlib.patches import Circle, Polygon

    fp = robot.footprint
    outline = footprint_outline(robot)
    if len(path) < 2:
        return
    for x, y, theta in np.asarray(path)[:: max(1, len(path) // count), :3]:
        if outline is None:
            ax.add_patch(Circle((x, y), fp.radius, fill=False, color=PATH_COLOUR, alpha=0.35, lw=0.6, zorder=3))
            continue
        placed = placed_outline(outline, x, y, theta)
        ax.add_patch(Polygon(placed, closed=True, fill=False, color=PATH_COLOUR, alpha=0.35, lw=0.6, zorder=3))
    for placed in trailer_outlines(robot, np.asarray(path)[:: max(1, len(path) // count)]):
        ax.add_patch(Polygon(placed, closed=True, fill=False, color=PATH_COLOUR, alpha=0.25, lw=0.6, zorder=3))


def trailer_outlines(robot: Any, states: np.ndarray) -> list[np.ndarray]:
    """The towed trailer's outline at each state (x, y, theta, v, omega, phi, beta); none
    without a trailer. Its axle trails the car's rear axle by the hitch along beta."""
    trailer = getattr(robot, "trailer", None)
    if trailer is None or len(states) == 0:
        return []
    outline = footprint_outline(trailer)
    if outline is None:
        a = np.linspace(0, 2 * np.pi, 24)
        outline = trailer.footprint.radius * np.column_stack([np.cos(a), np.sin(a)])
    out = []
    for s in states:
        beta, d = s[6], trailer.hitch
        out.append(placed_outline(outline, s[0] - d * np.cos(beta), s[1] - d * np.sin(beta), beta))
    return out


def footprint_outline(robot: Any) -> np.ndarray | None:
    """The footprint's outline in the body frame, (K, 2); None for a disk."""
    fp = robot.footprint
    if fp.kind == "disk":
        return None
    if fp.kind == "rectangle":
        hl, hw = fp.length / 2, fp.width / 2
        return np.array([(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)])
    return np.asarray(fp.vertices, dtype=np.float64)


def placed_outline(outline: np.ndarray, x: float, y: float, theta: float) -> np.ndarray:
    """`outline` (body frame) at pose (x, y, theta)."""
    c, s = np.cos(theta), np.sin(theta)
    return np.asarray(outline @ np.array([[c, s], [-s, c]]) + (x, y))


def draw_query(ax: Any, problem: Any) -> None:
    """Start (red dot) and goal region (green)."""
    from matplotlib.patches import Circle

    if problem.goal is not None:
        g = problem.goal
        ax.add_patch(Circle(g.centre, g.radius, color=GOAL_COLOUR, alpha=0.5, zorder=5))
        ax.plot(g.x, g.y, "o", color=GOAL_COLOUR, ms=5, zorder=6)
    if problem.start is not None:
        ax.plot(problem.start[0], problem.start[1], "o", color=START_COLOUR, ms=5, zorder=6)


def draw_result(ax: Any, problem: Any, result: Any, title: str | None = None) -> None:
    """Map, trees, path, start and goal on one axes."""
    draw_map(ax, problem.map)
    draw_trees(ax, result.trees, result.planner)
    if result.solved:
        draw_path(ax, result.path, result.controls)
        draw_footprints(ax, problem.robot, result.path)
    draw_query(ax, problem)
    if title:
        ax.set_title(title, fontsize=9)


def check_file(file: str | os.PathLike[str]) -> Path:
    """The figure file as a Path; a ValueError unless matplotlib writes its format (a name
    without a suffix gets savefig's default, .png)."""
    path = Path(file)
    suffix = path.suffix.lower().lstrip(".")
    if suffix:
        from matplotlib.backend_bases import FigureCanvasBase

        formats = FigureCanvasBase.get_supported_filetypes()
        if suffix not in formats:
            shown = ", ".join(f".{f}" for f in sorted(formats))
            raise ValueError(f"--plot must end in one of {shown}, got {str(file)!r}")
    return path


def plot_result(problem: Any, result: Any, file: str | os.PathLike[str] | None = None, title: str | None = None) -> Any:
    """A Fig. 2-style figure of one result; saved to `file` when given. Returns the figure."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=figure_size(problem.map.bounds))
    if title is None:
        s = result.stats
        title = (
            f"{result.planner}, seed {result.seed}: "
            + (f"{s.time_s * 1e3:.1f} ms, length {s.trajectory_length or 0.0:.0f}" if result.solved else result.status)
            + f", {s.invalid_connections} invalid"
        )
    draw_result(ax, problem, result, title)
    fig.tight_layout()
    if file is not None:
        fig.savefig(file, dpi=150)
        plt.close(fig)
    return fig
