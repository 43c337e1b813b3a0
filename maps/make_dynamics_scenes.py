"""Generate the dynamics suite's scenes and problem files (maps/dynamics/), and prove them solvable.

Deterministic: `python maps/make_dynamics_scenes.py` writes the same bytes every time.

Four vector scenes (axis-aligned rectangles in metres) for a 0.5 x 0.25 m box robot with
v in [-0.5, 0.5] m/s, |omega| <= 0.5 rad/s, a_v = a_omega = 0.25, dt = 0.1 s, whose goals
ask it to arrive nearly at rest (|v| <= 0.05 m/s) and facing a given way (+-0.3 rad):

* bugtrap: start inside a cup whose mouth, a 0.6 m channel, faces away from the goal;
* kinked: a 6 m x 6 m room with two offset blocks that leave a Z-shaped 0.7 m corridor;
* parking: parallel parking into a slot 1.5 robot lengths (0.75 m) long, from a 0.45 m lane;
* door: a 0.45 m door in a wall, approached at 0.4 m/s from 0.6 m off its axis.

Each scene has two problem files: `NAME.problem.yaml` (the box) and `NAME-disk.problem.yaml`
(a disk of radius 0.14 m with the same limits, for the OMPL comparisons).

They use the full-state problem fields (`start: [x, y, theta, v, omega]`,
`goal_speed_tolerance`, `goal_turn_rate_tolerance`), which mtrrt.load_problem accepts once
the full-state change lands.

Proofs. The box: a configuration-space search over cells of (x, y, theta). A cell is free
when the box inflated by the cell's half diagonal and by the sweep of its corners over the
cell's heading interval misses every obstacle (separating axes), so every configuration in a
free cell is collision-free, and neighbouring free cells (one step in x, y or theta) are
joined by collision-free motions. A chain of free cells from the start to the goal set is a
collision-free path in the open configuration space; the unicycle with v_min < 0 < v_max is
small-time locally controllable (forward, reverse and turning on the spot generate every
direction), so it can follow such a path as closely as needed (Laumond et al., 1994), and
slowly enough for its acceleration limits, stopping at rest. The disk: the same search in
(x, y) over cells whose square is farther than the radius from every obstacle; it can turn
on the spot, so any such chain is followable.

Parking needs reverse (checked here, see `forward_trap`): the start faces away from the slot
(+x) in a lane 0.45 m wide between the parked cars and the wall. While the whole box is over
the lane (centre x >= 2.25 + 0.28), it cannot turn more than theta* ~ 0.475 rad from the lane's
axis (0.5 sin theta + 0.25 cos theta <= 0.45); so its heading stays within +-theta* < pi/2 and
forward motion (v >= 0) never decreases x. The centre starts at x = 3.2 and can never get back
to the slot at x = 1.875 without v < 0. The search confirms the premise: every free
configuration connected to the start with its centre beyond x = 2.53 turns less than pi/2
(an outer approximation of the configuration space, so nothing is missed).
"""

from __future__ import annotations

import importlib.util
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

OUT = Path(__file__).resolve().parent / "dynamics"

LENGTH, WIDTH = 0.5, 0.25
DISK_RADIUS = 0.14
CIRCUMRADIUS = math.hypot(LENGTH / 2, WIDTH / 2)
LIMITS = {"v_min": -0.5, "v_max": 0.5, "omega_max": 0.5, "a_v": 0.25, "a_omega": 0.25, "dt": 0.1}
STEP = LIMITS["v_max"] * LIMITS["dt"]  # 0.05 m, one full-speed step
SPEED_TOL = 0.05
HEADING_TOL = 0.3

Rect = tuple[float, float, float, float]  # xmin, ymin, xmax, ymax


def _hard_maps() -> ModuleType:
    spec = importlib.util.spec_from_file_location("make_hard_maps", Path(__file__).with_name("make_hard_maps.py"))
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, module)  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return sys.modules[spec.name]


