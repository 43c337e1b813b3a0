"""Queries per second of `Planner.plan_many` on 1 and 2 threads, and what each query costs
beyond its solve: N random queries (start and goal accepted by the core's checks) on one
map, under an iteration budget, so that runs are identical whatever the thread count.

    python benches/scripts/many.py maps/hard/warehouse.problem.yaml --queries 1000 --rounds 3

Each round times workers=1 and workers=2 back to back (the machine's speed drifts), then
`Planner.plan` one query at a time. Overhead per query = (wall time - the queries' own
elapsed_s) / N. Prints the median over rounds.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import mtrrt


def random_queries(
    problem: mtrrt.Problem, n: int, seed: int
) -> tuple[list[tuple[float, ...]], list[tuple[float, float]]]:
    probe = mtrrt.Planner(problem, planner="rrt", max_iterations=1)
    x0, y0, x1, y1 = problem.map.bounds
    rng = np.random.default_rng(seed)
    starts: list[tuple[float, ...]] = []
    goals: list[tuple[float, float]] = []
    while len(starts) < n:
        s = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)), float(rng.uniform(-np.pi, np.pi)))
        g = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        try:
            probe.plan(s, g, keep_trees=False)
        except ValueError:
            continue
        starts.append(s)
        goals.append(g)
    return starts, goals


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problem")
    ap.add_argument("--planner", default="mt-rrt")
    ap.add_argument("--queries", type=int, default=1000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--max-iterations", type=int, default=5000)
    args = ap.parse_args()
    problem = mtrrt.load_problem(args.problem)
    starts, goals = random_queries(problem, args.queries, seed=0)
    planner = mtrrt.Planner(problem, planner=args.planner, max_iterations=args.max_iterations, time_limit=600.0)
    seeds = list(range(len(starts)))
    qps: dict[str, list[float]] = {"1": [], "2": [], "plan": []}
    over: dict[str, list[float]] = {"1": [], "plan": []}
    for _ in range(args.rounds):
        runs = {}
        for w in (1, 2):
            began = time.perf_counter()
            runs[w] = planner.plan_many(starts, goals, seeds, workers=w)
            wall = time.perf_counter() - began
            qps[str(w)].append(len(starts) / wall)
            if w == 1:
                over["1"].append((wall - sum(r.stats.elapsed_s for r in runs[w])) / len(starts))
        same = all(np.array_equal(a.path, b.path) for a, b in zip(runs[1], runs[2], strict=True))
        began = time.perf_counter()
        singles = [planner.plan(s, g, seed, keep_trees=False) for s, g, seed in zip(starts, goals, seeds, strict=True)]
        wall = time.perf_counter() - began
        qps["plan"].append(len(starts) / wall)
        over["plan"].append((wall - sum(r.stats.elapsed_s for r in singles)) / len(starts))
        solved = sum(r.solved for r in runs[1])
        print(
            f"round: 1 thread {qps['1'][-1]:.1f} q/s, 2 threads {qps['2'][-1]:.1f} q/s "
            f"(x{qps['2'][-1] / qps['1'][-1]:.2f}), identical {same}, solved {solved}/{len(starts)}; "
            f"overhead per query: plan_many {over['1'][-1] * 1e6:.1f} us, plan {over['plan'][-1] * 1e6:.1f} us"
        )
    ratio = statistics.median(b / a for a, b in zip(qps["1"], qps["2"], strict=True))
    print(
        f"median: 2 threads / 1 thread = {ratio:.2f}x; overhead per query: plan_many "
        f"{statistics.median(over['1']) * 1e6:.1f} us, plan {statistics.median(over['plan']) * 1e6:.1f} us"
    )


if __name__ == "__main__":
    main()
