"""OMPL's control-based planners on the identical problem (the optional ``peers`` extra).

The OMPL problem is built from the same :class:`mtrrt.problem.Problem`:

* state space: SE(2) (bounded by the map) x R^2 for (v, omega), bounded by
  [v_min, v_max] x [-omega_max, omega_max];
* control space: R^2 of accelerations, bounded by +/-a_v and +/-a_omega;
* state propagator: one step of our unicycle model, v' = clip(v + a dt),
  omega' = clip(omega + alpha dt), then the exact constant-(v', omega') arc for the
  step's duration; propagation step size = dt, control duration exactly one step;
* validity: every propagated arc is checked with our ``World.motion_valid`` (the same
  footprint-along-the-arc check our planners use) and every state with
  ``World.state_valid`` and the bounds, so the check is at least as strict as ours.
  OMPL's control planners only check states (``propagateWhileValid``), so the
  propagator marks the end state of an invalid arc invalid (v = NaN) and the
  validity checker rejects it;
* goal: a sampleable region, position within ``goal_radius`` (and heading within the
  tolerance when the problem has one), sampled uniformly in the disk.

Works with the ``ompl`` 2.0 wheel from PyPI (nanobind bindings: ``ompl.base``,
``ompl.control``, ``ompl.util``; a propagator and a validity checker are plain Python
callables given to ``SimpleSetup``; goals subclass ``base.GoalSampleableRegion``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from mtrrt._core import propagate_pose

from .status import Status

__all__ = ["PEER_PLANNERS", "ompl_missing", "run_peer", "solve_peer"]

# Our label -> class in ompl.control. (SST and PDST have no constructor in the 2.0.1
# bindings; the Syclop planners need a decomposition.)
PEER_PLANNERS: dict[str, str] = {
    "control_RRT": "RRT",
    "control_KPIECE1": "KPIECE1",
    "control_EST": "EST",
}

_SEEDED = False
_QUIET_EXIT = False


def _silence_leak_report() -> None:
    # OMPL 2.0's nanobind bindings keep reference cycles through the Python callbacks
    # and report them as "leaked instances" at interpreter exit. They are harmless (the
    # process is ending); hide that report, and only in a process that used OMPL.
    import os
    import sys

    try:
        sys.stdout.flush()
        sys.stderr.flush()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 2)
    except (OSError, ValueError):
        pass


def ompl_missing() -> str | None:
    """None when OMPL's Python bindings import, else why the peers are skipped."""
    try:
        from ompl import base, control, util  # noqa: F401
    except Exception as exc:  # noqa: BLE001  (ImportError, or a broken native library)
        return (
            f"OMPL peers skipped: the ompl package is not importable ({exc}); "
            "install the extra with `pip install mtrrt[peers]`"
        )
    return None


def _wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


def run_peer(
    problem: Any, planner: str, seed: int, params: Mapping[str, Any], world: Any, robot: Any
) -> dict[str, Any]:
    """Solve ``problem`` once with OMPL planner ``planner`` (a :data:`PEER_PLANNERS` key);
    returns the run's database columns."""
    return solve_peer(problem, planner, seed, params, world, robot)[0]


def solve_peer(
    problem: Any, planner: str, seed: int, params: Mapping[str, Any], world: Any, robot: Any
) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    """Like :func:`run_peer`, and also the solution as our Result has it: ``path`` (N, 5)
    [x, y, theta, v, omega] and ``controls`` (N-1, 3) [v, omega, duration] (empty when
    not solved)."""
    from ompl import base as ob
    from ompl import control as oc
    from ompl import util as ou

    if planner not in PEER_PLANNERS:
        raise ValueError(f"planner {planner!r} is not an OMPL peer; known: {list(PEER_PLANNERS)}")
    _prepare_process(ou, seed)
    params = dict(params)
    time_limit = float(params.pop("time_limit", problem.params.get("time_limit", 10.0)))
    goal_bias = params.pop("goal_bias", None)

    space = _state_space(ob, problem)
    cspace = _control_space(ob, oc, space, problem.robot)
    ss = oc.SimpleSetup(cspace)
    si = ss.getSpaceInformation()
    counts, valid, propagate = _checkers(si, problem.robot, world, robot)
    ss.setStateValidityChecker(valid)
    ss.setStatePropagator(propagate)
    si.setPropagationStepSize(float(problem.robot.dt))
    si.setMinMaxControlDuration(1, 1)

    goal = _goal_region(ob, ou, si, problem, seed)
    start = _start_state(space, problem)
    ss.addStartState(start)
    ss.setGoal(goal)
    pl = getattr(oc, PEER_PLANNERS[planner])(si)
    if goal_bias is not None and hasattr(pl, "setGoalBias"):
        pl.setGoalBias(float(goal_bias))
    if params:
        raise ValueError(f"unknown parameter(s) for OMPL peer {planner}: {sorted(params)}")
    ss.setPlanner(pl)
    ss.setup()

    status = ss.solve(time_limit)
    return _outcome(ob, ss, si, int(status), counts)


