"""Command line: `mtrrt plan`, `mtrrt params`, `mtrrt bench`."""

from __future__ import annotations

import argparse
import dataclasses
import json
import re
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from mtrrt import provenance
from mtrrt.entry import EXIT_NOT_SOLVED, EXIT_SOLVED, guarded, quiet_stdout
from mtrrt.outputs import check_plan_outputs
from mtrrt.planning import PLANNERS, PRESETS, Result, plan, planner_info, result_to_json
from mtrrt.problem import Footprint, Goal, Problem, ProblemError, load_problem


class Parser(argparse.ArgumentParser):
    """argparse that reads `-1e1` (as well as `-1` and `-.5`) as a negative number, so a
    value, wherever an option takes one: `--v-min -1e1` as `--v-min=-1e1`."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?$|^-inf$")

    def error(self, message: str) -> NoReturn:
        """A bad command line: one line, like every other bad input (the usage is --help's)."""
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def parse_param(text: str) -> tuple[str, float | int | str]:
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
    p.add_argument(
        "--preset",
        choices=PRESETS,
        help="the planner's starting values: default, or paper (the literal reading of its reference); "
        "default: the problem file's preset",
    )
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--start",
        type=float,
        nargs="+",
        metavar="X Y THETA [V OMEGA]",
        help="start pose, or the full state with its speed and turn rate",
    )
    p.add_argument("--goal", type=float, nargs=2, metavar=("X", "Y"))
    p.add_argument("--goal-radius", type=float, metavar="R")
    p.add_argument(
        "--goal-heading",
        type=float,
        nargs=2,
        metavar=("THETA", "TOL"),
        help="also require the heading within TOL of THETA at the goal",
    )
    p.add_argument("--goal-speed", type=float, metavar="TOL", help="also require |v| <= TOL at the goal")
    p.add_argument("--goal-turn-rate", type=float, metavar="TOL", help="also require |omega| <= TOL at the goal")
    _add_budget_arguments(p)
    p.add_argument("--radius", type=float, metavar="R", help="robot disk footprint radius")
    p.add_argument("--v-min", type=float)
    p.add_argument("--v-max", type=float)
    p.add_argument("--omega-max", type=float)
    p.add_argument("--a-v", type=float, help="linear acceleration limit")
    p.add_argument("--a-omega", type=float, help="angular acceleration limit")
    p.add_argument("--dt", type=float, help="time step of one edge")
    p.add_argument(
        "--model",
        choices=("bicycle",),
        help="drive the problem's robot as a car (a bicycle about its rear axle); needs --wheelbase and "
        "--steer-max unless the problem's robot is one already",
    )
    p.add_argument("--wheelbase", type=float, help="a car's distance from the rear axle to the front axle")
    p.add_argument("--steer-max", type=float, metavar="RAD", help="a car's steering lock either way")
    p.add_argument("--steer-rate", type=float, metavar="RAD/S", help="a car's fastest steering change")
    p.add_argument(
        "--param",
        type=parse_param,
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="any planner parameter (see `mtrrt params`), repeatable",
    )
    p.add_argument("--plot", metavar="FILE", help="save a Fig. 2-style PNG of the trees and path")
    p.add_argument("--json", action="store_true", help="print one JSON object with everything needed to re-check")
    p.add_argument(
        "--animate",
        metavar="FILE",
        help="write a tree-growth animation (.gif, or .mp4 with ffmpeg); records invalid connections",
    )
    p.add_argument(
        "--smooth",
        action="store_true",
        help="shortcut the solved path, never slower to drive (or longer, with --param objective=length "
        "for SST), every limit kept and re-checked, before reporting it",
    )
    p.add_argument(
        "--trajectory",
        metavar="FILE",
        help="write the time-stamped trajectory (t, x, y, theta, v, omega) as .csv or .json",
    )


def _add_budget_arguments(p: argparse.ArgumentParser) -> None:
    """`plan`'s budgets: wall time, samples, and the time to keep improving."""
    p.add_argument("--time-limit", type=float, metavar="S", help="wall-time budget in seconds")
    p.add_argument(
        "--improve",
        type=float,
        metavar="S",
        help="keep improving the solution by the objective (--param objective=...) until S seconds in all: "
        "the time limit becomes S and the planner runs with anytime=on (SST always improves)",
    )
    p.add_argument("--max-iterations", type=int, metavar="N", help="budget of samples")


