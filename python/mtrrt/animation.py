"""Tree-growth animation in the style of the Fig. 2 plot: trees grow in the order their
nodes were added, invalid connections flash red for one frame, the path appears at the end.

The frame count is bounded (`frames`), and so is the number of edges drawn (`max_edges`,
a deterministic stride subsample beyond it), so a 10^6-node run still writes a small file
quickly. Invalid connections show only when the plan recorded them
(`mtrrt.plan(..., record_invalid=True)`, as `mtrrt plan --animate` does).
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from mtrrt.planning import Result
from mtrrt.plotting import (
    PATH_COLOUR,
    _pyplot,
    arc_points,
    draw_map,
    draw_query,
    figure_size,
    footprint_outline,
    placed_outline,
    trailer_outlines,
    tree_colour,
)
from mtrrt.problem import Problem

__all__ = ["animate"]


def _edges(result: Result, max_edges: int) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(segments (E, 2, 2), birth iteration (E,), colour per edge), sorted by birth."""
    segs, born, colours = [], [], []
    for tree in result.trees:
        parents = np.asarray(tree.parents)
        child = np.flatnonzero(parents >= 0)
        if not len(child):
            continue
        nodes = np.asarray(tree.nodes)
        segs.append(np.stack([nodes[parents[child], :2], nodes[child, :2]], axis=1))
        b = np.asarray(tree.born, dtype=np.float64)
        born.append(b[child] if len(b) == len(nodes) else np.zeros(len(child)))
        colours += [tree_colour(tree.kind, result.planner)] * len(child)
    if not segs:
        return np.zeros((0, 2, 2)), np.zeros(0), []
    s, b = np.concatenate(segs), np.concatenate(born)
    keep = np.arange(len(b))
    if len(keep) > max_edges:
        keep = np.linspace(0, len(b) - 1, max_edges).astype(np.int64)
    order = keep[np.argsort(b[keep], kind="stable")]
    return s[order], b[order], [colours[i] for i in order]


def check_file(file: str | os.PathLike[str]) -> Path:
    """The animation file as a Path; a ValueError unless it is a .gif, or an .mp4 with
    ffmpeg on PATH."""
    path = Path(file)
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"animation file must end in .gif or .mp4, got {str(file)!r}")
    if suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ValueError("writing .mp4 needs ffmpeg on PATH (apt-get install ffmpeg); write a .gif instead")
    return path


def animate(
    problem: Problem,
    result: Result,
    file: str | os.PathLike[str],
    *,
    frames: int = 80,
    fps: int = 16,
    max_edges: int = 40_000,
    dpi: int = 80,
) -> Path:
    """Writes the animation to `file` (.gif always; .mp4 where ffmpeg is on PATH)."""
    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter
    from matplotlib.collections import LineCollection

    path = check_file(file)
    suffix = path.suffix.lower()
    if isinstance(frames, bool) or not isinstance(frames, int) or not 2 <= frames <= 2000:
        raise ValueError(f"frames must be a whole number in [2, 2000], got {frames!r}")
    plt = _pyplot()
    segs, born, colours = _edges(result, max_edges)
    invalid = np.asarray(result.invalid_log, dtype=np.float64).reshape(-1, 5)
    last = float(max(born.max(initial=0.0), invalid[:, 0].max(initial=0.0), 1.0))
    grow = frames - max(2, frames // 10)  # the last tenth holds the final picture
    cuts = np.linspace(0.0, last, grow + 1)[1:]
    fig, ax = plt.subplots(figsize=figure_size(problem.map.bounds))
    draw_map(ax, problem.map)
    draw_query(ax, problem)
    title = ax.set_title("", fontsize=9)
    grown = LineCollection([], linewidths=0.4, alpha=0.85)
    flash = LineCollection([], colors=PATH_COLOUR, linewidths=0.8, alpha=0.9)
    ax.add_collection(grown)
    ax.add_collection(flash)
    (route,) = ax.plot([], [], color=PATH_COLOUR, linewidth=1.6, zorder=4)
    body = _robot_patch(ax, problem)  # drives the path in the final frames
    towed = _trailer_patch(ax, problem)
    ends = np.searchsorted(born, cuts, side="right")
    bad_ends = np.searchsorted(invalid[:, 0], cuts, side="right") if len(invalid) else np.zeros(grow, np.int64)
    label = "solved" if result.solved else "approximate"

    def frame(f: int) -> tuple[Any, ...]:
        k = min(f, grow - 1)
        n = int(ends[k])
        grown.set_segments(list(segs[:n]))
        grown.set_color(colours[:n])
        if f < grow and len(invalid):
            lo = int(bad_ends[k - 1]) if k > 0 else 0
            hits = invalid[lo : int(bad_ends[k])]
            flash.set_segments([[(h[1], h[2]), (h[3], h[4])] for h in hits])
        else:
            flash.set_segments([])
        if f >= grow and len(result.path) > 1:
            pts = arc_points(result.path, result.controls)
            route.set_data(pts[:, 0], pts[:, 1])
            route.set_linestyle("-" if result.solved else "--")
            share = (f - grow) / max(1, frames - grow - 1)
            _place_robot(body, problem, result.path, share)
            if towed is not None:
                state = result.path[round(min(max(share, 0.0), 1.0) * (len(result.path) - 1))]
                towed.set_xy(trailer_outlines(problem.robot, state[None, :])[0])
                towed.set_visible(True)
        it = cuts[k]
        title.set_text(
            f"{result.planner}, seed {result.seed}: iteration {it:.0f}" + (f", {label}" if f >= grow else "")
        )
        return grown, flash, route, body, title, *([towed] if towed is not None else [])

    anim = FuncAnimation(fig, frame, frames=frames, blit=False)
    writer: Any = PillowWriter(fps=fps) if suffix == ".gif" else FFMpegWriter(fps=fps)
    anim.save(str(path), writer=writer, dpi=dpi)
    plt.close(fig)
    return path


def _robot_patch(ax: Any, problem: Problem) -> Any:
    """The robot's outline (a disk or its polygon), hidden until the path is drawn."""
    from matplotlib.patches import Circle, Polygon

    outline = footprint_outline(problem.robot)
    if outline is None:
        patch: Any = Circle((0.0, 0.0), problem.robot.footprint.radius or 0.0)
    else:
        patch = Polygon(outline, closed=True)
    patch.set(fill=False, color=PATH_COLOUR, lw=1.2, zorder=6, visible=False)
    ax.add_patch(patch)
    return patch


def _trailer_patch(ax: Any, problem: Problem) -> Any:
    """The towed trailer's outline, hidden until the path is drawn; None without one."""
    from matplotlib.patches import Polygon

    if problem.robot.trailer is None:
        return None
    patch = Polygon(np.zeros((3, 2)), closed=True, fill=False, color=PATH_COLOUR, lw=1.0, zorder=6, visible=False)
    ax.add_patch(patch)
    return patch


def _place_robot(patch: Any, problem: Problem, path: np.ndarray, share: float) -> None:
    """Moves `patch` to the pose `share` of the way along `path` (by index)."""
    x, y, theta = np.asarray(path)[round(min(max(share, 0.0), 1.0) * (len(path) - 1)), :3]
    outline = footprint_outline(problem.robot)
    if outline is None:
        patch.set_center((x, y))
    else:
        patch.set_xy(placed_outline(outline, x, y, theta))
    patch.set_visible(True)
