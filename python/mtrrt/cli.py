"""Command line: `mtrrt plan`, `mtrrt params`, `mtrrt bench`."""

from __future__ import annotations

import argparse
import json
import os
import sys
import traceback
from collections.abc import Sequence
from typing import Any

from mtrrt import _core
from mtrrt.planning import PLANNERS, Result, default_parameters, plan, result_to_json
from mtrrt.problem import Footprint, Problem, load_problem

# Exit statuses (docs/RELIABILITY.md): argparse exits 2 on a bad command line itself.
EXIT_SOLVED = 0
EXIT_NOT_SOLVED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 3
EXIT_INTERRUPTED = 130


def _param(text: str) -> tuple[str, float | int | str]:
    name, sep, raw = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"--param must be NAME=VALUE, got {text!r}")
    value: float | int | str
    try:
        value = int(raw)
    except ValueError:
        try:
            value = float(raw)
        except ValueError:
            value = raw
    return name, value


def _add_plan_parser(sub: Any) -> None:
    p = sub.add_parser("plan", help="plan on a map or problem file", description="Plan one query and report it.")
    p.add_argument(
        "map",
        metavar="MAP_OR_PROBLEM",
        help="a map (PNG/PGM, ROS YAML, MovingAI .map, vector YAML/JSON) "
        "or a problem file; a map uses STEM.problem.yaml beside it when there is one",
    )
    p.add_argument("--planner", default="mt-rrt", choices=PLANNERS)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--start", type=float, nargs=3, metavar=("X", "Y", "THETA"))
    p.add_argument("--goal", type=float, nargs=2, metavar=("X", "Y"))
    p.add_argument("--goal-radius", type=float, metavar="R")
    p.add_argument(
        "--goal-heading",
        type=float,
        nargs=2,
        metavar=("THETA", "TOL"),
        help="also require the heading within TOL of THETA at the goal",
    )
    p.add_argument("--time-limit", type=float, metavar="S", help="wall-time budget in seconds")
    p.add_argument("--max-iterations", type=int, metavar="N", help="budget of samples")
    p.add_argument("--radius", type=float, metavar="R", help="robot disk footprint radius")
    p.add_argument("--v-min", type=float)
    p.add_argument("--v-max", type=float)
    p.add_argument("--omega-max", type=float)
    p.add_argument("--a-v", type=float, help="linear acceleration limit")
    p.add_argument("--a-omega", type=float, help="angular acceleration limit")
    p.add_argument("--dt", type=float, help="time step of one edge")
    p.add_argument(
        "--param",
        type=_param,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="any planner parameter (see `mtrrt params`), repeatable",
    )
    p.add_argument("--plot", metavar="FILE", help="save a Fig. 2-style PNG of the trees and path")
    p.add_argument("--json", action="store_true", help="print one JSON object with everything needed to re-check")


def _run_plan(args: argparse.Namespace) -> int:
    problem = load_problem(args.map)
    robot = problem.robot
    limits = {k: getattr(args, k) for k in ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt")}
    changes: dict[str, Any] = {k: v for k, v in limits.items() if v is not None}
    if args.radius is not None:
        changes["footprint"] = Footprint.disk(args.radius)
    if changes:
        robot = robot.__class__(**{**{f: getattr(robot, f) for f in ("footprint", *limits)}, **changes})
    updates: dict[str, Any] = {"robot": robot}
    if args.start is not None:
        updates["start"] = tuple(args.start)
    if args.goal is not None:
        updates["goal"] = tuple(args.goal)
    if args.goal_radius is not None:
        updates["goal_radius"] = args.goal_radius
    if args.goal_heading is not None:
        updates["goal_heading"], updates["goal_heading_tolerance"] = args.goal_heading
    problem = problem.replace(**updates)
    params: dict[str, float | int | str] = dict(args.param)
    if args.time_limit is not None:
        params["time_limit"] = args.time_limit
    if args.max_iterations is not None:
        params["max_iterations"] = args.max_iterations
    result = plan(problem, planner=args.planner, seed=args.seed, **params)
    if args.plot:
        from mtrrt.plotting import plot_result

        plot_result(problem, result, args.plot)
    status = EXIT_SOLVED if result.solved else EXIT_NOT_SOLVED
    try:
        _report(args, problem, result)
        sys.stdout.flush()  # a broken pipe shows here, not at exit
    except BrokenPipeError:
        _quiet_stdout()  # the reader went away (| head): the run's status stands
    return status


def _report(args: argparse.Namespace, problem: Problem, result: Result) -> None:
    if args.json:
        json.dump(result_to_json(problem, result), sys.stdout)
        sys.stdout.write("\n")
    else:
        s = result.stats
        verdict = "solved" if result.solved else f"not solved ({result.status})"
        print(f"{result.planner} on {args.map}, seed {result.seed}: {verdict}")
        if result.solved:
            print(f"  time to first solution  {s['time_s'] * 1e3:.2f} ms")
            print(f"  trajectory length       {s['trajectory_length']:.2f}")
        else:
            # No solution: no time to one and no length; how long it searched, and how near it came.
            print(f"  no solution after       {s['time_s'] * 1e3:.2f} ms")
            if "goal_distance" in s:
                print(f"  closest to the goal     {s['goal_distance']:.2f}")
        print(f"  invalid connections     {int(s['invalid_connections'])}")
        print(
            f"  iterations {int(s['iterations'])}, nodes {int(s['nodes'])}, "
            f"collision checks {int(s['collision_checks'])}"
        )
        if args.plot:
            print(f"  plot written to {args.plot}")


def _run_params(_: argparse.Namespace) -> int:
    defaults = default_parameters()
    for name, planners, meaning in _core.planner_parameters():
        print(f"{name:22s} {defaults[name]!s:>10s}  [{planners}] {meaning}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mtrrt", description="Kinodynamic RRT, B2U-RRT and MT-RRT planning.")
    sub = parser.add_subparsers(dest="command", required=True)
    _add_plan_parser(sub)
    sub.add_parser("params", help="list every planner parameter with its default")
    from mtrrt.bench import cli as bench_cli

    bench_cli.add_parser(sub)
    return parser


def _quiet_stdout() -> None:
    """After a broken pipe (`mtrrt plan maze | head -1`): point stdout at devnull, so the
    interpreter's final flush does not fail again (the standard Python idiom)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Exit status: 0 solved, 1 not solved, 2 bad input, 3 internal error, 130 interrupted."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "plan":
            status = _run_plan(args)
        elif args.command == "params":
            status = _run_params(args)
        else:
            from mtrrt.bench import cli as bench_cli

            status = int(bench_cli.run(args))
        sys.stdout.flush()  # a broken pipe shows here, not at exit
        return status
    except BrokenPipeError:
        # The reader went away (| head of `params` or the bench table): not an error.
        _quiet_stdout()
        return EXIT_SOLVED
    except KeyboardInterrupt:
        print("mtrrt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except _core.InternalError as exc:  # a Rust panic, caught at the binding
        print(f"mtrrt: {exc}", file=sys.stderr)
        return EXIT_INTERNAL
    except ValueError as exc:  # MapError, ProblemError, SuiteError and the native checks
        print(f"mtrrt: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:  # a file that cannot be read or written
        print(f"mtrrt: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception:  # noqa: BLE001  (any other exception is a bug of ours, not bad input)
        print("mtrrt: internal error (a bug in mtrrt, please report it):", file=sys.stderr)
        traceback.print_exc()
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
