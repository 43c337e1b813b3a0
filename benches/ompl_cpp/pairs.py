"""MT-RRT against OMPL's KPIECE1 in C++, interleaved: the machine's speed drifts by ~1.5x
within minutes, so each round times both on the same problem back to back, and the ratio
of the two medians is taken per round (median over rounds). Both are CPU time of the
solving thread, as the driver measures it: for mtrrt, of the whole `mtrrt.plan` call
(set-up and the result's conversion included, so it errs against mtrrt). Seeds are
1..N for OMPL (as `run.py`) and 0..N-1 for mtrrt (as `medians.py`).

    python benches/ompl_cpp/pairs.py maps/hard/maze-short.problem.yaml maps/hard/warehouse.problem.yaml --rounds 3
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from run import export, parse_line  # noqa: E402  (same folder)

import mtrrt  # noqa: E402


def ompl_median(header: Path, seeds: int, budget: float) -> float:
    times = []
    for seed in range(1, seeds + 1):
        cmd = [str(HERE / "driver"), str(header), "--planner", "KPIECE1", "--seed", str(seed)]
        cmd += ["--time-limit", str(budget)]
        row = parse_line(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip())
        times.append(float(row["time_s"]) if row["solved"] == "1" else budget)
    return statistics.median(times)


def mtrrt_median(problem: mtrrt.Problem, planner: str, seeds: int, budget: float) -> float:
    times = []
    for seed in range(seeds):
        t0 = time.thread_time()
        r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, time_limit=budget, max_iterations=10**9)
        times.append(time.thread_time() - t0 if r.solved else budget)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+", type=Path)
    ap.add_argument("--planner", default="mt-rrt")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--time-limit", type=float, default=2.0)
    ap.add_argument("--work", type=Path, default=Path("/tmp/mtrrt-ompl-pairs"))
    args = ap.parse_args()
    for path in args.problems:
        header = export(path, args.work / path.name.removesuffix(".problem.yaml"))
        problem = mtrrt.load_problem(str(path))
        ratios, ours, theirs = [], [], []
        for _ in range(args.rounds):
            a = mtrrt_median(problem, args.planner, args.seeds, args.time_limit)
            b = ompl_median(header, args.seeds, args.time_limit)
            ours.append(a)
            theirs.append(b)
            ratios.append(b / a)
        print(
            f"{path.name:32s} {args.planner} ms {' '.join(f'{x * 1e3:.1f}' for x in ours)} | "
            f"KPIECE1 ms {' '.join(f'{x * 1e3:.0f}' for x in theirs)} | "
            f"OMPL / {args.planner} per round {' '.join(f'{r:.1f}' for r in ratios)} "
            f"(median {statistics.median(ratios):.1f}x)",
            flush=True,
        )


if __name__ == "__main__":
    main()
