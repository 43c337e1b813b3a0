"""Length and summed |delta omega| before and after `mtrrt.smooth`, with its time
against the planning time, per map and planner (medians over seeds).

    python benches/scripts/smoothing.py maps/room.png maps/clutter.png maps/maze.png --seeds 20
"""

from __future__ import annotations

import argparse
import statistics

import mtrrt
from mtrrt.smoothing import turn_variation


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+")
    ap.add_argument("--planners", nargs="+", default=["rrt", "b2u-rrt", "mt-rrt"])
    ap.add_argument("--seeds", type=int, default=20)
    args = ap.parse_args()
    print("| problem | planner | length before | after | change | Σ|Δω| before | after | smoothing / planning time |")
    print("|:--|:--|--:|--:|--:|--:|--:|--:|")
    for path in args.problems:
        problem = mtrrt.load_problem(path)
        for planner in args.planners:
            rows = []
            for seed in range(args.seeds):
                r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, time_limit=10.0, max_iterations=10**9)
                if not r.solved:
                    continue
                # Smoothing may use at most 20 % of the planning time (its budget leaves room for the
                # ~20 µs of the call itself).
                s = mtrrt.smooth(problem, r, time_limit=0.18 * r.time_s, seed=seed)
                rows.append(
                    (
                        r.trajectory_length,
                        s.trajectory_length,
                        turn_variation(r.path),
                        turn_variation(s.path),
                        s.stats.extras["smoothing_time_s"] / r.time_s,
                    )
                )
            med = [statistics.median(c) for c in zip(*rows, strict=True)]
            print(
                f"| {path} | {planner} | {med[0]:.0f} | {med[1]:.0f} | {100 * (med[1] / med[0] - 1):+.0f} % "
                f"| {med[2]:.1f} | {med[3]:.1f} | {med[4]:.2f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()
