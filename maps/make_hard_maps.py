"""Generate the hard suite's maps and problem files (maps/hard/), and prove each solvable.

Deterministic: `python maps/make_hard_maps.py` writes the same bytes every time. It

* copies the public maps the suite uses (Navigation2 ROS maps, MovingAI grids) from
  `--source` (default `/work/shared/maps`) into `maps/hard/`; without the source it uses
  the copies already there, so a clone can re-run it;
* generates narrow-corridor mazes (`maze-short`, `maze-long`): perfect mazes with
  corridors 10 px wide (2.5 diameters of the radius-2 disk, one v_max * dt step);
* generates short open mazes (`maze-open-20`, `-25`, `-30`): corridors 20-30 px wide,
  a fifth of the inner walls knocked down for loops, and geodesics of 350-700 px, where a
  planner should finish in a few milliseconds;
* for every problem picks the start and goal (a far-apart pair along the free space, a
  long MovingAI scenario, or the maze pair whose geodesic is nearest the target), proves
  it solvable for the robot and writes `NAME.problem.yaml` with the geodesic length;
* writes the package copy (python/mtrrt/data/maps/hard/), which tests/test_bundled_maps.py
  checks is byte-identical.

The proof (`prove`): refine the map's grid k times, mark a cell *safe* when the gap between
its square and every obstacle square (and the outside of the map) is larger than the robot
radius, then search 8-connected over safe cells. Every point of a safe cell is a
collision-free disk centre, and the straight segment between the centres of two
neighbouring cells stays inside their two squares, so a path of safe cells is a
collision-free polyline for the disk. A unicycle with v_min <= 0 <= v_max follows any
polyline exactly: it stops at each corner (v = 0 is allowed), turns on the spot and drives
the straight piece, with any speed profile that respects a_v and a_omega. So the problem
is solvable. The reported geodesic is the shortest such polyline's length (8-connected
moves of 1 and 17/12 cells): an upper bound on the disk's shortest path, longer by the
grid's detours (up to ~8 % on open diagonals) and the dilation's conservatism.
"""

from __future__ import annotations

import argparse
import heapq
import math
import shutil
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from PIL import Image

from mtrrt.maps import MapData, load_map, load_scen, scenario_to_world

OUT = Path(__file__).resolve().parent / "hard"
# The wheel cannot reach outside python/, so the package carries a copy.
PACKAGE_COPY = Path(__file__).resolve().parent.parent / "python" / "mtrrt" / "data" / "maps" / "hard"
DEFAULT_SOURCE = Path("/work/shared/maps")


@dataclass(frozen=True)
class MazeShape:
    """A maze's geometry in px: `cells` x `cells` corridors `corridor` wide between walls
    `wall` thick, inside a border; `loops` is the share of the remaining inner walls
    knocked down after the perfect maze is carved (0: a perfect maze, one way between any
    two cells)."""

    cells: int
    corridor: int
    wall: int
    border: int = 2
    loops: float = 0.0

    @property
    def size(self) -> int:
        return self.cells * self.corridor + (self.cells - 1) * self.wall + 2 * self.border

    @property
    def pitch(self) -> int:
        return self.corridor + self.wall


# Narrow mazes: corridors 10 wide, inner walls 4, outer border 2 -> 23 cells = 322 px.
NARROW = MazeShape(cells=23, corridor=10, wall=4)

# Chamfer weights of the 8-connected distance (orthogonal 12, diagonal 17: 17/12 = 1.4167).
W_ORTHO, W_DIAG = 12, 17

# Files copied from the shared maps: (source path relative to --source, file in maps/hard).
COPIED = (
    ("nav2/depot.yaml", "depot.yaml"),
    ("nav2/depot.pgm", "depot.pgm"),
    ("nav2/warehouse.yaml", "warehouse.yaml"),
    ("nav2/warehouse.pgm", "warehouse.pgm"),
    ("nav2/tb3_sandbox.yaml", "tb3_sandbox.yaml"),
    ("nav2/tb3_sandbox.pgm", "tb3_sandbox.pgm"),
    ("movingai/Berlin_0_512.map", "Berlin_0_512.map"),
    ("movingai/Berlin_0_512.map.scen", "Berlin_0_512.map.scen"),
)
# Crops of shared MovingAI maps: (source, file in maps/hard, rows, cols), the top-left corner.
CROPPED = (("movingai/8room_000.map", "8room_000-crop64.map", 64, 64),)
SHIPPED_EXTRA = ("ATTRIBUTION.md",)

