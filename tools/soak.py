"""Generated planning cases at scale: every planner, the bundled maps (raster, vector and
MovingAI), random footprints, full start states, goals with tolerances, and parameters
drawn from their whole documented ranges. Each call's wall time is measured against its
time limit, and every solved path is re-checked by tests/checker.py.

    python tools/soak.py --cases 100000                 # the documented soak (< 1 hour)
    python tools/soak.py --cases 1000 --max-overshoot 0.5   # CI: exit 1 past the bound
    python tools/soak.py --cases 100000 --write-docs    # the table in docs/RELIABILITY.md

Case k is drawn from seed k alone, so a failing case is re-run with `--first k --cases 1`.
Worlds are built once per map before the cases run (their build is measured apart).
Exit status 1 when any case panicked, raised an unexpected exception, returned an invalid
path, or (with --max-overshoot) overran its time limit by more than that many seconds.
"""

from __future__ import annotations

import argparse
import functools
import math
import re
import resource
import sys
import time
from collections import defaultdict
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

import mtrrt
from mtrrt import _core
from mtrrt.planning import native_robot, native_world

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from checker import check_path  # noqa: E402  (the independent checker lives with the tests)

PROBLEMS = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "maps").rglob("*.problem.yaml"))
PLANNERS = mtrrt.PLANNERS
RANGE = re.compile(r"a (whole )?number in ([\[(])([^,]+), ([^\])]+)[\])]")
# The time limits drawn, log-uniform: short, so that 10^5 cases fit in an hour.
TIME_LIMITS = (0.005, 0.1)
# The share of parameters drawn away from their defaults in a case.
DRAWN_SHARE = 0.3
DOCS = ROOT / "docs" / "RELIABILITY.md"


@dataclass(frozen=True)
class Outcome:
    case: int
    planner: str
    problem: str
    kind: str  # solved | unsolved | refused | invalid | panic | unexpected
    time_limit: float
    wall_s: float
    detail: str = ""


def draw_value(rng: np.random.Generator, spec: str, default: Any) -> Any:
    """A value from a parameter's documented range (`mtrrt params`), log-uniform over
    wide numeric ranges."""
    if spec.startswith("one of "):
        return str(rng.choice(spec[len("one of ") :].split(", ")))
    m = RANGE.fullmatch(spec)
    if m is None:
        return default
    whole, lo, hi = m.group(1) is not None, float(m.group(3)), float(m.group(4))
    lo = max(lo, 1e-9) if m.group(2) == "(" else lo
    if hi / max(lo, 1e-9) > 100:
        x = math.exp(rng.uniform(math.log(max(lo, 1e-3)), math.log(hi)))
        x = lo if rng.random() < 0.05 else x
    else:
        x = rng.uniform(lo, hi)
    return int(min(max(round(x), lo), hi)) if whole else float(min(max(x, lo), hi))


@functools.cache
def planner_params(planner: str) -> list[tuple[str, str, Any, Any, str]]:
    """`planner`'s parameters as `mtrrt params` lists them (read once, not per case)."""
    return next(p["params"] for p in mtrrt.planner_info() if p["name"] == planner)


def draw_params(rng: np.random.Generator, planner: str) -> dict[str, Any]:
    params: dict[str, Any] = {}
    for name, _doc, default, _paper, spec in planner_params(planner):
        if name not in ("time_limit", "max_iterations") and rng.random() < DRAWN_SHARE:
            params[name] = draw_value(rng, spec, default)
    params["time_limit"] = float(math.exp(rng.uniform(*np.log(TIME_LIMITS))))
    return params


