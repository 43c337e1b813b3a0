"""Queries per second of `Planner.plan_many` on 1 and 2 threads, and what each query costs
beyond its solve, on one map: N random queries (`mtrrt.queries.random_queries`) or those
of a query file (.csv or MovingAI .scen), under an iteration budget, so that runs are
identical whatever the thread count.

    python benches/scripts/many.py maps/hard/warehouse.problem.yaml --queries 1000 --rounds 5
    python benches/scripts/many.py ../shared/maps/movingai/Berlin_0_512.map \\
        --file ../shared/maps/movingai/Berlin_0_512.map.scen --radius 0.4 --rounds 5

Each round times workers=1 and workers=2 back to back, in alternating order (the
machine's speed drifts), then `Planner.plan` one query at a time. Overhead per query =
(wall time - the queries' own elapsed_s) / N. Prints every round and the medians.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time

import numpy as np

import mtrrt
from mtrrt.queries import load_queries, random_queries


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problem", help="a problem file or map")
    ap.add_argument("--planner", default="mt-rrt")
    ap.add_argument("--queries", type=int, default=1000, help="random queries (without --file)")
    ap.add_argument("--file", help="a .csv or MovingAI .scen of queries instead")
    ap.add_argument("--radius", type=float, help="a disk robot of this radius")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--max-iterations", type=int, default=5000)
    args = ap.parse_args()
    problem = mtrrt.load_problem(args.problem)
    if args.radius is not None:
        robot = dataclasses.replace(problem.robot, footprint=mtrrt.Footprint.disk(args.radius))
        problem = problem.replace(robot=robot)
    queries = load_queries(args.file, problem.map) if args.file else random_queries(problem, args.queries, seed=0)
    starts, goals, seeds = queries.starts, queries.goals, queries.seeds
    n = len(starts)
    planner = mtrrt.Planner(problem, planner=args.planner, max_iterations=args.max_iterations, time_limit=600.0)
    qps: dict[int, list[float]] = {1: [], 2: []}
    over: dict[str, list[float]] = {"plan_many": [], "plan": []}
    for k in range(args.rounds):
        runs = {}
        for w in (1, 2) if k % 2 == 0 else (2, 1):
            began = time.perf_counter()
            runs[w] = planner.plan_many(starts, goals, seeds, workers=w)
            wall = time.perf_counter() - began
            qps[w].append(n / wall)
            if w == 1:
                over["plan_many"].append((wall - sum(r.stats.elapsed_s for r in runs[w])) / n)
        same = all(np.array_equal(a.path, b.path) for a, b in zip(runs[1], runs[2], strict=True))
        began = time.perf_counter()
        singles = [planner.plan(s, g, seed, keep_trees=False) for s, g, seed in zip(starts, goals, seeds, strict=True)]
        wall = time.perf_counter() - began
        over["plan"].append((wall - sum(r.stats.elapsed_s for r in singles)) / n)
        solved = sum(r.solved for r in runs[1])
        print(
            f"round {k + 1}: 1 thread {qps[1][-1]:.1f} q/s, 2 threads {qps[2][-1]:.1f} q/s "
            f"(x{qps[2][-1] / qps[1][-1]:.2f}), identical {same}, solved {solved}/{n}; overhead per query: "
            f"plan_many {over['plan_many'][-1] * 1e6:.1f} us, plan {over['plan'][-1] * 1e6:.1f} us"
        )
    ratio = statistics.median(b / a for a, b in zip(qps[1], qps[2], strict=True))
    many_us, plan_us = (statistics.median(over[k]) * 1e6 for k in ("plan_many", "plan"))
    print(
        f"median of {args.rounds} rounds, {n} queries: 2 threads / 1 thread = {ratio:.2f}x; "
        f"overhead per query: plan_many {many_us:.1f} us, plan {plan_us:.1f} us"
    )


if __name__ == "__main__":
    main()
