"""`mtrrt plan-many MAP --queries FILE`: every query of a file on one map, with one world
and a pool of threads in the core."""

from __future__ import annotations

import argparse
import json
import sys
import time
from typing import Any

from mtrrt.cli import parse_param, planner_params, robot_from_args
from mtrrt.entry import EXIT_NOT_SOLVED, EXIT_SOLVED, quiet_stdout
from mtrrt.planner import Planner
from mtrrt.planning import PLANNERS, PRESETS, Result
from mtrrt.problem import load_problem
from mtrrt.queries import Queries, load_queries


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "plan-many",
        help="plan every query of a CSV or MovingAI .scen file on one map",
        description="Plan every query of a file on one map (the world is built once), on a pool of threads. "
        "Prints one line per query (or one JSON object per line with --json), then a summary. "
        "Exit status 0 when every query is solved, 1 otherwise.",
    )
    p.add_argument("map", metavar="MAP_OR_PROBLEM", help="as for `mtrrt plan`: its robot and planner section apply")
    p.add_argument(
        "--queries",
        required=True,
        metavar="FILE",
        help="a .csv (start_x, start_y, start_theta, goal_x, goal_y[, seed]) or a MovingAI .scen",
    )
    p.add_argument("--bucket", type=int, help="only this bucket of a .scen file")
    p.add_argument("--planner", default="mt-rrt", choices=PLANNERS)
    p.add_argument("--preset", choices=PRESETS)
    p.add_argument("--workers", type=int, default=1, metavar="N", help="threads in the core (default 1)")
    p.add_argument("--time-limit", type=float, metavar="S", help="wall-time budget of each query")
    p.add_argument("--max-iterations", type=int, metavar="N", help="sample budget of each query")
    p.add_argument("--param", type=parse_param, action="append", default=[], metavar="NAME=VALUE")
    p.add_argument("--radius", type=float, metavar="R", help="robot disk footprint radius")
    p.add_argument("--json", action="store_true", help="one JSON object per query")


def run(args: argparse.Namespace) -> int:
    problem = robot_from_args(args, load_problem(args.map))
    queries = load_queries(args.queries, problem.map, args.bucket)
    planner = Planner(problem, planner=args.planner, preset=args.preset, **planner_params(args))
    began = time.perf_counter()
    results = planner.plan_many(queries.starts, queries.goals, queries.seeds, workers=args.workers)
    wall = time.perf_counter() - began
    solved = sum(r.solved for r in results)
    try:
        _report(args, queries, results)
        sys.stdout.flush()  # a broken pipe shows here, not at exit
    except BrokenPipeError:
        quiet_stdout()  # the reader went away (| head): the run's status stands
    print(
        f"{len(results)} queries, {solved} solved, {len(results) / wall:.1f} queries/s "
        f"on {args.workers} thread{'s' if args.workers != 1 else ''} ({wall:.3f} s)",
        file=sys.stderr,
    )
    return EXIT_SOLVED if solved == len(results) else EXIT_NOT_SOLVED


def _report(args: argparse.Namespace, queries: Queries, results: list[Result]) -> None:
    """One line (or JSON object) per query, in order."""
    for k, r in enumerate(results):
        s = r.stats
        if args.json:
            row = {"query": k, "seed": r.seed, "solved": r.solved, "time_s": s.time_s, "length": s.trajectory_length}
            print(json.dumps({**row, "start": queries.starts[k], "goal": queries.goals[k]}))
        else:
            length = f"{s.trajectory_length + 0.0:.2f}" if s.trajectory_length is not None else "-"
            print(
                f"{k:6d} seed {r.seed:6d} {'solved' if r.solved else 'unsolved':8s} "
                f"{s.time_s * 1e3:10.2f} ms  length {length}"
            )
