"""A planner bound to one map and robot, for many queries: the world (box index and
clearance field) is built once and shared by every query, on any number of threads."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

from mtrrt import _core
from mtrrt.errors import shown
from mtrrt.maps import MapData
from mtrrt.planning import (
    Result,
    check_options,
    check_planner,
    check_seed,
    native_robot,
    native_world,
    planner_section,
    result_of,
)
from mtrrt.problem import DEFAULT_GOAL_RADIUS, Goal, Problem, ProblemError, Robot, load_problem

GoalLike = Goal | Sequence[float]
# Threads of one plan_many call: each is an OS thread, and past the cores they only share them.
MAX_WORKERS = 256


class Planner:
    """`Planner(source, robot=None, planner="mt-rrt", preset=None, **params)`.

    `source` is a Problem, a MapData, or the path of a problem file or map (as
    `load_problem` takes it). `robot` replaces the source's robot. The parameters are
    checked here, once: the problem file's `planner:` section, then `params`, on top of
    `preset` (the problem's own preset when None).

    >>> planner = Planner("maps/maze.png", planner="mt-rrt", max_iterations=20000)
    >>> result = planner.plan((20, 20, 0), (280, 280), seed=1)
    >>> results = planner.plan_many(starts, goals, seeds=range(len(starts)), workers=2)
    """

    def __init__(
        self,
        source: Problem | MapData | str | os.PathLike[str],
        robot: Robot | None = None,
        planner: str = "mt-rrt",
        preset: str | None = None,
        **params: float | int | str,
    ) -> None:
        check_planner(planner)
        if isinstance(source, MapData):
            problem = Problem(map=source, start=None, goal=None)
        elif isinstance(source, Problem):
            problem = source
        elif isinstance(source, (str, os.PathLike)):
            problem = load_problem(source)
        else:
            raise ProblemError(f"source must be a Problem, a MapData or a file name, got {shown(source)}")
        check_options(preset)
        self.problem = problem
        self.planner = planner
        self.robot = robot or problem.robot
        self.preset = problem.preset if preset is None else preset
        self.params: dict[str, Any] = {**planner_section(problem.params, planner), **params}
        _core.check_parameters(planner, self.params, self.preset)
        self.goal_radius = problem.goal.radius if problem.goal else DEFAULT_GOAL_RADIUS
        self._world = native_world(problem.map)
        self._robot = native_robot(self.robot)

    def goal(self, goal: GoalLike) -> Goal:
        """A Goal as given, or (x, y) within this planner's goal radius (the source's)."""
        return goal if isinstance(goal, Goal) else Goal(*_xy(goal), radius=self.goal_radius)

    def plan(self, start: Sequence[float], goal: GoalLike, seed: int = 0, *, keep_trees: bool = True) -> Result:
        """One query: from `start` ((x, y, theta) at rest, or (x, y, theta, v, omega)) to
        `goal`. The same checks, budgets and Ctrl-C as `mtrrt.plan`."""
        check_seed(seed)
        check_options(None, keep_trees=keep_trees)
        raw = _core.plan(
            self._world,
            self._robot,
            start,
            goal.native() if isinstance(goal, Goal) else goal,
            self.planner,
            seed,
            self.params,
            preset=self.preset,
            keep_trees=keep_trees,
            goal_radius=self.goal_radius,
        )
        return result_of(raw, self.planner, seed, self.params, self.preset)

    def plan_many(
        self,
        starts: Sequence[Sequence[float]],
        goals: Sequence[GoalLike],
        seeds: Sequence[int] | range | None = None,
        *,
        workers: int = 1,
        keep_trees: bool = False,
    ) -> list[Result]:
        """Query i from `starts[i]` to `goals[i]` with `seeds[i]` (default: i), on `workers`
        threads of the core without the GIL; results in query order, each with its own
        budgets. A query's result depends on its seed alone, whatever `workers` is (runs
        that stop on `time_limit` excepted). Every query is checked before any runs; an
        error names the query."""
        check_options(None, keep_trees=keep_trees)
        count = _count(starts, "starts")
        _count(goals, "goals")  # the core checks that the counts agree
        seeds = list(range(count)) if seeds is None else _listed(seeds, "seeds")
        for k, seed in enumerate(seeds):
            check_seed(seed, f"seeds[{k}]")
        if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
            raise ValueError(f"workers must be a whole number in [1, {MAX_WORKERS}], got {shown(workers)}")
        raws = _core.plan_many(
            self._world,
            self._robot,
            starts,
            [g.native() if isinstance(g, Goal) else g for g in goals],
            self.planner,
            seeds,
            self.params,
            preset=self.preset,
            workers=workers,
            keep_trees=keep_trees,
            goal_radius=self.goal_radius,
        )
        return [
            result_of(raw, self.planner, seed, self.params, self.preset) for raw, seed in zip(raws, seeds, strict=True)
        ]


def _xy(goal: Sequence[float]) -> tuple[float, float]:
    """An (x, y) goal's two values, as given (the Goal dataclass checks them)."""
    if len(goal) != 2:
        raise ProblemError(f"goal must be a Goal or (x, y), got {shown(goal)}")
    return goal[0], goal[1]


def _count(values: object, argument: str) -> int:
    """How many queries `values` (a sequence or an array) holds."""
    try:
        return len(values)  # type: ignore[arg-type]
    except TypeError:
        raise ProblemError(f"{argument} must be a sequence with one entry a query, got {shown(values)}") from None


def _listed(values: object, argument: str) -> list[Any]:
    try:
        return list(values)  # type: ignore[call-overload]
    except TypeError:
        raise ProblemError(f"{argument} must be a sequence, got {shown(values)}") from None