Point = tuple[float, float]


# --------------------------------------------------------------------------- the proof


def safe_cells(map_data: MapData, radius: float, refine: int) -> tuple[np.ndarray, float]:
    """Cells of the map's grid refined `refine` times whose every point is a free disk centre.

    A refined cell is unsafe when the gap between its square and an obstacle square (or
    the outside of the map) is <= radius (touching counts as a collision). Returns the
    bool grid (row 0 = top) and the refined cell size.
    """
    if map_data.occupancy is None:
        raise ValueError(f"{map_data.source}: the grid proof needs a raster map")
    occ = np.kron(map_data.occupancy, np.ones((refine, refine), dtype=bool))
    cell = map_data.resolution / refine
    reach = int(math.floor(radius / cell)) + 1  # offsets beyond this have a gap > radius
    rows, cols = occ.shape
    padded = np.pad(occ, reach, constant_values=True)  # outside the map is an obstacle
    blocked = occ.copy()
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            gap = math.hypot(max(abs(dx) - 1, 0), max(abs(dy) - 1, 0)) * cell
            if gap <= radius:
                blocked |= padded[reach + dy : reach + dy + rows, reach + dx : reach + dx + cols]
    return ~blocked, cell


def cell_of(map_data: MapData, cell: float, p: Point, rows: int) -> tuple[int, int]:
    """(row, col) of the refined cell holding world point p."""
    ox, oy = map_data.origin
    return rows - 1 - int(math.floor((p[1] - oy) / cell)), int(math.floor((p[0] - ox) / cell))


def centre_of(map_data: MapData, cell: float, rc: tuple[int, int], rows: int) -> Point:
    ox, oy = map_data.origin
    return (ox + (rc[1] + 0.5) * cell, oy + (rows - rc[0] - 0.5) * cell)


def distances(free: np.ndarray, source: tuple[int, int]) -> np.ndarray:
    """8-connected chamfer distance (in cells) from `source` over `free` cells; inf where unreachable.

    Dial's algorithm with integer weights W_ORTHO, W_DIAG, one numpy step per distance value.
    """
    rows, cols = free.shape
    padded = np.pad(free, 1, constant_values=False)
    flat = padded.ravel()
    width = cols + 2
    steps = [(1, W_ORTHO), (-1, W_ORTHO), (width, W_ORTHO), (-width, W_ORTHO)]
    steps += [(width + 1, W_DIAG), (width - 1, W_DIAG), (-width + 1, W_DIAG), (-width - 1, W_DIAG)]
    inf = np.iinfo(np.int64).max
    dist = np.full(flat.size, inf, dtype=np.int64)
    s = (source[0] + 1) * width + source[1] + 1
    if not flat[s]:
        raise ValueError(f"source cell {source} is not free")
    dist[s] = 0
    buckets: dict[int, list[np.ndarray]] = {0: [np.array([s])]}
    keys = [0]
    while keys:
        d = heapq.heappop(keys)
        nodes = np.unique(np.concatenate(buckets.pop(d)))
        nodes = nodes[dist[nodes] == d]
        for off, w in steps:
            nb = nodes + off
            nb = nb[flat[nb] & (dist[nb] > d + w)]
            if nb.size:
                dist[nb] = d + w
                if d + w not in buckets:
                    buckets[d + w] = []
                    heapq.heappush(keys, d + w)
                buckets[d + w].append(nb)
    out = dist.reshape(rows + 2, cols + 2)[1:-1, 1:-1].astype(np.float64)
    out[out == inf] = np.inf
    return out / W_ORTHO


def descend(dist: np.ndarray, start: tuple[int, int]) -> list[tuple[int, int]]:
    """The cells from `start` down the distance field to its source (a shortest path)."""
    path = [start]
    r, c = start
    rows, cols = dist.shape
    while dist[r, c] > 0:
        best = (dist[r, c], r, c)
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                nr, nc = r + dr, c + dc
                if (dr or dc) and 0 <= nr < rows and 0 <= nc < cols and dist[nr, nc] < best[0]:
                    best = (dist[nr, nc], nr, nc)
        if (best[1], best[2]) == (r, c):
            raise RuntimeError("distance field has a local minimum")
        r, c = best[1], best[2]
        path.append((r, c))
    return path