def _prepare_process(ou: Any, seed: int) -> None:
    """Process-wide OMPL setup: its log quieted to errors, and once per process its leak
    report at exit hidden and its global seed set."""
    global _SEEDED, _QUIET_EXIT
    ou.setLogLevel(ou.LOG_ERROR)
    if not _QUIET_EXIT:
        import atexit

        atexit.register(_silence_leak_report)
        _QUIET_EXIT = True
    if not _SEEDED:  # OMPL takes one global seed per process, before any sampling
        ou.RNG.setSeed(int(seed) or 1)
        _SEEDED = True


def _bounds(ob: Any, lows: tuple[float, float], highs: tuple[float, float]) -> Any:
    """Two-dimensional OMPL bounds, [lows[i], highs[i]] on axis i."""
    b = ob.RealVectorBounds(2)
    for i in range(2):
        b.setLow(i, lows[i])
        b.setHigh(i, highs[i])
    return b


def _state_space(ob: Any, problem: Any) -> Any:
    """SE(2) bounded by the map, times R^2 of (v, omega) bounded by the robot's limits;
    projected on (x, y) for the planners that need a projection (KPIECE1)."""
    r = problem.robot
    m = problem.map
    ox, oy = float(m.origin[0]), float(m.origin[1])
    w_max = float(r.omega_max)
    se2 = ob.SE2StateSpace()
    se2.setBounds(_bounds(ob, (ox, oy), (ox + float(m.width), oy + float(m.height))))
    vw = ob.RealVectorStateSpace(2)
    vw.setBounds(_bounds(ob, (float(r.v_min), -w_max), (float(r.v_max), w_max)))
    space = ob.CompoundStateSpace()
    space.addSubspace(se2, 1.0)
    space.addSubspace(vw, 0.1)
    space.registerDefaultProjection(ob.SubspaceProjectionEvaluator(space, 0))  # (x, y), for KPIECE1
    return space


def _control_space(ob: Any, oc: Any, space: Any, r: Any) -> Any:
    """R^2 of accelerations (a_v, a_omega), bounded by the robot's +/-a_v and +/-a_omega."""
    a_v, a_w = float(r.a_v), float(r.a_omega)
    cspace = oc.RealVectorControlSpace(space, 2)
    cspace.setBounds(_bounds(ob, (-a_v, -a_w), (a_v, a_w)))
    return cspace


def _checkers(si: Any, r: Any, world: Any, robot: Any) -> tuple[dict[str, int], Any, Any]:
    """The validity checker and state propagator, and the counts of checks and invalid
    arcs they keep (the run's ``collision_checks`` and ``invalid_connections``).

    ``r`` is the problem's robot (limits), ``robot`` the world's (footprint)."""
    v_min, v_max, w_max = float(r.v_min), float(r.v_max), float(r.omega_max)
    counts = {"checks": 0, "invalid": 0}
    state_valid = world.state_valid
    motion_valid = world.motion_valid

    def valid(s: Any) -> bool:
        q, u = s[0], s[1]
        v, w = u[0], u[1]
        if not (math.isfinite(v) and math.isfinite(w)) or not si.satisfiesBounds(s):
            return False
        counts["checks"] += 1
        return bool(state_valid(robot, q.getX(), q.getY(), q.getYaw()))

    def propagate(start: Any, control: Any, duration: float, result: Any) -> None:
        q, u = start[0], start[1]
        x, y, th = q.getX(), q.getY(), q.getYaw()
        v = min(v_max, max(v_min, u[0] + control[0] * duration))
        w = min(w_max, max(-w_max, u[1] + control[1] * duration))
        nx, ny, nth = propagate_pose(x, y, th, v, w, duration)
        out = result[0]
        out.setXY(nx, ny)
        out.setYaw(nth)
        result[1][0] = v
        result[1][1] = w
        counts["checks"] += 1
        if not (math.isfinite(x) and math.isfinite(u[0])) or not motion_valid(robot, x, y, th, v, w, duration):
            counts["invalid"] += 1
            result[1][0] = math.nan  # rejected by `valid`: the arc hits an obstacle

    return counts, valid, propagate