@dataclass(frozen=True)
class Scene:
    name: str
    about: str  # comment lines
    bounds: Rect
    rects: tuple[Rect, ...]
    start: tuple[float, float, float, float, float]  # x, y, theta, v, omega
    goal: tuple[float, float]
    goal_radius: float
    goal_heading: float
    cell: float  # C-space search cell (m)
    headings: int  # heading bins of the search


def bugtrap() -> Scene:
    wall = 0.1
    x0, y0, x1, y1 = 2.0, 2.0, 4.0, 4.0  # outer box of the cup
    mouth = (2.7, 3.3)  # the opening in the left wall (0.6 m)
    lip = 0.6  # the lips run inwards from the mouth
    rects = (
        (x0, y0, x1, y0 + wall),  # bottom
        (x0, y1 - wall, x1, y1),  # top
        (x1 - wall, y0, x1, y1),  # right (closed end, towards the goal)
        (x0, y0, x0 + wall, mouth[0]),  # left, below the mouth
        (x0, mouth[1], x0 + wall, y1),  # left, above the mouth
        (x0 + wall, mouth[0] - wall, x0 + wall + lip, mouth[0]),  # lower lip
        (x0 + wall, mouth[1], x0 + wall + lip, mouth[1] + wall),  # upper lip
    )
    return Scene(
        "bugtrap",
        "a bug trap: a 2 m cup whose 0.6 m mouth channel (0.7 m long, lipped) faces away from the goal; "
        "the start faces the closed end",
        (0.0, 0.0, 6.0, 6.0),
        rects,
        (3.4, 3.0, 0.0, 0.0, 0.0),
        (5.2, 3.0),
        0.15,
        0.0,
        0.02,
        128,
    )


def kinked() -> Scene:
    rects = ((0.0, 1.9, 4.6, 2.9), (1.4, 3.6, 6.0, 4.6))
    return Scene(
        "kinked",
        "a kinked corridor: a 6 m x 6 m room, two offset blocks leave a Z-shaped way whose middle leg is "
        "0.7 m wide and 4.6 m long, joined by 1.4 m gaps",
        (0.0, 0.0, 6.0, 6.0),
        rects,
        (1.0, 1.0, 0.0, 0.0, 0.0),
        (4.5, 5.3),
        0.15,
        0.0,
        0.02,
        128,
    )


def parking() -> Scene:
    rects = ((0.0, 0.0, 1.5, 0.35), (2.25, 0.0, 4.0, 0.35))  # parked cars; the slot is x in [1.5, 2.25]
    return Scene(
        "parking",
        "parallel parking: a slot 0.75 m (1.5 robot lengths) long and 0.35 m deep between parked cars, "
        "from a 0.45 m lane closed at both ends; the start has passed the slot and faces away from it",
        (0.0, 0.0, 4.0, 0.8),
        rects,
        (3.2, 0.575, 0.0, 0.0, 0.0),
        (1.875, 0.18),
        0.1,
        0.0,
        0.01,
        256,
    )


def door() -> Scene:
    wall_x, door_y, half = 3.0, 2.2, 0.225  # a 0.45 m door centred at y = 2.2
    rects = ((wall_x, 0.0, wall_x + 0.1, door_y - half), (wall_x, door_y + half, wall_x + 0.1, 4.0))
    return Scene(
        "door",
        "a narrow door approached at speed: a 0.45 m door in a wall 2.4 m ahead, 0.6 m off the start's axis; "
        "the robot starts at 0.4 m/s towards the wall",
        (0.0, 0.0, 6.0, 4.0),
        rects,
        (0.6, 1.6, 0.0, 0.4, 0.0),
        (4.6, 2.2),
        0.15,
        0.0,
        0.02,
        128,
    )


SCENES = (bugtrap, kinked, parking, door)


# --------------------------------------------------------------------------- geometry


def _outside(bounds: Rect) -> list[Rect]:
    """Four slabs around `bounds` (everything outside the scene is an obstacle)."""
    xmin, ymin, xmax, ymax = bounds
    big = 10.0
    return [
        (xmin - big, ymin - big, xmin, ymax + big),
        (xmax, ymin - big, xmax + big, ymax + big),
        (xmin - big, ymin - big, xmax + big, ymin),
        (xmin - big, ymax, xmax + big, ymax + big),
    ]