@dataclass
class Proof:
    solvable: bool
    geodesic: float  # world units, inf when unsolvable
    heading: float  # start heading along the first part of the shortest path


def prove(map_data: MapData, radius: float, start: Point, goal: Point, refine: int, lookahead: float) -> Proof:
    """Prove start -> goal solvable for a disk of `radius` (see the module docstring)."""
    free, cell = safe_cells(map_data, radius, refine)
    rows = free.shape[0]
    s, g = cell_of(map_data, cell, start, rows), cell_of(map_data, cell, goal, rows)
    if not (free[s] and free[g]):
        return Proof(False, math.inf, 0.0)
    dist = distances(free, g)
    if not math.isfinite(dist[s]):
        return Proof(False, math.inf, 0.0)
    path = descend(dist, s)
    ahead = path[min(len(path) - 1, max(1, int(lookahead / cell)))]
    p = centre_of(map_data, cell, ahead, rows)
    heading = math.atan2(p[1] - start[1], p[0] - start[0])
    return Proof(True, float(dist[s]) * cell, heading)


# --------------------------------------------------------------------------- start and goal


def far_pair(map_data: MapData, radius: float, refine: int, clearance: float, cap: float) -> tuple[Point, Point]:
    """Two roomy points (at least `clearance` from every obstacle) far apart along the free space.

    Double sweep: A = the roomy cell farthest from the first roomy cell, B = the roomy cell
    farthest from A with a geodesic of at most `cap`.
    """
    free, cell = safe_cells(map_data, radius, refine)
    roomy, _ = safe_cells(map_data, clearance, refine)
    roomy &= free
    rows = free.shape[0]
    first = tuple(int(v) for v in np.argwhere(roomy)[0])
    d0 = distances(free, (first[0], first[1]))
    a = np.unravel_index(np.argmax(np.where(roomy & np.isfinite(d0), d0, -1)), d0.shape)
    da = distances(free, (int(a[0]), int(a[1])))
    ok = roomy & np.isfinite(da) & (da * cell <= cap)
    b = np.unravel_index(np.argmax(np.where(ok, da, -1)), da.shape)
    pa = centre_of(map_data, cell, (int(a[0]), int(a[1])), rows)
    pb = centre_of(map_data, cell, (int(b[0]), int(b[1])), rows)
    return pb, pa


def long_scenario(map_data: MapData, scen: Path, radius: float, refine: int, cap: float) -> tuple[Point, Point, str]:
    """The longest scenario of `scen` (optimal length <= cap) whose start and goal are safe and joined."""
    free, cell = safe_cells(map_data, radius, refine)
    rows = free.shape[0]
    scenarios = load_scen(scen)
    order = sorted(range(len(scenarios)), key=lambda i: -scenarios[i].optimal_length)
    for i in order:
        s = scenarios[i]
        if s.optimal_length > cap:
            continue
        start, goal = scenario_to_world(s, map_data)
        rs, rg = cell_of(map_data, cell, start, rows), cell_of(map_data, cell, goal, rows)
        if free[rs] and free[rg] and math.isfinite(distances(free, rg)[rs]):
            note = f"{scen.name} line {i + 2} (bucket {s.bucket}, optimal 8-connected length {s.optimal_length:g})"
            return start, goal, note
    raise SystemExit(f"{scen}: no scenario of length <= {cap} fits a disk of radius {radius}")


# --------------------------------------------------------------------------- mazes


