"""Anytime improvement: the duration of the first solution, of the best path by each
budget, and the final length, each over its problem's lower bound (`mtrrt.bounds`), per
problem and planner (medians over the solved seeds). Every planner but SST runs with
`anytime="on"` (SST is anytime by itself); one run per seed with the largest budget gives
every column, read from its `cost_history`:

    python benches/scripts/improvement.py maps/dynamics/{bugtrap,door,kinked,parking}.problem.yaml
    python benches/scripts/improvement.py maps/maze.png --budgets 1 --objective length --seeds 3
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import mtrrt
from mtrrt.bounds import bounds


def best_by(history: np.ndarray, t: float) -> float:
    """The best cost recorded by time `t` (NaN before the first solution)."""
    costs = history[history[:, 0] <= t, 1]
    return float(costs.min()) if len(costs) else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+")
    ap.add_argument("--planners", nargs="+", default=list(mtrrt.PLANNERS))
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--budgets", type=float, nargs="+", default=[1.0, 5.0], help="time budgets to report (s)")
    ap.add_argument("--objective", choices=("duration", "length"), default="duration")
    args = ap.parse_args()
    budgets = sorted(args.budgets)
    cost = "duration" if args.objective == "duration" else "length"
    print(f"Improved for {args.objective}; each figure a median over the solved seeds, over the bound.\n")
    heads = ["first"] + [f"{b:g} s" for b in budgets]
    print(f"| problem | planner | solved | {cost}: " + " | ".join(heads) + " | final length |")
    print("|:--|:--|--:|" + "--:|" * (len(heads) + 1))
    for path in args.problems:
        problem = mtrrt.load_problem(path)
        b = bounds(problem)
        bound = b.duration if args.objective == "duration" else b.length
        for planner in args.planners:
            extra = {} if planner == "sst" else {"anytime": "on"}
            rows = []
            for seed in range(args.seeds):
                r = mtrrt.plan(
                    problem,
                    planner,
                    seed=seed,
                    keep_trees=False,
                    time_limit=budgets[-1],
                    objective=args.objective,
                    **extra,
                )
                if not r.solved:
                    continue
                h = r.cost_history
                costs = [h[0, 1]] + [best_by(h, t) for t in budgets]
                rows.append([c / bound for c in costs] + [(r.stats.trajectory_length or 0.0) / b.length])
            med = [statistics.median(c) for c in zip(*rows, strict=True)] if rows else [float("nan")] * (len(heads) + 1)
            print(
                f"| {path} | {planner} | {len(rows)}/{args.seeds} | " + " | ".join(f"{m:.2f}" for m in med) + " |",
                flush=True,
            )


if __name__ == "__main__":
    main()
