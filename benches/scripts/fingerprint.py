"""A fingerprint of the planners' runs, to show that a refactor changed no run: every
planner on every problem of the shipped suites over a few seeds, under an iteration
budget (so runs are reproducible bit for bit), one line of counts per run.

    python benches/scripts/fingerprint.py --seeds 6 > before.txt
    ... change the code, reinstall ...
    python benches/scripts/fingerprint.py --seeds 6 > after.txt && diff before.txt after.txt
"""

from __future__ import annotations

import argparse
import hashlib

import mtrrt
from mtrrt.bench.suite import load_suite

COUNTS = ("iterations", "nodes", "extend_calls", "collision_checks", "invalid_connections", "rooted_invalid")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--iterations", type=int, default=3000, help="the budget of every run")
    ap.add_argument("--planners", nargs="+", default=list(mtrrt.PLANNERS))
    ap.add_argument("--suites", nargs="+", default=["paper", "hard", "dynamics"])
    args = ap.parse_args()
    digest = hashlib.sha256()
    for suite in args.suites:
        for spec in load_suite(suite).maps:
            problem = mtrrt.load_problem(spec.path)
            for planner in args.planners:
                for seed in range(args.seeds):
                    r = mtrrt.plan(
                        problem, planner, seed=seed, keep_trees=False, time_limit=600, max_iterations=args.iterations
                    )
                    counts = " ".join(f"{k}={getattr(r.stats, k)}" for k in COUNTS)
                    length = r.stats.trajectory_length
                    line = f"{spec.name} {planner} {seed} {r.status} {counts} length={length and round(length, 6)}"
                    digest.update(line.encode())
                    print(line, flush=True)
    print(f"sha256 {digest.hexdigest()}")


if __name__ == "__main__":
    main()
