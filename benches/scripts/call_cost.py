"""What one `mtrrt.plan` call costs beyond the core's own solve time, stage by stage, on a
bundled map; and the same for a reused `mtrrt.Planner` (`plan`, and `plan_many` per query).

    python benches/scripts/call_cost.py maps/maze.problem.yaml --calls 2000

Each stage is timed alone, `--calls` times, and its median printed in microseconds. The
solve runs under a one-iteration budget, so that the stages are not hidden in its noise;
"beyond solve" is the wall time of a call less its `stats.elapsed_s`.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable
from typing import Any

import mtrrt
from mtrrt import _core
from mtrrt.planning import _build_world, native_robot, planner_section, result_of


def median_us(stage: Callable[[], Any], calls: int) -> float:
    times = []
    for _ in range(calls):
        began = time.perf_counter()
        stage()
        times.append(time.perf_counter() - began)
    return statistics.median(times) * 1e6


def beyond_solve_us(call: Callable[[], Any], calls: int) -> float:
    """Median of (wall time - elapsed_s) over `calls` calls of `call` (returning a Result)."""
    times = []
    for _ in range(calls):
        began = time.perf_counter()
        result = call()
        times.append(time.perf_counter() - began - result.stats.elapsed_s)
    return statistics.median(times) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problem")
    ap.add_argument("--planner", default="mt-rrt")
    ap.add_argument("--calls", type=int, default=2000)
    args = ap.parse_args()
    problem = mtrrt.load_problem(args.problem)
    start, goal = problem.start, problem.goal
    assert start is not None and goal is not None, "the problem must set a start and a goal"
    budget: dict[str, float | int | str] = {"max_iterations": 1}
    n, name = args.calls, args.planner
    params = {**planner_section(problem.params, name), **budget}
    world, robot, region = mtrrt.planning.native_world(problem.map), native_robot(problem.robot), goal.native()
    raw = _core.plan(world, robot, start, region, name, 0, params, keep_trees=False)
    rows = [
        ("load_problem (file, once per map)", median_us(lambda: mtrrt.load_problem(args.problem), max(n // 100, 5))),
        ("world: box index and clearance field (once per map)", median_us(lambda: _build_world(problem.map), 20)),
        ("robot: native footprint", median_us(lambda: native_robot(problem.robot), n)),
        ("goal: native region", median_us(goal.native, n)),
        ("parameters: parse and check", median_us(lambda: _core.check_parameters(name, params), n)),
        ("result: typed Result from the outcome", median_us(lambda: result_of(raw, name, 0, params, "default"), n)),
    ]
    core_call = median_us(lambda: _core.plan(world, robot, start, region, name, 0, params), n)
    solve = statistics.median(
        _core.plan(world, robot, start, region, name, 0, params).stats["elapsed_s"] for _ in range(n)
    )
    rows.append(("native call beyond solve: checks, conversion", core_call - solve * 1e6))
    planner = mtrrt.Planner(problem, planner=name, max_iterations=1)
    xy = (goal.x, goal.y)
    totals = [
        ("mtrrt.plan", beyond_solve_us(lambda: mtrrt.plan(problem, name, keep_trees=False, max_iterations=1), n)),
        ("Planner.plan", beyond_solve_us(lambda: planner.plan(start, xy, keep_trees=False), n)),
    ]
    batch = 200
    many = []
    for _ in range(max(n // batch, 3)):
        began = time.perf_counter()
        results = planner.plan_many([start] * batch, [xy] * batch)
        many.append((time.perf_counter() - began - sum(r.stats.elapsed_s for r in results)) / batch)
    totals.append(("Planner.plan_many, per query", statistics.median(many) * 1e6))
    print(f"{args.problem}, {name}, one-iteration solve: {solve * 1e6:.1f} us (median)")
    for name, us in rows:
        print(f"  {name:<55} {us:9.1f} us")
    print("beyond the solve, whole call:")
    for name, us in totals:
        print(f"  {name:<55} {us:9.1f} us")


if __name__ == "__main__":
    main()