def maze(shape: MazeShape, seed: int) -> np.ndarray:
    """A maze (randomised depth-first search, then `shape.loops` of the walls left knocked
    down); True = obstacle, row 0 = top."""
    n, corridor = shape.cells, shape.corridor
    occ = np.ones((shape.size, shape.size), dtype=bool)

    def box(i: int, j: int) -> tuple[int, int]:  # top-left pixel of cell (column i, row j from the top)
        return shape.border + j * shape.pitch, shape.border + i * shape.pitch

    def join(a: tuple[int, int], b: tuple[int, int]) -> None:
        (ra, ca), (rb, cb) = box(*a), box(*b)
        occ[min(ra, rb) : max(ra, rb) + corridor, min(ca, cb) : max(ca, cb) + corridor] = False

    rng = np.random.default_rng(seed)
    visited = np.zeros((n, n), dtype=bool)
    visited[0, 0] = True
    stack = [(0, 0)]
    joined = set()
    r0, c0 = box(0, 0)
    occ[r0 : r0 + corridor, c0 : c0 + corridor] = False
    while stack:
        i, j = stack[-1]
        options = [
            (i + di, j + dj)
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= i + di < n and 0 <= j + dj < n and not visited[i + di, j + dj]
        ]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        visited[ni, nj] = True
        join((i, j), (ni, nj))
        joined.add(frozenset(((i, j), (ni, nj))))
        stack.append((ni, nj))
    if shape.loops > 0:
        walls = [
            ((i, j), (i + di, j + dj))
            for j in range(n)
            for i in range(n)
            for di, dj in ((1, 0), (0, 1))
            if i + di < n and j + dj < n and frozenset(((i, j), (i + di, j + dj))) not in joined
        ]
        for k in rng.permutation(len(walls))[: round(shape.loops * len(walls))]:
            join(*walls[int(k)])
    return occ


def maze_cell_centres(shape: MazeShape) -> Iterator[Point]:
    for j in range(shape.cells):
        for i in range(shape.cells):
            yield (
                shape.border + i * shape.pitch + shape.corridor / 2,
                shape.border + j * shape.pitch + shape.corridor / 2,
            )


def maze_pair(map_data: MapData, shape: MazeShape, radius: float, refine: int, target: float) -> tuple[Point, Point]:
    """Start in the bottom-left cell; the goal is the cell centre whose geodesic is nearest `target`."""
    free, cell = safe_cells(map_data, radius, refine)
    rows = free.shape[0]
    centres = list(maze_cell_centres(shape))
    start = centres[0]
    dist = distances(free, cell_of(map_data, cell, start, rows)) * cell
    goal = min(centres, key=lambda p: abs(dist[cell_of(map_data, cell, p, rows)] - target))
    return start, goal


# --------------------------------------------------------------------------- the problems


@dataclass(frozen=True)
class Hard:
    name: str
    map: str  # file in maps/hard
    about: str  # one comment line: where the map comes from
    robot: dict[str, Any]
    goal_radius: float
    query: str  # "far", "scen" or "maze"
    refine: int = 1  # grid refinement of the proof
    cap: float = math.inf  # longest geodesic (far) or optimal length (scen) accepted
    clearance: float = 0.0  # far: endpoints at least this far from obstacles
    target: float = 0.0  # maze: the geodesic to aim for
    seed: int = 0  # maze: generator seed
    shape: MazeShape = NARROW  # maze: its geometry
    planner: dict[str, Any] = field(default_factory=dict)


def _disk(radius: float, v_max: float, omega_max: float, a_v: float, a_omega: float, dt: float) -> dict[str, Any]:
    return {
        "footprint": {"type": "disk", "radius": radius},
        "v_min": 0.0,
        "v_max": v_max,
        "omega_max": omega_max,
        "a_v": a_v,
        "a_omega": a_omega,
        "dt": dt,
    }


def _scaled(step: float) -> dict[str, Any]:
    """Planner lengths relative to one full-speed step (the paper's 30 and 5 px at a 10 px step)."""
    return {"connect_radius": round(3 * step, 4), "gmm_sigma_x": round(step / 2, 4), "gmm_sigma_y": round(step / 2, 4)}