def robot_from_args(args: argparse.Namespace, problem: Problem) -> Problem:
    """The problem with the robot flags applied (those the command has: `--radius` and,
    for `plan`, the limits)."""
    robot = problem.robot
    keys = ("v_min", "v_max", "omega_max", "a_v", "a_omega", "dt", "model", "wheelbase", "steer_max", "steer_rate")
    limits = {k: getattr(args, k, None) for k in keys}
    changes: dict[str, Any] = {k: v for k, v in limits.items() if v is not None}
    own = [k for k in ("omega_max", "a_omega") if k in changes]
    if own and "bicycle" in (robot.model, changes.get("model")):
        raise ProblemError(f"--{own[0].replace('_', '-')} is the unicycle's; a car's follows from its steering")
    if args.radius is not None:
        changes["footprint"] = Footprint.disk(args.radius)
    return problem.replace(robot=dataclasses.replace(robot, **changes)) if changes else problem


def _goal_from_args(args: argparse.Namespace, goal: Goal | None) -> Goal | None:
    """The problem's goal with the goal flags applied (`--goal` moves it, or makes one)."""
    changes: dict[str, Any] = {}
    if args.goal_radius is not None:
        changes["radius"] = args.goal_radius
    if args.goal_heading is not None:
        changes["heading"], changes["heading_tolerance"] = args.goal_heading
    if args.goal_speed is not None:
        changes["speed_tolerance"] = args.goal_speed
    if args.goal_turn_rate is not None:
        changes["turn_rate_tolerance"] = args.goal_turn_rate
    if args.goal is not None:
        x, y = args.goal
        return dataclasses.replace(goal, x=x, y=y, **changes) if goal else Goal(x, y, **changes)
    if changes and goal is None:
        first = next(iter(changes))
        flag = {"radius": "radius", "heading": "heading", "speed_tolerance": "speed"}.get(first, "turn-rate")
        raise ProblemError(f"--goal-{flag} needs a goal: give --goal X Y")
    return dataclasses.replace(goal, **changes) if goal and changes else goal


# Arguments of `plan` and `Planner` beside the planner parameters: a `--param` of one of
# these names would reach them twice.
NOT_PARAMETERS = ("seed", "planner", "preset", "keep_trees", "record_invalid", "problem", "source", "robot")


def planner_params(args: argparse.Namespace) -> dict[str, Any]:
    """The planner parameters the flags give: every `--param`, and the budgets' flags.
    A name given twice is an error, so no value is dropped unseen."""
    params: dict[str, Any] = {}
    for name, value in args.param:
        if name in NOT_PARAMETERS:
            flag = f"; give it with --{name}" if name in vars(args) else ""
            raise ValueError(f"--param {name}={value}: {name} is not a planner parameter (see `mtrrt params`){flag}")
        if name in params:
            raise ValueError(f"--param {name} is given twice ({params[name]} and {value}): give it once")
        params[name] = value
    for name in ("time_limit", "max_iterations"):
        value = getattr(args, name)
        if value is None:
            continue
        if name in params:
            raise ValueError(
                f"{name} is given twice, as --param {name}={params[name]} and --{name.replace('_', '-')} {value}: "
                "give it once"
            )
        params[name] = value
    improve = getattr(args, "improve", None)
    if improve is not None:
        for name in ("time_limit", "anytime"):
            if name in params:
                raise ValueError(f"--improve {improve} sets {name}; it is also given as {params[name]}: give one")
        params["time_limit"] = improve
        if args.planner != "sst":
            params["anytime"] = "on"
    return params


def _run_plan(args: argparse.Namespace) -> int:
    check_plan_outputs(args)
    problem = robot_from_args(args, load_problem(args.map))
    updates: dict[str, Any] = {"goal": _goal_from_args(args, problem.goal)}
    if args.start is not None:
        if len(args.start) not in (3, 5):
            raise ValueError(f"--start takes X Y THETA or X Y THETA V OMEGA, got {len(args.start)} numbers")
        updates["start"] = tuple(args.start)
    problem = problem.replace(**updates)
    params = planner_params(args)
    if args.animate:
        params["record_invalid"] = True
    # The trees are copied out only for the figures that draw them.
    keep_trees = bool(args.plot or args.animate)
    result = plan(problem, planner=args.planner, seed=args.seed, preset=args.preset, keep_trees=keep_trees, **params)
    if args.animate:
        from mtrrt.animation import animate

        animate(problem, result, args.animate)
    if args.smooth:
        from mtrrt.smoothing import smooth

        result = smooth(problem, result, seed=args.seed)
    if args.trajectory:
        from mtrrt.trajectory import write_trajectory

        write_trajectory(result, args.trajectory)
    if args.plot:
        from mtrrt.plotting import plot_result

        plot_result(problem, result, args.plot)
    status = EXIT_SOLVED if result.solved else EXIT_NOT_SOLVED
    try:
        _report(args, problem, result)
        sys.stdout.flush()  # a broken pipe shows here, not at exit
    except BrokenPipeError:
        quiet_stdout()  # the reader went away (| head): the run's status stands
    return status


