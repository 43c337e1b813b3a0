"""Median time to first solution per planner and problem over N seeds (quick sweeps).

python benches/scripts/medians.py maps/room.png maps/maze.png --planners rrt mt-rrt --seeds 20
python benches/scripts/medians.py maps/maze.png --planners mt-rrt --param mt-rrt:guidance=gmm
"""

from __future__ import annotations

import argparse
import statistics
from typing import Any

import mtrrt


def _value(raw: str) -> Any:
    for cast in (int, float):
        try:
            return cast(raw)
        except ValueError:
            pass
    return raw


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+")
    ap.add_argument("--planners", nargs="+", default=list(mtrrt.PLANNERS))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--time-limit", type=float, default=5.0)
    ap.add_argument("--param", action="append", default=[], help="[PLANNER[,PLANNER...]:]NAME=VALUE")
    args = ap.parse_args()
    for path in args.problems:
        problem = mtrrt.load_problem(path)
        for planner in args.planners:
            params: dict[str, Any] = {"time_limit": args.time_limit, "max_iterations": 10**9}
            for p in args.param:
                scope, _, kv = p.rpartition(":")
                if scope and planner not in scope.split(","):
                    continue
                k, _, v = kv.partition("=")
                params[k] = _value(v)
            times, solved, invalid, ext = [], 0, [], []
            for seed in range(args.seeds):
                r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, **params)
                times.append(r.time_s if r.solved else float("inf"))
                solved += r.solved
                invalid.append(r.stats.rooted_invalid)
                ext.append(r.stats.extend_calls)
            med = statistics.median(times)
            print(
                f"{path:40s} {planner:8s} solved {solved:3d}/{args.seeds}  median {med * 1e3:9.1f} ms  "
                f"rooted invalid {statistics.median(invalid):8.0f}  extends {statistics.median(ext):8.0f}",
                flush=True,
            )


if __name__ == "__main__":
    main()