PROBLEMS = (
    Hard(
        "maze-short",
        "maze-short.png",
        "generated by maps/make_hard_maps.py: perfect maze, 10 px corridors, 4 px walls",
        _disk(2.0, 20.0, 1.5, 20.0, 3.0, 0.5),
        5.0,
        "maze",
        refine=2,
        target=500.0,
        seed=11,
    ),
    Hard(
        "maze-long",
        "maze-long.png",
        "generated by maps/make_hard_maps.py: perfect maze, 10 px corridors, 4 px walls",
        _disk(2.0, 20.0, 1.5, 20.0, 3.0, 0.5),
        5.0,
        "maze",
        refine=2,
        target=2150.0,
        seed=12,
    ),
    *(
        Hard(
            f"maze-open-{corridor}",
            f"maze-open-{corridor}.png",
            f"generated by maps/make_hard_maps.py: maze with loops, {corridor} px corridors, 4 px walls",
            _disk(2.0, 20.0, 1.5, 20.0, 3.0, 0.5),
            5.0,
            "maze",
            refine=2,
            target=target,
            seed=seed,
            shape=MazeShape(cells=cells, corridor=corridor, wall=4, loops=0.2),
        )
        for corridor, cells, target, seed in ((20, 13, 350.0, 21), (25, 11, 500.0, 22), (30, 11, 700.0, 23))
    ),
    Hard(
        "depot",
        "depot.yaml",
        "Navigation2 nav2_bringup depot map (Apache-2.0), 604 x 307 px at 0.05 m",
        _disk(0.18, 0.5, 1.5, 0.5, 2.0, 0.5),
        0.25,
        "far",
        refine=2,
        clearance=0.5,
        planner=_scaled(0.25),
    ),
    Hard(
        "warehouse",
        "warehouse.yaml",
        "Navigation2 nav2_bringup warehouse map (Apache-2.0), 1006 x 1674 px at 0.03 m",
        _disk(0.25, 0.5, 1.0, 0.5, 1.0, 1.0),
        0.3,
        "far",
        refine=1,
        clearance=0.75,
        planner=_scaled(0.5),
    ),
    Hard(
        "tb3_sandbox",
        "tb3_sandbox.yaml",
        "Navigation2 nav2_bringup TurtleBot3 sandbox map (Apache-2.0), 384 x 384 px at 0.05 m; "
        "robot: TurtleBot3 Waffle (circumscribed radius 0.22 m, 0.26 m/s, 1.82 rad/s)",
        _disk(0.22, 0.26, 1.82, 0.5, 2.0, 0.5),
        0.15,
        "far",
        refine=2,
        clearance=0.3,
        planner=_scaled(0.13),
    ),
    Hard(
        "8room",
        "8room_000-crop64.map",
        "MovingAI 8room_000 (ODC-By), its top-left 64 x 64 of 512 x 512 cells: 7-cell rooms joined by "
        "1-cell doors (read a cell as 1 m: a 0.3 m robot through 1 m doors)",
        _disk(0.3, 1.0, 1.5, 1.0, 3.0, 0.5),
        0.4,
        "far",
        refine=5,
        clearance=1.0,
        planner=_scaled(0.5),
    ),
    Hard(
        "berlin",
        "Berlin_0_512.map",
        "MovingAI Berlin_0_512 (ODC-By), 512 x 512 cells, city streets",
        _disk(1.0, 4.0, 1.0, 2.0, 1.0, 1.0),
        2.0,
        "scen",
        refine=2,
        cap=math.inf,
        planner=_scaled(4.0),
    ),
)


def _fmt(x: float) -> str:
    return f"{x:.4f}".rstrip("0").rstrip(".") if x != int(x) else f"{x:.1f}"