def _report(args: argparse.Namespace, problem: Problem, result: Result) -> None:
    if args.json:
        sys.stdout.write(json.dumps(result_to_json(problem, result)))  # dumps: the C encoder
        sys.stdout.write("\n")
    else:
        s = result.stats
        verdict = "solved" if result.solved else f"not solved ({result.status})"
        print(f"{result.planner} on {args.map}, seed {result.seed}: {verdict}")
        if result.solved:
            print(f"  time to first solution  {s.time_s * 1e3:.2f} ms")
            print(f"  trajectory length       {s.trajectory_length or 0.0:.2f}")
            print(f"  duration                {s.duration_s or 0.0:.2f} s")
            print(f"  control effort          {s.control_effort or 0.0:.4g}")
            history = result.cost_history
            if len(history) > 1:
                print(
                    f"  improved {len(history) - 1} times    cost {history[0, 1]:.4g} at "
                    f"{history[0, 0] * 1e3:.0f} ms -> {history[-1, 1]:.4g} at {history[-1, 0] * 1e3:.0f} ms"
                )
        else:
            # No solution: no time to one and no length; how long it searched, and how near it came.
            print(f"  no solution after       {s.elapsed_s * 1e3:.2f} ms")
            print(f"  closest to the goal     {s.goal_distance:.3f} (approximate path of {len(result.path)} states)")
        print(f"  invalid connections     {s.invalid_connections}")
        print(f"  iterations {s.iterations}, nodes {s.nodes}, collision checks {s.collision_checks}")
        if args.plot:
            print(f"  plot written to {args.plot}")
        if args.trajectory:
            print(f"  trajectory written to {args.trajectory}")
        if args.animate:
            print(f"  animation written to {args.animate}")


def _run_params(args: argparse.Namespace) -> int:
    infos = planner_info()
    if args.planner is not None:
        infos = [i for i in infos if i["name"] == args.planner]
    for info in infos:
        kind = ", anytime" if info["anytime"] else ""
        print(f"{info['name']} — {info['summary']}{kind}\n  {info['reference']}")
        for name, doc, default, paper, allowed in info["params"]:
            if args.preset is None:
                value = f"{default!s:>10s} {'' if paper == default else f'(paper {paper})':18s}"
            else:
                value = f"{(default if args.preset == 'default' else paper)!s:>10s}"
            print(f"  {name:22s} {value} {doc} ({allowed})")
        print()
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="mtrrt", description="Kinodynamic motion planning: " + ", ".join(PLANNERS) + ".")
    parser.add_argument(
        "--version", action="version", version=f"mtrrt {provenance.VERSION} (commit {provenance.COMMIT})"
    )
    sub = parser.add_subparsers(dest="command", required=True)
    _add_plan_parser(sub)
    params = sub.add_parser(
        "params", help="list every planner with its parameters, their defaults and their paper values"
    )
    params.add_argument("planner", nargs="?", choices=PLANNERS, help="only this planner")
    params.add_argument("--preset", choices=PRESETS, help="show the values of this preset only")
    from mtrrt import cli_many
    from mtrrt.bench import cli as bench_cli

    cli_many.add_parser(sub)
    bench_cli.add_parser(sub)
    return parser


def run(argv: Sequence[str] | None = None) -> int:
    """Parse the command line and run its command; errors are `main`'s to answer."""
    args = build_parser().parse_args(argv)
    if args.command == "plan":
        return _run_plan(args)
    if args.command == "params":
        return _run_params(args)
    if args.command == "plan-many":
        from mtrrt import cli_many

        return cli_many.run(args)
    from mtrrt.bench import cli as bench_cli

    return int(bench_cli.run(args))


def main(argv: Sequence[str] | None = None) -> int:
    """Exit status: 0 solved, 1 not solved, 2 bad input, 3 internal error, 130 interrupted."""
    return guarded(lambda: run(argv))


if __name__ == "__main__":
    sys.exit(main())
