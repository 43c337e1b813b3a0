"""Optional post-processing: shortcut a solved path into one worth driving (the core's
`smooth`: the control grid re-run as a pursuit of the path or of the path pulled taut,
every step checked)."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from mtrrt import _core
from mtrrt.planning import Result, check_seed, default_parameters, native_robot, native_world
from mtrrt.problem import Problem

OBJECTIVES = ("duration", "length")

# Each attempt is one pursuit (bounded by the time limit too): a million is far past use.
MAX_ATTEMPTS = 1_000_000


def turn_variation(path: np.ndarray) -> float:
    """Summed |delta omega| between consecutive segments: how much a path wiggles."""
    omega = np.asarray(path, dtype=np.float64)[1:, 4]
    return float(np.abs(np.diff(omega)).sum()) if len(omega) > 1 else 0.0


def _check_finite(name: str, value: object) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value < math.inf:
        raise ValueError(f"{name} must be a finite number >= 0, got {value!r}")


def smooth(
    problem: Problem,
    result: Result,
    *,
    attempts: int = 60,
    time_limit: float = 1.0,
    seed: int = 0,
    objective: str | None = None,
    effort_weight: float | None = None,
) -> Result:
    """A copy of `result` whose path costs no more by `objective` ("duration", the time to
    drive it, or "length") + `effort_weight` x its control effort, keeps every limit and
    stays collision-free. Both default to the result's planner settings (its preset and
    parameters: SST reads them), else duration and 0.

    Unsolved results come back unchanged. A solved result whose path is not feasible for
    `problem` (another start or goal, another robot's limits, a broken or colliding step)
    is a ValueError saying why: the smoother returns only what it can certify.
    `stats.extras` gains `raw_duration`, `raw_length`, `raw_control_effort`,
    `raw_turn_variation`, `turn_variation` and `smoothing_time_s`; the stats' duration,
    length and effort are the new path's.
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be an mtrrt.Problem, got {type(problem).__name__}")
    if not isinstance(result, Result):
        raise ValueError(f"result must be an mtrrt.Result, got {type(result).__name__}")
    if isinstance(attempts, bool) or not isinstance(attempts, int) or not 0 <= attempts <= MAX_ATTEMPTS:
        raise ValueError(f"attempts must be a whole number in [0, {MAX_ATTEMPTS}], got {attempts!r}")
    _check_finite("time_limit", time_limit)
    check_seed(seed)
    settings = {**default_parameters(result.planner, result.preset), **result.params}
    objective = str(settings.get("objective", "duration")) if objective is None else objective
    if effort_weight is None:
        effort_weight = float(settings.get("effort_weight", 0.0))
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {', '.join(OBJECTIVES)}, got {objective!r}")
    _check_finite("effort_weight", effort_weight)
    if not result.solved or problem.goal is None or problem.start is None:
        return result
    t0 = time.perf_counter()
    path = _core.smooth(
        native_world(problem.map),
        native_robot(problem.robot),
        problem.start,
        np.ascontiguousarray(result.path, dtype=np.float64),
        problem.goal.native(),
        attempts=attempts,
        time_limit=float(time_limit),
        seed=seed,
        objective=objective,
        effort_weight=float(effort_weight),
    )
    elapsed = time.perf_counter() - t0
    dt = problem.robot.dt
    turn = path[1:, 5] if problem.robot.model == "bicycle" else path[1:, 4]  # the (v, turn) each step holds
    controls = np.column_stack([path[1:, 3], turn, np.full(len(path) - 1, dt)])
    extras = dict(result.stats.extras)
    extras.update(
        raw_duration=result.stats.duration_s or 0.0,
        raw_length=result.stats.trajectory_length or 0.0,
        raw_control_effort=result.stats.control_effort or 0.0,
        raw_turn_variation=turn_variation(result.path),
        turn_variation=turn_variation(path),
        smoothing_time_s=elapsed,
    )
    duration, length, effort = _core.path_measures(path, dt)
    stats = dataclasses.replace(
        result.stats, duration_s=duration, trajectory_length=length, control_effort=effort, extras=extras
    )
    return dataclasses.replace(result, path=path, controls=controls, stats=stats)