def box_hits(px: np.ndarray, py: np.ndarray, theta: float, a: float, b: float, r: Rect) -> np.ndarray:
    """The box of half-sizes (a, b) at (px, py, theta) meets rectangle r (touching counts): separating axes."""
    c, s = abs(math.cos(theta)), abs(math.sin(theta))
    hx, hy = a * c + b * s, a * s + b * c
    x0, y0, x1, y1 = r
    hit = (px - hx <= x1) & (px + hx >= x0) & (py - hy <= y1) & (py + hy >= y0)
    cx, cy, ex, ey = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    u = (math.cos(theta), math.sin(theta))
    w = (-math.sin(theta), math.cos(theta))
    du = (cx - px) * u[0] + (cy - py) * u[1]
    dw = (cx - px) * w[0] + (cy - py) * w[1]
    hit &= np.abs(du) <= a + ex * c + ey * s
    hit &= np.abs(dw) <= b + ex * s + ey * c
    return hit


def grid_centres(bounds: Rect, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Cell centres (rows from the bottom, cols) of `bounds` cut into cells of size `cell`."""
    xmin, ymin, xmax, ymax = bounds
    cols, rows = round((xmax - xmin) / cell), round((ymax - ymin) / cell)
    xs = xmin + (np.arange(cols) + 0.5) * cell
    ys = ymin + (np.arange(rows) + 0.5) * cell
    return np.meshgrid(xs, ys)


def box_cspace(scene: Scene, inner: bool = True) -> np.ndarray:
    """free[k, j, i] for heading bin k, cell (row j from the bottom, col i).

    inner: every configuration of the cell is collision-free (the box grown by the most any
    of its points moves within the cell); otherwise (outer) the cell holds no free
    configuration unless it is marked free: the box shrunk by as much misses every obstacle
    at the cell's centre (a rigid motion that moves every point by <= d keeps the box's
    d-erosion inside the moved box).
    """
    px, py = grid_centres(scene.bounds, scene.cell)
    width = 2 * math.pi / scene.headings
    move = scene.cell * math.sqrt(2) / 2 + CIRCUMRADIUS * width / 2
    inflate = move if inner else -move
    a, b = LENGTH / 2 + inflate, WIDTH / 2 + inflate
    free = np.ones((scene.headings, *px.shape), dtype=bool)
    for k in range(scene.headings):
        theta = -math.pi + (k + 0.5) * width
        for r in (*scene.rects, *_outside(scene.bounds)):
            free[k] &= ~box_hits(px, py, theta, a, b, r)
    return free


def rect_gap(px: np.ndarray, py: np.ndarray, half: float, r: Rect) -> np.ndarray:
    """Gap between the squares of half-size `half` centred at (px, py) and rectangle r."""
    x0, y0, x1, y1 = r
    dx = np.maximum(np.maximum(x0 - (px + half), (px - half) - x1), 0.0)
    dy = np.maximum(np.maximum(y0 - (py + half), (py - half) - y1), 0.0)
    return np.hypot(dx, dy)


def disk_free(scene: Scene, cell: float) -> np.ndarray:
    """free[j, i] (row 0 = TOP): every point of the cell is a collision-free centre for the disk."""
    px, py = grid_centres(scene.bounds, cell)
    free = np.ones(px.shape, dtype=bool)
    for r in (*scene.rects, *_outside(scene.bounds)):
        free &= rect_gap(px, py, cell / 2, r) > DISK_RADIUS
    return free[::-1]


def _heading_bin(scene: Scene, theta: float) -> int:
    width = 2 * math.pi / scene.headings
    return int(math.floor((math.remainder(theta, 2 * math.pi) + math.pi) / width)) % scene.headings


def _cell(scene: Scene, x: float, y: float, cell: float) -> tuple[int, int]:
    """(row from the bottom, col)."""
    return int((y - scene.bounds[1]) / cell), int((x - scene.bounds[0]) / cell)


def reach(free: np.ndarray, source: tuple[int, int, int]) -> np.ndarray:
    """Cells 6-connected to `source` over `free` (theta wraps around), breadth first."""
    k, rows, cols = free.shape
    seen = np.zeros(free.size, dtype=bool)
    flat = free.ravel()
    s = np.ravel_multi_index(source, free.shape)
    if not flat[s]:
        raise SystemExit(f"the start configuration {source} is not free")
    seen[s] = True
    frontier = np.array([s])
    while frontier.size:
        kk, jj, ii = np.unravel_index(frontier, free.shape)
        nbrs = []
        for dk, dj, di in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)):
            nk, nj, ni = (kk + dk) % k, jj + dj, ii + di
            ok = (nj >= 0) & (nj < rows) & (ni >= 0) & (ni < cols)
            nbrs.append(np.ravel_multi_index((nk[ok], nj[ok], ni[ok]), free.shape))
        cand = np.unique(np.concatenate(nbrs))
        cand = cand[flat[cand] & ~seen[cand]]
        seen[cand] = True
        frontier = cand
    return seen.reshape(free.shape)


def goal_cells(scene: Scene, shape: Sequence[int], cell: float, tolerance: float | None) -> np.ndarray:
    """Cells (and heading bins) lying wholly inside the goal region."""
    px, py = grid_centres(scene.bounds, cell)
    near = np.hypot(px - scene.goal[0], py - scene.goal[1]) + cell * math.sqrt(2) / 2 <= scene.goal_radius
    if tolerance is None:
        return near
    width = 2 * math.pi / shape[0]
    lo = -math.pi + np.arange(shape[0]) * width
    err = np.maximum(
        np.abs([math.remainder(t - scene.goal_heading, 2 * math.pi) for t in lo]),
        np.abs([math.remainder(t + width - scene.goal_heading, 2 * math.pi) for t in lo]),
    )
    return (err <= tolerance)[:, None, None] & near[None]


@dataclass
class Proofs:
    box_cells: int  # configurations (cells) reachable from the start
    disk_geodesic: float


def prove(scene: Scene) -> Proofs:
    free = box_cspace(scene)
    j, i = _cell(scene, scene.start[0], scene.start[1], scene.cell)
    seen = reach(free, (_heading_bin(scene, scene.start[2]), j, i))
    if not (seen & goal_cells(scene, free.shape, scene.cell, HEADING_TOL)).any():
        raise SystemExit(f"{scene.name}: the goal is unreachable for the box (C-space search)")
    # The disk, on the grid of the hard maps' proof (row 0 = top), with its geodesic.
    cell = DISK_RADIUS / 7
    dfree = disk_free(scene, cell)
    rows = dfree.shape[0]
    sj, si = _cell(scene, scene.start[0], scene.start[1], cell)
    gj, gi = _cell(scene, scene.goal[0], scene.goal[1], cell)
    dist = _hard_maps().distances(dfree, (rows - 1 - gj, gi))
    geodesic = float(dist[rows - 1 - sj, si]) * cell
    if not math.isfinite(geodesic):
        raise SystemExit(f"{scene.name}: the goal is unreachable for the disk")
    return Proofs(int(seen.sum()), geodesic)


def forward_trap(scene: Scene, beyond: float) -> float:
    """A bound on |theta| over the configurations connected to the start while the centre stays at x >= beyond.

    Searches the outer approximation (box_cspace(inner=False)) restricted to cells wholly at
    x >= beyond: it contains every free configuration there, and a continuous path moves
    between closed cells through shared points, so its component holds the true one.
    """
    px, _ = grid_centres(scene.bounds, scene.cell)
    lane = box_cspace(scene, inner=False) & (px - scene.cell / 2 >= beyond)[None]
    j, i = _cell(scene, scene.start[0], scene.start[1], scene.cell)
    seen = reach(lane, (_heading_bin(scene, scene.start[2]), j, i))
    width = 2 * math.pi / scene.headings
    bins = np.nonzero(seen.any(axis=(1, 2)))[0]
    edges = np.concatenate([-math.pi + bins * width, -math.pi + (bins + 1) * width])
    return float(np.max(np.abs(edges)))


# --------------------------------------------------------------------------- files


def _num(x: float) -> str:
    return f"{x:.4f}".rstrip("0").rstrip(".") if x != int(x) else f"{x:.1f}"


def scene_text(scene: Scene) -> str:
    lines = [
        "# Generated by maps/make_dynamics_scenes.py (dynamics suite); a vector scene, metres, y up.",
        f"# {scene.about}.",
        f"bounds: [{', '.join(_num(v) for v in scene.bounds)}]   # xmin, ymin, xmax, ymax; outside is obstacle",
        "shapes:",
    ]
    for r in scene.rects:
        lines.append(f"  - {{type: rectangle, min: [{_num(r[0])}, {_num(r[1])}], max: [{_num(r[2])}, {_num(r[3])}]}}")
    return "\n".join(lines) + "\n"


def problem_text(scene: Scene, disk: bool, proofs: Proofs, note: str) -> str:
    footprint = (
        f"{{type: disk, radius: {DISK_RADIUS}}}" if disk else f"{{type: rectangle, length: {LENGTH}, width: {WIDTH}}}"
    )
    robot = "a disk of radius 0.14 m (the OMPL comparison variant)" if disk else "a 0.5 x 0.25 m box"
    proof = (
        f"disk geodesic {proofs.disk_geodesic:.2f} m ({proofs.disk_geodesic / STEP:.0f} full-speed steps of 0.05 m)"
        if disk
        else f"box: C-space search (x, y, theta) reaches the goal ({proofs.box_cells} free cells connected)"
    )
    lines = [
        "# Generated by maps/make_dynamics_scenes.py (dynamics suite, benches/dynamics.yaml).",
        f"# Scene: {scene.about}. Robot: {robot}.",
        f"# Proven solvable: {proof}.",
    ]
    if note:
        lines.append(f"# {note}")
    lines += [
        "# Uses the full-state fields (5-number start, goal_speed_tolerance, goal_turn_rate_tolerance).",
        f"map: {scene.name}.yaml",
        f"start: [{', '.join(_num(v) for v in scene.start)}]   # x, y, theta, v, omega",
        f"goal: [{_num(scene.goal[0])}, {_num(scene.goal[1])}]",
        f"goal_radius: {_num(scene.goal_radius)}",
        f"goal_heading: {_num(scene.goal_heading)}",
        f"goal_heading_tolerance: {_num(HEADING_TOL)}",
        f"goal_speed_tolerance: {_num(SPEED_TOL)}   # arrive with |v| <= this",
        "goal_turn_rate_tolerance: null",
        "robot:",
        f"  footprint: {footprint}",
    ]
    lines += [f"  {k}: {_num(v)}" for k, v in LIMITS.items()]
    lines.append(
        "# Planner lengths default to this robot's step: connect_radius = 3 v_max dt, GMM sigma = v_max dt / 2."
    )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    only = set(argv if argv is not None else sys.argv[1:])
    OUT.mkdir(parents=True, exist_ok=True)
    for build in SCENES:
        scene = build()
        if only and scene.name not in only:
            continue
        proofs = prove(scene)
        note = ""
        if scene.name == "parking":
            beyond = scene.rects[1][0] + CIRCUMRADIUS
            worst = forward_trap(scene, beyond)
            if worst >= math.pi / 2:
                raise SystemExit(f"parking: the box turns {worst:.3f} rad in the lane; forward-only could escape")
            note = (
                f"Only reversing solves it (box): beyond x = {beyond:.2f} the box turns at most {worst:.3f} rad "
                "< pi/2 in the lane, so v >= 0 never decreases x from the start's 3.2."
            )
        (OUT / f"{scene.name}.yaml").write_text(scene_text(scene), encoding="utf-8")
        (OUT / f"{scene.name}.problem.yaml").write_text(problem_text(scene, False, proofs, note), encoding="utf-8")
        (OUT / f"{scene.name}-disk.problem.yaml").write_text(problem_text(scene, True, proofs, ""), encoding="utf-8")
        print(f"{scene.name}: box {proofs.box_cells} cells reached, disk geodesic {proofs.disk_geodesic:.2f} m")


if __name__ == "__main__":
    main()