def draw_robot(rng: np.random.Generator, base: mtrrt.Robot) -> mtrrt.Robot:
    """The problem's robot with another footprint (disk, box or polygon, at times off the
    reference point) and limits scaled, v_min sometimes below zero or above it."""
    size = native_robot(base).bounding_radius * float(rng.uniform(0.3, 1.5))
    kind = rng.integers(3)
    if kind == 0:
        footprint = mtrrt.Footprint.disk(size)
    elif kind == 1:
        footprint = mtrrt.Footprint.rectangle(2 * size, size * float(rng.uniform(0.3, 1.0)))
    else:
        angles = np.sort(rng.uniform(0, 2 * np.pi, int(rng.integers(3, 9))))
        shift = rng.uniform(-0.5, 0.5, 2) * size
        corners = [(size * math.cos(a) + shift[0], size * math.sin(a) + shift[1]) for a in angles]
        try:
            footprint = mtrrt.Footprint.polygon(corners)
        except ValueError:
            footprint = mtrrt.Footprint.disk(size)
    v_max = base.v_max * float(rng.uniform(0.5, 2.0))
    v_min = {0: 0.0, 1: -0.5 * v_max, 2: 0.1 * v_max}[int(rng.integers(3))]
    return replace(base, footprint=footprint, v_min=v_min, v_max=v_max, omega_max=base.omega_max * rng.uniform(0.5, 2))


def free_pose(rng: np.random.Generator, world: _core.World, robot: _core.Robot, bounds: Any) -> tuple[float, ...]:
    x0, y0, x1, y1 = bounds
    for _ in range(200):
        pose = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)), float(rng.uniform(-np.pi, np.pi)))
        if world.state_valid(robot, *pose):
            return pose
    return pose  # the core refuses it, which the soak counts as a refusal


def draw_case(k: int, problems: dict[str, mtrrt.Problem]) -> tuple[str, str, mtrrt.Problem, dict[str, Any]]:
    rng = np.random.default_rng(k)
    name = PROBLEMS[int(rng.integers(len(PROBLEMS)))]
    planner = PLANNERS[int(rng.integers(len(PLANNERS)))]
    base = problems[name]
    robot = draw_robot(rng, base.robot) if rng.random() < 0.7 else base.robot
    world, native = native_world(base.map), native_robot(robot)
    x, y, theta = free_pose(rng, world, native, base.map.bounds)
    start: tuple[float, ...] = (x, y, theta)
    if rng.random() < 0.5:
        start = (x, y, theta, float(np.clip(rng.uniform(-1, 1) * robot.v_max, robot.v_min, robot.v_max)), 0.0)
    gx, gy, gtheta = free_pose(rng, world, native, base.map.bounds)
    assert base.goal is not None
    heading = rng.random() < 0.3
    goal = mtrrt.Goal(
        gx,
        gy,
        radius=base.goal.radius * float(rng.uniform(0.5, 2.0)),
        heading=gtheta if heading else None,
        heading_tolerance=float(rng.uniform(0.1, np.pi)) if heading else None,
        speed_tolerance=float(rng.uniform(0.0, robot.v_max)) if rng.random() < 0.4 else None,
        turn_rate_tolerance=float(rng.uniform(0.0, robot.omega_max)) if rng.random() < 0.2 else None,
    )
    return name, planner, base.replace(robot=robot, start=start, goal=goal), draw_params(rng, planner)


def run_case(k: int, problems: dict[str, mtrrt.Problem]) -> Outcome:
    try:
        name, planner, problem, params = draw_case(k, problems)
    except ValueError as exc:  # a drawn robot or goal the library refuses
        return Outcome(k, "-", "-", "refused", 0.0, 0.0, str(exc)[:200])
    limit = params["time_limit"]
    began = time.perf_counter()
    try:
        result = mtrrt.plan(problem, planner, seed=k, keep_trees=False, **params)
    except _core.InternalError as exc:
        return Outcome(k, planner, name, "panic", limit, time.perf_counter() - began, str(exc)[:300])
    except ValueError as exc:
        return Outcome(k, planner, name, "refused", limit, time.perf_counter() - began, str(exc)[:200])
    except Exception as exc:  # noqa: BLE001  (anything else is a defect the soak reports)
        return Outcome(k, planner, name, "unexpected", limit, time.perf_counter() - began, repr(exc)[:300])
    wall = time.perf_counter() - began
    if not result.solved:
        return Outcome(k, planner, name, "unsolved", limit, wall)
    problems_found = check_path(problem.map, problem.robot, result.path, result.controls, problem.start, problem.goal)
    if problems_found:
        return Outcome(k, planner, name, "invalid", limit, wall, "; ".join(problems_found)[:300])
    return Outcome(k, planner, name, "solved", limit, wall)