def problem_text(spec: Hard, start: Point, heading: float, goal: Point, geodesic: float, note: str) -> str:
    r = spec.robot
    step = r["v_max"] * r["dt"]
    lines = [
        "# Generated by maps/make_hard_maps.py (hard suite, benches/hard.yaml); schema in docs/INTERFACES.md.",
        f"# Map: {spec.about}.",
    ]
    if note:
        lines.append(f"# Query: {note}.")
    lines += [
        f"# Geodesic start -> goal: {geodesic:.2f} map units ({geodesic / step:.0f} full-speed steps of v_max*dt = "
        f"{_fmt(step)}), on the grid refined {spec.refine}x and dilated by the robot radius (proven solvable).",
        f"map: {spec.map}",
        f"start: [{_fmt(start[0])}, {_fmt(start[1])}, {heading:.2f}]   # x, y, theta (world units, y up)",
        f"goal: [{_fmt(goal[0])}, {_fmt(goal[1])}]",
        f"goal_radius: {_fmt(spec.goal_radius)}",
        "goal_heading: null",
        "goal_heading_tolerance: null",
        "robot:",
        f"  footprint: {{type: disk, radius: {_fmt(r['footprint']['radius'])}}}",
    ]
    lines += [f"  {k}: {_fmt(r[k])}" for k in ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")]
    if spec.planner:
        lines.append(PLANNER_NOTE)
    return "\n".join(lines) + "\n"


# The planners' lengths default to the robot's step, so the problem files need no planner section.
PLANNER_NOTE = "# Planner lengths default to this robot's step: connect_radius = 3 v_max dt, GMM sigma = v_max dt / 2."


def build(spec: Hard) -> tuple[str, Proof]:
    """The problem file text for `spec` (the map must already be in OUT)."""
    radius = float(spec.robot["footprint"]["radius"])
    step = spec.robot["v_max"] * spec.robot["dt"]
    map_data = load_map(OUT / spec.map)
    note = ""
    if spec.query == "maze":
        start, goal = maze_pair(map_data, spec.shape, radius, spec.refine, spec.target)
    elif spec.query == "scen":
        start, goal, note = long_scenario(map_data, OUT / f"{spec.map}.scen", radius, spec.refine, spec.cap)
    else:
        start, goal = far_pair(map_data, radius, spec.refine, spec.clearance, spec.cap)
    proof = prove(map_data, radius, start, goal, spec.refine, lookahead=2 * step)
    if not proof.solvable:
        raise SystemExit(f"{spec.name}: goal {goal} unreachable from {start} for a disk of radius {radius}")
    return problem_text(spec, start, proof.heading, goal, proof.geodesic, note), proof


def copy_sources(source: Path) -> None:
    for rel, name in COPIED:
        src, dst = source / rel, OUT / name
        if src.exists():
            shutil.copyfile(src, dst)
        elif not dst.exists():
            raise SystemExit(f"{src} is missing and there is no copy {dst}; pass --source")
    for rel, name, rows, cols in CROPPED:
        src, dst = source / rel, OUT / name
        if src.exists():
            dst.write_bytes(crop_movingai(src.read_bytes(), rows, cols))
        elif not dst.exists():
            raise SystemExit(f"{src} is missing and there is no crop {dst}; pass --source")


def crop_movingai(text: bytes, rows: int, cols: int) -> bytes:
    """The top-left rows x cols cells of a MovingAI .map, in the same format (LF line ends)."""
    lines = text.decode("ascii").splitlines()
    if lines[0] != "type octile" or lines[3] != "map":
        raise SystemExit("not a MovingAI octile map")
    body = [line[:cols] for line in lines[4 : 4 + rows]]
    if len(body) != rows or any(len(line) != cols for line in body):
        raise SystemExit(f"the map is smaller than the crop {rows} x {cols}")
    return "\n".join(["type octile", f"height {rows}", f"width {cols}", "map", *body, ""]).encode("ascii")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", type=Path, default=DEFAULT_SOURCE, help="the shared maps (nav2/, movingai/)")
    parser.add_argument("--only", nargs="*", help="problem names to (re)build; default all")
    args = parser.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    copy_sources(args.source)
    for spec in PROBLEMS:
        if spec.query == "maze":
            pixels = np.where(maze(spec.shape, spec.seed), 0, 255).astype(np.uint8)
            Image.fromarray(pixels).save(OUT / spec.map, optimize=True)
    for spec in PROBLEMS:
        if args.only and spec.name not in args.only:
            continue
        text, proof = build(spec)
        (OUT / f"{spec.name}.problem.yaml").write_text(text, encoding="utf-8")
        print(f"{spec.name}: geodesic {proof.geodesic:.2f}", flush=True)
    PACKAGE_COPY.mkdir(parents=True, exist_ok=True)
    shipped = [n for _, n in COPIED if not n.endswith(".scen")] + [n for _, n, _, _ in CROPPED]
    shipped += [s.map for s in PROBLEMS if s.query == "maze"]
    shipped += [f"{s.name}.problem.yaml" for s in PROBLEMS] + list(SHIPPED_EXTRA)
    for stale in sorted(set(p.name for p in PACKAGE_COPY.iterdir()) - set(shipped)):
        (PACKAGE_COPY / stale).unlink()
    for name in sorted(set(shipped)):
        shutil.copyfile(OUT / name, PACKAGE_COPY / name)


if __name__ == "__main__":
    main()
