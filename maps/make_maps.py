"""Generate the bundled maps (room, clutter, maze) and their problem files.

Deterministic: run `python maps/make_maps.py` and the same bytes come out. Each map is a
450 x 350 8-bit grayscale PNG (0 = obstacle, 255 = free) with a 3 px border, laid out
after the paper's three environments. The script checks that every map is solvable for
the default robot (disk of radius 4) with at least ~25 px wide passages, and fails
loudly otherwise.

Layouts are drawn in world coordinates (x right, y up, 1 px = 1 unit); image row 0 is
the top line, so world y maps to rows H - y.
"""

from __future__ import annotations

import sys
from collections import deque
from pathlib import Path

import numpy as np
from PIL import Image

WIDTH, HEIGHT = 450, 350
BORDER = 3
ROBOT_RADIUS = 4.0
MIN_GAP = 25  # narrowest door, gap or corridor, in px
GOAL_RADIUS = 10.0
OUT = Path(__file__).resolve().parent
# The wheel cannot reach outside python/, so the package carries a copy (tests/test_bundled_maps.py
# checks the two are byte-identical).
PACKAGE_COPY = OUT.parent / "python" / "mtrrt" / "data" / "maps"

Point = tuple[float, float]


def blank() -> np.ndarray:
    """All free, with the black border; True = obstacle."""
    occ = np.zeros((HEIGHT, WIDTH), dtype=bool)
    occ[:BORDER, :] = occ[-BORDER:, :] = True
    occ[:, :BORDER] = occ[:, -BORDER:] = True
    return occ


def fill(occ: np.ndarray, x0: float, y0: float, x1: float, y1: float, value: bool = True) -> None:
    """Set the pixels covering world [x0, x1) x [y0, y1)."""
    c0, c1 = round(x0), round(x1)
    r0, r1 = HEIGHT - round(y1), HEIGHT - round(y0)
    occ[max(r0, 0) : max(r1, 0), max(c0, 0) : max(c1, 0)] = value


def room() -> tuple[np.ndarray, Point, Point]:
    """Six rooms in three columns; the doors alternate so the way snakes up, down and up."""
    occ = blank()
    wall = 6
    # Column walls: the left one opens near the top, the right one near the bottom.
    fill(occ, 147, 0, 147 + wall, HEIGHT)
    fill(occ, 147, 255, 147 + wall, 300, value=False)
    fill(occ, 297, 0, 297 + wall, HEIGHT)
    fill(occ, 297, 45, 297 + wall, 90, value=False)
    # A cross wall in each column, each with one door.
    for x0, x1, door0, door1 in ((0, 147, 85, 125), (153, 297, 175, 215), (303, WIDTH, 385, 425)):
        fill(occ, x0, 172, x1, 172 + wall)
        fill(occ, door0, 172, door1, 172 + wall, value=False)
    return occ, (30.0, 30.0), (420.0, 320.0)


def clutter(seed: int = 8, count: int = 45, batch: int = 4096) -> tuple[np.ndarray, Point, Point]:
    """Axis-aligned blocks scattered at random, every pair at least MIN_GAP apart.

    Random sequential placement: candidates are drawn in batches and accepted in order
    when they keep the gap to every block accepted before them.
    """
    occ = blank()
    start, goal = (30.0, 30.0), (420.0, 320.0)
    # Keep a clear patch around the start and the goal so both are roomy free states.
    keep_clear = np.array([[*start, *start], [*goal, *goal]])
    rng = np.random.default_rng(seed)
    blocks = np.empty((0, 4))
    lo = BORDER + MIN_GAP
    for _ in range(100):
        size = rng.integers(12, 33, size=(batch, 2))
        x0 = rng.integers(lo, WIDTH - lo - size[:, 0] + 1)
        y0 = rng.integers(lo, HEIGHT - lo - size[:, 1] + 1)
        cand = np.column_stack([x0, y0, x0 + size[:, 0], y0 + size[:, 1]]).astype(np.float64)
        ok = np.all(_gaps(cand, keep_clear) >= 30, axis=1) & np.all(_gaps(cand, blocks) >= MIN_GAP, axis=1)
        while ok.any() and len(blocks) < count:
            i = int(np.argmax(ok))
            blocks = np.vstack([blocks, cand[i]])
            ok &= _gaps(cand, cand[i : i + 1])[:, 0] >= MIN_GAP
            ok[: i + 1] = False
        if len(blocks) == count:
            break
    else:
        sys.exit(f"clutter: placed only {len(blocks)} of {count} blocks")
    for b in blocks:
        fill(occ, *b)
    return occ, start, goal