def worker(first: int, count: int, stride: int, offset: int) -> tuple[list[Outcome], int, float]:
    """Cases first+offset, first+offset+stride, ... of `count`; with this process's peak
    RSS (KB) and the time its worlds took to build."""
    problems = {name: mtrrt.load_problem(ROOT / name) for name in PROBLEMS}
    began = time.perf_counter()
    for p in problems.values():
        native_world(p.map)
    build_s = time.perf_counter() - began
    out = [run_case(k, problems) for k in range(first + offset, first + count, stride)]
    return out, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, build_s


def summary(outcomes: list[Outcome], rss_kb: list[int], build_s: float, elapsed: float) -> str:
    kinds: defaultdict[str, int] = defaultdict(int)
    for o in outcomes:
        kinds[o.kind] += 1
    lines = [
        f"{len(outcomes)} cases in {elapsed / 60:.1f} min: {kinds['solved']} solved and verified, "
        f"{kinds['unsolved']} unsolved within their budgets, {kinds['refused']} refused with an error, "
        f"{kinds['invalid']} invalid paths, {kinds['panic']} panics, {kinds['unexpected']} unexpected "
        f"exceptions. Peak RSS per worker {max(rss_kb) / 1024:.0f} MB; worlds built in {build_s:.1f} s.",
        "",
        "| planner | cases | solved | overshoot p50 (ms) | p99 (ms) | p99.9 (ms) | max (ms) |",
        "|---|--:|--:|--:|--:|--:|--:|",
    ]
    for planner in PLANNERS:
        rows = [o for o in outcomes if o.planner == planner and o.kind in ("solved", "unsolved")]
        over = np.array([o.wall_s - o.time_limit for o in rows]) * 1e3
        if len(over) == 0:
            continue
        q = np.percentile(over, [50, 99, 99.9])
        solved = sum(o.kind == "solved" for o in rows)
        lines.append(
            f"| {planner} | {len(rows)} | {solved} | {q[0]:.1f} | {q[1]:.1f} | {q[2]:.1f} | {over.max():.1f} |"
        )
    return "\n".join(lines)


def write_docs(table: str, command: str) -> None:
    text = DOCS.read_text(encoding="utf-8")
    block = f"<!-- soak: {command} -->\n{table}\n<!-- /soak -->"
    text, n = re.subn(r"<!-- soak:.*?<!-- /soak -->", block, text, flags=re.S)
    if n != 1:
        raise SystemExit(f"{DOCS} needs one <!-- soak: ... --> ... <!-- /soak --> block")
    DOCS.write_text(text, encoding="utf-8")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--first", type=int, default=0, help="the first case's seed")
    # One worker per idle core: a worker preempted by another process overshoots by the
    # scheduler's slices (~100 ms on a busy 2-core machine), which is not the budget's doing.
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--max-overshoot", type=float, help="exit 1 when a call overruns its limit by more (s)")
    ap.add_argument("--write-docs", action="store_true", help="replace the soak table in docs/RELIABILITY.md")
    args = ap.parse_args()
    began = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        jobs = [pool.submit(worker, args.first, args.cases, args.workers, w) for w in range(args.workers)]
        parts = [j.result() for j in jobs]
    outcomes = sorted((o for part in parts for o in part[0]), key=lambda o: o.case)
    table = summary(outcomes, [p[1] for p in parts], max(p[2] for p in parts), time.perf_counter() - began)
    print(table)
    bad = [o for o in outcomes if o.kind in ("invalid", "panic", "unexpected")]
    if args.max_overshoot is not None:
        bad += [
            o for o in outcomes if o.kind in ("solved", "unsolved") and o.wall_s - o.time_limit > args.max_overshoot
        ]
    timed = [o for o in outcomes if o.kind in ("solved", "unsolved")]
    worst = sorted(timed, key=lambda o: o.time_limit - o.wall_s)[:3]
    print("largest overshoots: " + ", ".join(f"case {o.case} {o.wall_s - o.time_limit:+.3f} s" for o in worst))
    for o in bad[:20]:
        took = f"{o.wall_s:.3f} s for {o.time_limit:.3f} s"
        print(f"case {o.case} ({o.planner} on {o.problem}): {o.kind}, {took}. {o.detail}")
    if args.write_docs:
        write_docs(table, f"python tools/soak.py --cases {args.cases}")
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())
