"""Export an mtrrt problem for the C++ OMPL driver (benches/ompl_cpp/driver.cpp).

    python benches/ompl_cpp/export.py PROBLEM_OR_MAP OUT_DIR

writes OUT_DIR/grid.pgm (8-bit P5, 0 = obstacle, 255 = free, row 0 = the top line) and
OUT_DIR/problem.txt (one `key value...` a line, see `HEADER_KEYS`). A raster map is exported
at its own resolution; the driver refines it `subdivide` times (chosen here so that a fine
cell is at most a third of the robot radius). A vector scene is rasterised at a quarter of
the robot radius, conservatively: a cell is an obstacle when its closed square meets a shape.

A car (`model: bicycle`) adds `CAR_KEYS`: the model, its steering and its footprint polygon
(`x0 y0 x1 y1 ...`, body frame about the rear axle); `disk_radius` is `none`. Its fine cell is
at most a sixteenth of the footprint's narrower side (a vector scene: the largest 1, 2 or 5
times a power of ten that is, so the scenes' decimal coordinates fall on cell edges).

The problem file is read here, not with mtrrt.load_problem, so the full-state fields the
planners are gaining (`start: [x, y, theta, v, omega]`, `goal_speed_tolerance`,
`goal_turn_rate_tolerance`) export already. The footprint must be a disk (OMPL comparisons
use the `-disk` variants of problems whose robot is a box); a car's may be any convex polygon.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mtrrt.maps import MapData, load_map
from mtrrt.problem import DEFAULT_GOAL_RADIUS, Robot

HEADER_KEYS = (
    "name",
    "source",
    "grid",
    "resolution",
    "origin",
    "subdivide",
    "start",
    "goal",
    "goal_radius",
    "goal_heading",
    "goal_heading_tolerance",
    "goal_speed_tolerance",
    "goal_turn_rate_tolerance",
    "disk_radius",
    "v_min",
    "v_max",
    "omega_max",
    "a_v",
    "a_omega",
    "dt",
)
CAR_KEYS = ("model", "wheelbase", "steer_max", "steer_rate", "footprint")


def problem_path(path: Path) -> Path:
    """The problem file for `path`: itself, or STEM.problem.yaml beside a map."""
    if path.name.endswith((".problem.yaml", ".problem.yml")):
        return path
    beside = path.with_name(path.name[: len(path.name) - len(path.suffix)] + ".problem.yaml")
    if beside.exists():
        return beside
    raise SystemExit(f"{path}: not a problem file and no {beside.name} beside it")


def read_problem(path: Path) -> tuple[dict[str, Any], MapData, Robot]:
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict) or not isinstance(data.get("map"), str):
        raise SystemExit(f"{path}: a problem file needs `map:`")
    map_path = Path(data["map"])
    map_data = load_map(map_path if map_path.is_absolute() else path.parent / map_path)
    robot = Robot.from_dict(data.get("robot", {}))
    return data, map_data, robot


def rasterise(map_data: MapData, cell: float) -> np.ndarray:
    """Occupancy (row 0 = top) of a vector scene on cells of size `cell`; conservative."""
    xmin, ymin, xmax, ymax = map_data.bounds
    cols, rows = math.ceil((xmax - xmin) / cell - 1e-9), math.ceil((ymax - ymin) / cell - 1e-9)
    x0 = xmin + np.arange(cols) * cell  # left edges
    y0 = ymin + np.arange(rows) * cell  # bottom edges, row counted from the bottom
    lx, ly = x0[None, :], y0[:, None]
    hx, hy = lx + cell, ly + cell
    # The last column and row may stick out of the bounds: a cell holding outside points is blocked.
    occ = (hx > xmax + 1e-12) | (hy > ymax + 1e-12)
    for x_lo, y_lo, x_hi, y_hi in map_data.rectangles:
        occ |= (lx <= x_hi) & (hx >= x_lo) & (ly <= y_hi) & (hy >= y_lo)
    for cx, cy, r in map_data.circles:
        dx = np.maximum(np.maximum(lx - cx, cx - hx), 0.0)
        dy = np.maximum(np.maximum(ly - cy, cy - hy), 0.0)
        occ |= dx * dx + dy * dy <= r * r
    for poly in map_data.polygons:
        hit = (lx <= poly[:, 0].max()) & (hx >= poly[:, 0].min()) & (ly <= poly[:, 1].max()) & (hy >= poly[:, 1].min())
        edges = np.roll(poly, -1, axis=0) - poly
        for (px, py), (ex, ey) in zip(poly, edges, strict=True):
            nx, ny = ey, -ex  # outward normal of a counter-clockwise polygon
            # The square's corner least far along the normal; separated if it is beyond the edge.
            low = np.minimum(lx * nx, hx * nx) + np.minimum(ly * ny, hy * ny)
            hit &= low <= px * nx + py * ny
        occ |= hit
    return occ[::-1]  # row 0 = the top line


def _num(x: float | None) -> str:
    return "none" if x is None else repr(float(x))


def car_vertices(robot: Robot) -> list[tuple[float, float]]:
    """The car's footprint polygon in the body frame (a centred rectangle's corners too)."""
    fp = robot.footprint
    if fp.kind == "polygon" and fp.vertices:
        return [(float(x), float(y)) for x, y in fp.vertices]
    if fp.kind == "rectangle" and fp.length is not None and fp.width is not None:
        a, b = 0.5 * fp.length, 0.5 * fp.width
        return [(-a, -b), (a, -b), (a, b), (-a, b)]
    raise SystemExit(f"the OMPL driver models a car with a polygon or rectangle footprint, not a {fp.kind}")


def nice_floor(x: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is at most x."""
    k = math.floor(math.log10(x))
    return max(m * 10.0**k for m in (1, 2, 5) if m * 10.0**k <= x * (1 + 1e-12))


