"""MT-RRT's median time to first solution over RRT's on the same seeds, the two planners run
back to back on each seed, so that the machine's drift falls on both:

    python benches/scripts/ratios.py maps/clutter.png maps/maze.png maps/room.png --seeds 300

Prints one line per problem: both medians and their ratio. Seeds are 0..N-1, as in
medians.py; an unsolved run counts as infinite.
"""

from __future__ import annotations

import argparse
import statistics

import mtrrt


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+")
    ap.add_argument("--seeds", type=int, default=300)
    ap.add_argument("--planner", default="mt-rrt")
    ap.add_argument("--reference", default="rrt")
    ap.add_argument("--time-limit", type=float, default=5.0)
    args = ap.parse_args()
    for path in args.problems:
        problem = mtrrt.load_problem(path)
        times: dict[str, list[float]] = {args.planner: [], args.reference: []}
        for seed in range(args.seeds):
            for planner, out in times.items():
                r = mtrrt.plan(
                    problem, planner, seed=seed, keep_trees=False, time_limit=args.time_limit, max_iterations=10**9
                )
                out.append(r.time_s if r.solved else float("inf"))
        mine, ref = (statistics.median(times[p]) for p in (args.planner, args.reference))
        medians = f"{args.planner} {mine * 1e3:.2f} ms  {args.reference} {ref * 1e3:.2f} ms"
        print(f"{path:24s} {medians}  ratio {mine / ref:.2f}", flush=True)


if __name__ == "__main__":
    main()
