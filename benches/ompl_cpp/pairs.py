"""mtrrt against OMPL's control planners in C++, interleaved: the machine's speed drifts by
~1.5x within minutes, so each round times every planner of both sides on the same problem
back to back, and takes the ratio of the best OMPL planner's median to the best mtrrt
planner's (median over rounds). A failed run counts as the budget. Times are CPU time of
the solving thread, as the driver measures it: for mtrrt, of the whole `mtrrt.plan` call
(set-up and the result's conversion included, so it errs against mtrrt). Seeds are 1..N for
OMPL (as `run.py`) and 0..N-1 for mtrrt (as `medians.py`).

    python benches/ompl_cpp/pairs.py maps/hard/maze-short.problem.yaml --rounds 3
    python benches/ompl_cpp/pairs.py maps/car/*.problem.yaml --planners mt-rrt,kpiece,rrt \
        --ompl-planners KPIECE1,RRT,SST --seeds 10 --rounds 2 --time-limit 5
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


def ompl_median(header: Path, planner: str, seeds: int, budget: float) -> float:
    times = []
    for seed in range(1, seeds + 1):
        cmd = [str(HERE / "driver"), str(header), "--planner", planner, "--seed", str(seed)]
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


def best(medians: dict[str, float]) -> tuple[str, float]:
    name = min(medians, key=lambda k: medians[k])
    return name, medians[name]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problems", nargs="+", type=Path)
    ap.add_argument("--planners", default="mt-rrt", help="mtrrt planners, comma-separated")
    ap.add_argument("--ompl-planners", default="KPIECE1", help="OMPL planners, comma-separated")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--time-limit", type=float, default=2.0)
    ap.add_argument("--work", type=Path, default=Path("/tmp/mtrrt-ompl-pairs"))
    args = ap.parse_args()
    ours_names, theirs_names = args.planners.split(","), args.ompl_planners.split(",")
    for path in args.problems:
        header = export(path, args.work / path.name.removesuffix(".problem.yaml"))
        problem = mtrrt.load_problem(str(path))
        ratios, rounds = [], []
        for _ in range(args.rounds):
            ours = {p: mtrrt_median(problem, p, args.seeds, args.time_limit) for p in ours_names}
            theirs = {p: ompl_median(header, p, args.seeds, args.time_limit) for p in theirs_names}
            (a_name, a), (b_name, b) = best(ours), best(theirs)
            ratios.append(b / a)
            rounds.append(f"{a_name} {a * 1e3:.1f} / {b_name} {b * 1e3:.1f} ms")
            detail = " ".join(f"{k}={v * 1e3:.1f}" for k, v in {**ours, **theirs}.items())
            print(f"  {path.name}: medians ms {detail}", flush=True)
        print(
            f"{path.name:32s} {' | '.join(rounds)} | best OMPL / best mtrrt per round "
            f"{' '.join(f'{r:.1f}' for r in ratios)} (median {statistics.median(ratios):.1f}x)",
            flush=True,
        )


if __name__ == "__main__":
    main()
