"""Duration and length of first solutions and of the same paths after `mtrrt.smooth`, each
over its problem's lower bound (`mtrrt.bounds`), per problem and planner (medians over the
solved seeds):

    python benches/scripts/smoothing.py maps/dynamics/*.problem.yaml --seeds 5
    python benches/scripts/smoothing.py maps/maze.png --objective length --time-limit 1
"""

from __future__ import annotations

import argparse
import statistics

import mtrrt
from mtrrt.bounds import bounds


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+")
    ap.add_argument("--planners", nargs="+", default=list(mtrrt.PLANNERS))
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--time-limit", type=float, default=1.0, help="planning budget of each run (s)")
    ap.add_argument("--smooth-time", type=float, default=1.0, help="smoothing budget of each run (s)")
    ap.add_argument("--objective", choices=("duration", "length"), default="duration")
    args = ap.parse_args()
    print(f"Smoothed for {args.objective}; each figure a median over the solved seeds, over the bound.\n")
    print("| problem | planner | solved | duration | smoothed | length | smoothed |")
    print("|:--|:--|--:|--:|--:|--:|--:|")
    for path in args.problems:
        problem = mtrrt.load_problem(path)
        b = bounds(problem)
        for planner in args.planners:
            rows = []
            for seed in range(args.seeds):
                r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, time_limit=args.time_limit)
                if not r.solved:
                    continue
                s = mtrrt.smooth(problem, r, time_limit=args.smooth_time, seed=seed, objective=args.objective)
                durations = [x.duration_s or 0.0 for x in (r.stats, s.stats)]
                lengths = [x.trajectory_length or 0.0 for x in (r.stats, s.stats)]
                rows.append([d / b.duration for d in durations] + [x / b.length for x in lengths])
            med = [statistics.median(c) for c in zip(*rows, strict=True)] if rows else [float("nan")] * 4
            print(
                f"| {path} | {planner} | {len(rows)}/{args.seeds} | " + " | ".join(f"{m:.2f}" for m in med) + " |",
                flush=True,
            )


if __name__ == "__main__":
    main()