def car_fine_cell(vertices: list[tuple[float, float]]) -> float:
    """The largest fine cell for a car: a sixteenth of its footprint's narrower side."""
    xs, ys = [v[0] for v in vertices], [v[1] for v in vertices]
    return min(max(xs) - min(xs), max(ys) - min(ys)) / 16


def export(path: Path, out: Path) -> Path:
    """Write the export of problem `path` (or of a map with a problem beside it) into `out`."""
    path = problem_path(path)
    data, map_data, robot = read_problem(path)
    car = robot.model == "bicycle"
    if car:
        vertices = car_vertices(robot)
        fine = car_fine_cell(vertices)
        if map_data.occupancy is not None:
            occ, resolution = map_data.occupancy, map_data.resolution
            subdivide = max(1, math.ceil(resolution / fine - 1e-9))
        else:
            resolution = nice_floor(fine)
            occ, subdivide = rasterise(map_data, resolution), 1
    elif robot.footprint.kind != "disk" or robot.footprint.radius is None:
        raise SystemExit(f"{path}: the OMPL driver models a disk robot, this one is a {robot.footprint.kind}")
    else:
        radius = float(robot.footprint.radius)
        if map_data.occupancy is not None:
            occ, resolution = map_data.occupancy, map_data.resolution
            subdivide = max(1, math.ceil(3 * resolution / radius - 1e-9))
        else:
            resolution = radius / 4
            occ, subdivide = rasterise(map_data, resolution), 1
    start = [float(v) for v in data["start"]]
    if len(start) == 3:
        start += [0.0, 0.0]
    if len(start) != 5:
        raise SystemExit(f"{path}: start must have 3 or 5 numbers, got {data['start']!r}")
    goal = [float(v) for v in data["goal"]]
    out.mkdir(parents=True, exist_ok=True)
    rows, cols = occ.shape
    pixels = np.where(occ, 0, 255).astype(np.uint8)
    (out / "grid.pgm").write_bytes(f"P5\n{cols} {rows}\n255\n".encode() + pixels.tobytes())
    values: dict[str, str] = {
        "name": path.name.removesuffix(".problem.yaml"),
        "source": str(path),
        "grid": "grid.pgm",
        "resolution": repr(float(resolution)),
        "origin": f"{map_data.origin[0]!r} {map_data.origin[1]!r}",
        "subdivide": str(subdivide),
        "start": " ".join(repr(v) for v in start),
        "goal": " ".join(repr(v) for v in goal),
        "goal_radius": _num(data.get("goal_radius", DEFAULT_GOAL_RADIUS)),
        "goal_heading": _num(data.get("goal_heading")),
        "goal_heading_tolerance": _num(data.get("goal_heading_tolerance")),
        "goal_speed_tolerance": _num(data.get("goal_speed_tolerance")),
        "goal_turn_rate_tolerance": _num(data.get("goal_turn_rate_tolerance")),
        "disk_radius": "none" if car else repr(radius),
        **{k: repr(float(getattr(robot, k))) for k in ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")},
    }
    keys: tuple[str, ...] = HEADER_KEYS
    if car:
        values["model"] = "bicycle"
        values.update({k: repr(float(getattr(robot, k))) for k in ("wheelbase", "steer_max", "steer_rate")})
        values["footprint"] = " ".join(f"{x!r} {y!r}" for x, y in vertices)
        keys = HEADER_KEYS + CAR_KEYS
    if values["goal_heading"] != "none" and values["goal_heading_tolerance"] == "none":
        raise SystemExit(f"{path}: goal_heading needs goal_heading_tolerance")
    header = out / "problem.txt"
    header.write_text("".join(f"{k} {values[k]}\n" for k in keys), encoding="utf-8")
    return header


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("problem", type=Path, help="a problem file, or a map with STEM.problem.yaml beside it")
    parser.add_argument("out", type=Path, help="directory to write grid.pgm and problem.txt into")
    args = parser.parse_args(argv)
    print(export(args.problem, args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
