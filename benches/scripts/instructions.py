"""Instructions a planner executes inside `planners::solve` over fixed seeds, counted by
callgrind (valgrind), which the load of a shared machine does not change:

    python benches/scripts/instructions.py maps/hard/maze-short.problem.yaml mt-rrt --seeds 10
    python benches/scripts/instructions.py maps/clutter.png mt-rrt --seeds 20 --param stall_after=100

Prints the total in G (10^9) instructions and the instructions per iteration (the whole
run's over the iterations of every seed); `--top N` adds the N functions with the most
instructions of their own (callgrind_annotate). Needs valgrind on PATH; the run is ~50x
slower than native. Seeds are 0..N-1, as in medians.py.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile

from medians import _value  # the same NAME=VALUE parsing as medians.py (same folder)


def _plan(problem_path: str, planner: str, seeds: int, params: list[str]) -> None:
    import mtrrt

    problem = mtrrt.load_problem(problem_path)
    extra = {k: _value(v) for k, _, v in (p.partition("=") for p in params)}
    budget = {"time_limit": 600, "max_iterations": 10**9}
    iterations = 0
    for seed in range(seeds):
        r = mtrrt.plan(problem, planner, seed=seed, keep_trees=False, **{**budget, **extra})
        iterations += r.stats.iterations
    print(f"iterations {iterations}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("problem")
    ap.add_argument("planner")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--param", action="append", default=[], help="NAME=VALUE")
    ap.add_argument("--top", type=int, default=0, help="also list the N functions with most own instructions")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        _plan(args.problem, args.planner, args.seeds, args.param)
        return
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [
            "valgrind",
            "--tool=callgrind",
            f"--callgrind-out-file={os.path.join(tmp, 'out')}",
            "--toggle-collect=mtrrt_core::planners::solve*",
            sys.executable,
            __file__,
            args.problem,
            args.planner,
            "--seeds",
            str(args.seeds),
            "--child",
            *[f"--param={p}" for p in args.param],
        ]
        run = subprocess.run(cmd, capture_output=True, text=True, check=True)
        top = _top(os.path.join(tmp, "out"), args.top) if args.top else ""
    found = re.search(r"Collected : (\d+)", run.stderr)
    iterations = re.search(r"iterations (\d+)", run.stdout)
    if not found or not iterations:
        sys.exit(f"callgrind reported no count:\n{run.stderr[-2000:]}")
    total, n = int(found.group(1)), int(iterations.group(1))
    per = total / max(n, 1)
    print(f"{args.problem} {args.planner} seeds {args.seeds}: {total / 1e9:.3f} G, {per:.0f} per iteration")
    print(top, end="")


def _top(out_file: str, n: int) -> str:
    """The n functions with the most instructions of their own. callgrind_annotate lists
    (file, function) pairs; with line tables in the build an inlined function shows
    under each file it came from, so the counts are summed per function."""
    run = subprocess.run(
        ["callgrind_annotate", "--auto=no", "--threshold=100", out_file], capture_output=True, text=True, check=True
    )
    own: dict[str, int] = {}
    total = 0
    for line in run.stdout.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*[\d.]+%\)\s+(.*)$", line)
        if not m:
            continue
        count, where = int(m.group(1).replace(",", "")), m.group(2)
        if "PROGRAM TOTALS" in where:
            total = count
            continue
        function = re.sub(r"\s*\[.*$", "", where.split(":", 1)[-1])
        own[function] = own.get(function, 0) + count
    ranked = sorted(own.items(), key=lambda kv: -kv[1])[:n]
    return "".join(f"  {c:,} ({100 * c / max(total, 1):.2f}%)  {f}\n" for f, c in ranked)


if __name__ == "__main__":
    main()
