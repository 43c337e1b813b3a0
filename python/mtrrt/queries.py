"""Many queries on one map: from a CSV with a header (start_x, start_y, start_theta,
goal_x, goal_y, and optionally seed), from a MovingAI .scen (its cell centres in world
coordinates; start heading 0; seed = the line's index), or drawn at random."""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mtrrt.maps import MapData, MapError, load_scen, scenario_to_world
from mtrrt.planner import Planner
from mtrrt.problem import Problem

CSV_COLUMNS = ("start_x", "start_y", "start_theta", "goal_x", "goal_y")


@dataclass(frozen=True)
class Queries:
    starts: list[tuple[float, float, float]]
    goals: list[tuple[float, float]]
    seeds: list[int]


def load_queries(path: str | os.PathLike[str], map: MapData, bucket: int | None = None) -> Queries:
    """The queries of `path` (.csv or .scen) on `map`; a .scen may be cut to one `bucket`."""
    p = Path(path)
    if not p.is_file():
        raise MapError(f"queries: no such file: {p}")
    if p.suffix.lower() == ".scen":
        return _scen(p, map, bucket)
    if bucket is not None:
        raise MapError(f"bucket applies to a MovingAI .scen file, got {p}")
    if p.suffix.lower() != ".csv":
        raise MapError(f"queries must be a .csv or a MovingAI .scen file, got {p}")
    return _csv(p)


def _scen(p: Path, map: MapData, bucket: int | None) -> Queries:
    scenarios = [s for s in load_scen(p) if bucket is None or s.bucket == bucket]
    if not scenarios:
        raise MapError(f"no scenario in bucket {bucket} in {p}")
    starts, goals = [], []
    for s in scenarios:
        (sx, sy), goal = scenario_to_world(s, map)
        starts.append((sx, sy, 0.0))
        goals.append(goal)
    return Queries(starts, goals, list(range(len(starts))))


def _csv(p: Path) -> Queries:
    with p.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise MapError(f"{p} needs the columns {', '.join(CSV_COLUMNS)} (and optionally seed); missing {missing}")
        starts, goals, seeds = [], [], []
        for line, row in enumerate(reader, start=2):
            try:
                values = [float(row[c]) for c in CSV_COLUMNS]
                seed = int(row["seed"]) if row.get("seed") not in (None, "") else line - 2
            except (TypeError, ValueError):
                raise MapError(f"line {line} of {p} has a non-numeric field: {row}") from None
            if not all(math.isfinite(v) for v in values) or seed < 0:
                raise MapError(f"line {line} of {p} must hold finite numbers and a seed >= 0: {row}")
            starts.append((values[0], values[1], values[2]))
            goals.append((values[3], values[4]))
            seeds.append(seed)
    if not starts:
        raise MapError(f"{p} holds no query")
    return Queries(starts, goals, seeds)


def random_queries(problem: Problem, n: int, seed: int = 0, min_distance: float = 0.0) -> Queries:
    """`n` queries drawn uniformly over `problem`'s map (headings too), each at least
    `min_distance` from start to goal and accepted by the core's checks of a start and a
    goal (the robot fits at both); seeds 0..n-1. The same `seed` draws the same queries."""
    probe = Planner(problem, planner="rrt", max_iterations=1)
    x0, y0, x1, y1 = problem.map.bounds
    rng = np.random.default_rng(seed)
    starts: list[tuple[float, float, float]] = []
    goals: list[tuple[float, float]] = []
    while len(starts) < n:
        sx, gx = rng.uniform(x0, x1, 2)
        sy, gy = rng.uniform(y0, y1, 2)
        start, goal = (float(sx), float(sy), float(rng.uniform(-np.pi, np.pi))), (float(gx), float(gy))
        if math.hypot(sx - gx, sy - gy) < min_distance:
            continue
        try:
            probe.plan(start, goal, keep_trees=False)
        except ValueError:
            continue
        starts.append(start)
        goals.append(goal)
    return Queries(starts, goals, list(range(n)))