def _gaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean gaps (A, B) between rectangles a (A, 4) and b (B, 4), each xmin, ymin, xmax, ymax."""
    dx = np.maximum(0, np.maximum(b[None, :, 0] - a[:, None, 2], a[:, None, 0] - b[None, :, 2]))
    dy = np.maximum(0, np.maximum(b[None, :, 1] - a[:, None, 3], a[:, None, 1] - b[None, :, 3]))
    return np.hypot(dx, dy)


def maze(seed: int = 3, cols: int = 10, rows: int = 8, wall: int = 7) -> tuple[np.ndarray, Point, Point]:
    """A perfect maze (randomised depth-first search) of cols x rows cells, start and goal in opposite corners."""
    occ = np.ones((HEIGHT, WIDTH), dtype=bool)
    # Cell i spans [edge_i, edge_i + pitch - wall) inside the border; walls fill the rest.
    pitch_x = (WIDTH - 2 * BORDER + wall) / cols
    pitch_y = (HEIGHT - 2 * BORDER + wall) / rows

    def cell_box(i: int, j: int) -> tuple[float, float, float, float]:
        x0, y0 = BORDER + i * pitch_x, BORDER + j * pitch_y
        return x0, y0, x0 + pitch_x - wall, y0 + pitch_y - wall

    rng = np.random.default_rng(seed)
    visited = np.zeros((cols, rows), dtype=bool)
    visited[0, 0] = True
    stack = [(0, 0)]
    fill(occ, *cell_box(0, 0), value=False)
    while stack:
        i, j = stack[-1]
        options = [
            (i + di, j + dj)
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= i + di < cols and 0 <= j + dj < rows and not visited[i + di, j + dj]
        ]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        visited[ni, nj] = True
        a, b = cell_box(i, j), cell_box(ni, nj)
        # The union of two adjacent cell boxes also covers the wall between them.
        fill(occ, min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]), value=False)
        stack.append((ni, nj))

    def centre(i: int, j: int) -> Point:
        x0, y0, x1, y1 = cell_box(i, j)
        return (round((x0 + x1) / 2, 1), round((y0 + y1) / 2, 1))

    return occ, centre(0, 0), centre(cols - 1, rows - 1)


def reachable(occ: np.ndarray, start: Point, goal: Point, inflate: float) -> bool:
    """Breadth-first search over pixel centres at least `inflate` px from every obstacle pixel centre.

    With inflate = r + 1 this is conservative for a disk of radius r: a pixel square is
    never closer than its centre distance minus sqrt(2)/2.
    """
    pad = int(np.ceil(inflate)) + 1
    padded = np.pad(occ, pad, constant_values=True)  # outside the map is an obstacle
    blocked = np.zeros_like(occ)
    for dy in range(-pad + 1, pad):
        for dx in range(-pad + 1, pad):
            if dx * dx + dy * dy <= inflate * inflate:
                blocked |= padded[pad + dy : pad + dy + HEIGHT, pad + dx : pad + dx + WIDTH]

    def pixel(p: Point) -> tuple[int, int]:
        return HEIGHT - 1 - int(p[1]), int(p[0])

    (sr, sc), (gr, gc) = pixel(start), pixel(goal)
    if blocked[sr, sc] or blocked[gr, gc]:
        return False
    seen = blocked.copy()
    seen[sr, sc] = True
    queue = deque([(sr, sc)])
    while queue:
        r, c = queue.popleft()
        if (r, c) == (gr, gc):
            return True
        for nr, nc in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= nr < HEIGHT and 0 <= nc < WIDTH and not seen[nr, nc]:
                seen[nr, nc] = True
                queue.append((nr, nc))
    return False


PROBLEM = """\
# Generated by maps/make_maps.py; see docs/INTERFACES.md for the schema.
map: {name}.png
start: [{sx}, {sy}, 0.0]         # x, y, theta (world units, y up)
goal: [{gx}, {gy}]
goal_radius: {goal_radius}
goal_heading: null
goal_heading_tolerance: null
robot:
  footprint: {{type: disk, radius: {radius}}}
  v_min: 0.0
  v_max: 20.0
  omega_max: 1.5
  a_v: 20.0
  a_omega: 3.0
  dt: 0.5
"""


def main() -> None:
    for name, build in (("room", room), ("clutter", clutter), ("maze", maze)):
        occ, start, goal = build()
        assert occ.shape == (HEIGHT, WIDTH)
        if not reachable(occ, start, goal, ROBOT_RADIUS + 1):
            sys.exit(f"{name}: goal {goal} is unreachable from {start} for a disk of radius {ROBOT_RADIUS}")
        if not reachable(occ, start, goal, MIN_GAP / 2 - 0.5):
            sys.exit(f"{name}: every way from {start} to {goal} has a passage narrower than {MIN_GAP} px")
        pixels = np.where(occ, 0, 255).astype(np.uint8)
        text = PROBLEM.format(
            name=name, sx=start[0], sy=start[1], gx=goal[0], gy=goal[1], goal_radius=GOAL_RADIUS, radius=ROBOT_RADIUS
        )
        for out in (OUT, PACKAGE_COPY):
            out.mkdir(parents=True, exist_ok=True)
            Image.fromarray(pixels).save(out / f"{name}.png", optimize=True)
            (out / f"{name}.problem.yaml").write_text(text, encoding="utf-8")
        print(f"{name}: {occ.mean():.0%} obstacle, start {start}, goal {goal}")


if __name__ == "__main__":
    main()