def _goal_region(ob: Any, ou: Any, si: Any, problem: Any, seed: int) -> Any:
    """The problem's goal as a sampleable region: position within its radius (and
    heading within the tolerance, when the problem has one), sampled uniformly in the disk
    with an RNG of the run's seed."""
    r = problem.robot
    v_min, v_max, w_max = float(r.v_min), float(r.v_max), float(r.omega_max)
    g = problem.goal
    gx, gy, radius, heading, tol = g.x, g.y, g.radius, g.heading, g.heading_tolerance
    rng = ou.RNG(int(seed) & 0x7FFFFFFF)

    class Goal(ob.GoalSampleableRegion):
        def __init__(self, si_: Any) -> None:
            super().__init__(si_)
            self.setThreshold(radius)

        def distanceGoal(self, s: Any) -> float:
            q = s[0]
            d = math.hypot(q.getX() - gx, q.getY() - gy)
            if heading is not None and tol is not None:
                err = abs(_wrap(q.getYaw() - float(heading)))
                if err > float(tol):
                    d = max(d, radius) + (err - float(tol))  # outside the region
            return d

        def sampleGoal(self, s: Any) -> None:
            a = rng.uniformReal(-math.pi, math.pi)
            rr = radius * math.sqrt(rng.uniform01())
            s[0].setXY(gx + rr * math.cos(a), gy + rr * math.sin(a))
            if heading is not None and tol is not None:
                s[0].setYaw(_wrap(float(heading) + rng.uniformReal(-float(tol), float(tol))))
            else:
                s[0].setYaw(rng.uniformReal(-math.pi, math.pi))
            s[1][0] = rng.uniformReal(v_min, v_max)
            s[1][1] = rng.uniformReal(-w_max, w_max)

        def maxSampleCount(self) -> int:
            return 2**31 - 1

    return Goal(si)


def _start_state(space: Any, problem: Any) -> Any:
    """The problem's start pose, at rest (v clipped into [v_min, v_max], omega 0)."""
    r = problem.robot
    start = space.allocState()
    start[0].setXY(float(problem.start[0]), float(problem.start[1]))
    start[0].setYaw(float(problem.start[2]))
    start[1][0] = min(float(r.v_max), max(float(r.v_min), 0.0))
    start[1][1] = 0.0
    return start


def _outcome(
    ob: Any, ss: Any, si: Any, code: int, counts: Mapping[str, int]
) -> tuple[dict[str, Any], np.ndarray, np.ndarray]:
    """The solved run's database columns, and its path and controls (empty unless an
    exact solution was found)."""
    exact = bool(ss.haveExactSolutionPath())
    values: dict[str, Any] = {
        "time": float(ss.getLastPlanComputationTime()),
        "solved": exact,
        "approximate_solution": code == Status.APPROXIMATE,
        "status": code,
        "invalid_connections": counts["invalid"],
        "collision_checks": counts["checks"],
        "iterations": None,
    }
    pd = ob.PlannerData(si)
    ss.getPlannerData(pd)
    values["graph_states"] = int(pd.numVertices())
    states = np.zeros((0, 5))
    controls = np.zeros((0, 3))
    if exact:
        path = ss.getSolutionPath()
        states, controls = _solution_arrays(path)
        values["solution_length"] = float(np.sum(np.abs(controls[:, 0]) * controls[:, 2]))
        values["duration_s"] = float(np.sum(controls[:, 2]))
        values["control_effort"] = control_effort(states[0, 3:], controls)
        values["solution_segments"] = int(path.getControlCount())
    return values, states, controls


def control_effort(start: np.ndarray, controls: np.ndarray) -> float:
    """The integral of a^2 + alpha^2 over a path whose (v, omega) changes from the one
    before to each control's over that control's duration (mtrrt's `control_effort`)."""
    vw = np.vstack([start[:2], controls[:, :2]])
    return float(np.sum(np.sum(np.diff(vw, axis=0) ** 2, axis=1) / controls[:, 2]))


def _solution_arrays(path: Any) -> tuple[np.ndarray, np.ndarray]:
    """An OMPL control path as our Result's ``path`` (N, 5) and ``controls`` (N-1, 3):
    each segment's (v, omega) is the state it ends in, held for the segment's duration."""
    n = path.getStateCount()
    durations = path.getControlDurations()
    rows = []
    for i in range(n):
        st = path.getState(i)
        rows.append((st[0].getX(), st[0].getY(), st[0].getYaw(), st[1][0], st[1][1]))
    states = np.asarray(rows, float).reshape(-1, 5)
    controls = np.c_[states[1:, 3], states[1:, 4], np.asarray(durations, float)[: n - 1]]
    return states, controls
